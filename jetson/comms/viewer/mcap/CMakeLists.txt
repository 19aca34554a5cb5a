# MCAP writer: see the helper's work
