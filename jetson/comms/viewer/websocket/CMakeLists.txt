# Foxglove WebSocket server: see the helper's work
