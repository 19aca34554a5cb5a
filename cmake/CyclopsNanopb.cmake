# nanopb: Debian's `nanopb` package gives the generator, its source package the runtime. The
# runtime is compiled from source for every build (host, fuzz, cross) so that it carries the same
# flags and instrumentation as our own code. scripts/setup.sh fetches it into build/deps/.
find_program(NANOPB_GENERATOR nanopb_generator.py REQUIRED)
find_program(PROTOC_EXECUTABLE protoc REQUIRED)

if(NOT CYCLOPS_NANOPB_SOURCE_DIR)
  file(GLOB _nanopb_dirs LIST_DIRECTORIES true "${CMAKE_SOURCE_DIR}/build/deps/nanopb-*")
  list(SORT _nanopb_dirs)
  list(POP_BACK _nanopb_dirs _nanopb_dir)
  set(CYCLOPS_NANOPB_SOURCE_DIR "${_nanopb_dir}" CACHE PATH "nanopb runtime sources (pb_*.c)")
endif()
if(NOT EXISTS "${CYCLOPS_NANOPB_SOURCE_DIR}/pb_decode.c")
  message(FATAL_ERROR "nanopb runtime sources not found (CYCLOPS_NANOPB_SOURCE_DIR="
    "'${CYCLOPS_NANOPB_SOURCE_DIR}'): run scripts/setup.sh, which fetches Debian's nanopb source "
    "package into build/deps/")
endif()

add_library(cyclops_nanopb STATIC
  "${CYCLOPS_NANOPB_SOURCE_DIR}/pb_common.c"
  "${CYCLOPS_NANOPB_SOURCE_DIR}/pb_decode.c"
  "${CYCLOPS_NANOPB_SOURCE_DIR}/pb_encode.c")
target_include_directories(cyclops_nanopb SYSTEM PUBLIC "${CYCLOPS_NANOPB_SOURCE_DIR}")
# Buffers only: the link never streams a message through callbacks.
target_compile_definitions(cyclops_nanopb PUBLIC PB_BUFFER_ONLY)
if(CYCLOPS_BARE_METAL)
  # Error strings cost flash and nobody reads them on the MCU.
  target_compile_definitions(cyclops_nanopb PUBLIC PB_NO_ERRMSG)
endif()

# cyclops_nanopb_library(<target> PROTO <file.proto> OPTIONS <file.options>)
# Generates <name>.pb.{c,h} (with C++ descriptors) and <name>_schema.hpp, whose kSchemaHash is
# the first 32 bits of SHA-256 over the compiled descriptor set and the normalised options.
function(cyclops_nanopb_library target)
  cmake_parse_arguments(ARG "" "PROTO;OPTIONS;NAMESPACE" "" ${ARGN})
  get_filename_component(proto "${ARG_PROTO}" ABSOLUTE)
  get_filename_component(options "${ARG_OPTIONS}" ABSOLUTE)
  get_filename_component(proto_dir "${proto}" DIRECTORY)
  get_filename_component(name "${proto}" NAME_WE)
  set(out "${CMAKE_CURRENT_BINARY_DIR}/generated")
  file(MAKE_DIRECTORY "${out}")

  add_custom_command(
    OUTPUT "${out}/${name}.pb.c" "${out}/${name}.pb.h"
    COMMAND "${NANOPB_GENERATOR}" -q --cpp-descriptors -I "${proto_dir}" -D "${out}"
            -f "${options}" "${proto}"
    DEPENDS "${proto}" "${options}"
    COMMENT "nanopb: generating ${name}.pb.c/.h"
    VERBATIM)
  add_custom_command(
    OUTPUT "${out}/${name}_schema.hpp"
    COMMAND "${PROTOC_EXECUTABLE}" -I "${proto_dir}" "--descriptor_set_out=${out}/${name}.desc"
            "${proto}"
    COMMAND "${CMAKE_COMMAND}" "-DDESCRIPTOR=${out}/${name}.desc" "-DOPTIONS=${options}"
            "-DOUTPUT=${out}/${name}_schema.hpp" "-DNAMESPACE=${ARG_NAMESPACE}"
            -P "${CMAKE_SOURCE_DIR}/cmake/SchemaHash.cmake"
    DEPENDS "${proto}" "${options}" "${CMAKE_SOURCE_DIR}/cmake/SchemaHash.cmake"
    COMMENT "schema hash of ${name}.proto"
    VERBATIM)

  add_library(${target} STATIC "${out}/${name}.pb.c" "${out}/${name}.pb.h"
    "${out}/${name}_schema.hpp")
  target_include_directories(${target} PUBLIC "${out}")
  target_link_libraries(${target} PUBLIC cyclops_nanopb)
endfunction()
