# cyclops_embed_file(INPUT <file> OUTPUT <header> NAME <identifier> [NAMESPACE <ns>])
# Builds a file into a program: OUTPUT is a header declaring
#   inline constexpr std::string_view <NAME>
# holding the file's bytes, regenerated at build time whenever the file changes. Every byte is
# written as a \xNN escape, so no content (a `)"`, a NUL, a stray quote) can end or bend the
# literal, whatever delimiter a raw string would have used. The header must be listed among a
# target's sources so that the build makes it.
#
# Run as a script (cmake -DINPUT=.. -DOUTPUT=.. -DNAME=.. -DNAMESPACE=.. -P CyclopsEmbed.cmake),
# this file writes one such header.

if(CMAKE_SCRIPT_MODE_FILE)
  foreach(var INPUT OUTPUT NAME NAMESPACE)
    if(NOT DEFINED ${var})
      message(FATAL_ERROR "CyclopsEmbed.cmake: -D${var}=... is missing")
    endif()
  endforeach()
  file(READ "${INPUT}" hex HEX)
  string(LENGTH "${hex}" digits)
  math(EXPR bytes "${digits} / 2")
  string(REGEX REPLACE "([0-9a-f][0-9a-f])" "\\\\x\\1" escaped "${hex}")
  # 32 bytes a line keeps the generated header readable in an editor and in compiler messages.
  string(REPEAT "." 128 line)
  string(REGEX REPLACE "(${line})" "\\1\"\n    \"" escaped "${escaped}")
  file(WRITE "${OUTPUT}"
    "#pragma once\n"
    "// Generated at build time by cmake/CyclopsEmbed.cmake from\n"
    "// ${INPUT}\n"
    "#include <string_view>\n"
    "namespace ${NAMESPACE} {\n"
    "inline constexpr std::string_view ${NAME}{\n"
    "    \"${escaped}\",\n"
    "    ${bytes}};\n"
    "}  // namespace ${NAMESPACE}\n")
  return()
endif()

set(CYCLOPS_EMBED_SCRIPT "${CMAKE_CURRENT_LIST_FILE}")

function(cyclops_embed_file)
  cmake_parse_arguments(ARG "" "INPUT;OUTPUT;NAME;NAMESPACE" "" ${ARGN})
  if(NOT ARG_INPUT OR NOT ARG_OUTPUT OR NOT ARG_NAME)
    message(FATAL_ERROR "cyclops_embed_file: INPUT, OUTPUT and NAME are required")
  endif()
  if(NOT EXISTS "${ARG_INPUT}")
    message(FATAL_ERROR "cyclops_embed_file: ${ARG_INPUT} does not exist")
  endif()
  if(NOT ARG_NAMESPACE)
    set(ARG_NAMESPACE cyclops)
  endif()
  add_custom_command(OUTPUT "${ARG_OUTPUT}"
    COMMAND "${CMAKE_COMMAND}" "-DINPUT=${ARG_INPUT}" "-DOUTPUT=${ARG_OUTPUT}"
            "-DNAME=${ARG_NAME}" "-DNAMESPACE=${ARG_NAMESPACE}" -P "${CYCLOPS_EMBED_SCRIPT}"
    DEPENDS "${ARG_INPUT}" "${CYCLOPS_EMBED_SCRIPT}"
    COMMENT "Embedding ${ARG_INPUT}"
    VERBATIM)
endfunction()
