# What the field's viewers read: one sink interface (viewer_sink.hpp), an MCAP file writer
# (mcap/) and a Foxglove WebSocket server (websocket/). Neither knows a Cyclops message: the
# channels and their encodings are the simulator's and the centre's.
add_library(cyclops_viewer_sink INTERFACE)
target_include_directories(cyclops_viewer_sink INTERFACE include)

add_subdirectory(mcap)
add_subdirectory(websocket)
