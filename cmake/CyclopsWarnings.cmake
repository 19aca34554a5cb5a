# One warning set for every Cyclops target. Third-party sources (nanopb runtime, generated code)
# are compiled without it.
set(CYCLOPS_WARNINGS
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wsign-conversion -Wcast-align
  -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough -Wundef)
set(CYCLOPS_CXX_WARNINGS -Wnon-virtual-dtor -Wold-style-cast -Woverloaded-virtual)

function(cyclops_set_warnings target)
  target_compile_options(${target} PRIVATE ${CYCLOPS_WARNINGS}
    $<$<COMPILE_LANGUAGE:CXX>:${CYCLOPS_CXX_WARNINGS}>)
  if(CYCLOPS_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
