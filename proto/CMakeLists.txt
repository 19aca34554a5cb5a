# The firmware link schema (nanopb), the framing library and the codec both ends share.
cyclops_nanopb_library(cyclops_link_proto
  PROTO link.proto
  OPTIONS link.options
  NAMESPACE cyclops::link)

add_subdirectory(framing)
add_subdirectory(link)
