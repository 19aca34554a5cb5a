# What the field's viewers read: one sink interface (viewer_sink.hpp), the channels with their
# schemas and encoders (channels/), an MCAP file writer (mcap/) and a Foxglove WebSocket server
# (websocket/). The two sinks know no Cyclops message; the channels know no sink.
add_library(cyclops_viewer_sink INTERFACE)
target_include_directories(cyclops_viewer_sink INTERFACE include)

add_subdirectory(channels)
add_subdirectory(mcap)
add_subdirectory(websocket)
