# Sanitizers and fuzzing instrumentation apply to every target of a host build, third-party
# sources included, so that nanopb's decoder is checked and covered like our own code.
if(CMAKE_CROSSCOMPILING)
  return()
endif()

set(_cyclops_instrument "")
if(CYCLOPS_SANITIZE)
  list(APPEND _cyclops_instrument "-fsanitize=${CYCLOPS_SANITIZE}" -fno-sanitize-recover=all
    -fno-omit-frame-pointer)
endif()
if(CYCLOPS_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "CYCLOPS_FUZZ needs clang (libFuzzer); the fuzz preset selects it")
  endif()
  list(APPEND _cyclops_instrument -fsanitize=fuzzer-no-link)
endif()
if(_cyclops_instrument)
  add_compile_options(${_cyclops_instrument})
  add_link_options(${_cyclops_instrument})
endif()
