# Vector kernels (ARCHITECTURE.md section 2): an operation's portable kernels and its dispatch
# sit in src/<operation>.cpp, and the CPU family's own in src/<operation>_x86.cpp or
# src/<operation>_neon.cpp, of which a build compiles the one for the CPU it targets.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  set(CYCLOPS_VECTOR_FAMILY x86)
elseif(CMAKE_SYSTEM_PROCESSOR MATCHES "^(aarch64|arm64|ARM64)$")
  set(CYCLOPS_VECTOR_FAMILY neon)
else()
  set(CYCLOPS_VECTOR_FAMILY "")
endif()

# cyclops_vector_kernels(<target> OPERATIONS src/<operation>... [COMPILE_OPTIONS <option>...])
# adds each operation's family file to the target; the options go on both of its files.
function(cyclops_vector_kernels target)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "OPERATIONS;COMPILE_OPTIONS")
  if(NOT CYCLOPS_VECTOR_FAMILY)
    message(FATAL_ERROR "${target}: vector kernels are written for x86-64 and AArch64, not for "
                        "${CMAKE_SYSTEM_PROCESSOR}")
  endif()
  foreach(operation IN LISTS arg_OPERATIONS)
    set(family_file ${operation}_${CYCLOPS_VECTOR_FAMILY}.cpp)
    target_sources(${target} PRIVATE ${family_file})
    if(arg_COMPILE_OPTIONS)
      set_source_files_properties(${operation}.cpp ${family_file}
        PROPERTIES COMPILE_OPTIONS "${arg_COMPILE_OPTIONS}")
    endif()
  endforeach()
endfunction()
