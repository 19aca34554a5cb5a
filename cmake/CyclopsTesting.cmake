# cyclops_add_gtest(<name> SOURCES ... LIBS ... LABELS ... [ENVIRONMENT ...])
# A GoogleTest executable registered as one ctest test carrying LABELS.
find_package(GTest REQUIRED)

# The environment of a test whose programs open a pty through libserialport: the shim that lets
# them (tests/support/pty_shim.c) preloaded. Under emulation it is the emulated programs' preload
# (qemu's QEMU_SET_ENV), not that of the emulator and the scripts' tools, which cannot load it.
if(CMAKE_CROSSCOMPILING)
  set(CYCLOPS_PTY_SHIM_ENV "QEMU_SET_ENV=LD_PRELOAD=$<TARGET_FILE:cyclops_pty_shim>")
else()
  set(CYCLOPS_PTY_SHIM_ENV
      "LD_PRELOAD=$<TARGET_FILE:cyclops_pty_shim>;ASAN_OPTIONS=verify_asan_link_order=0")
endif()

function(cyclops_add_gtest name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;LABELS;ENVIRONMENT" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gmock GTest::gtest_main)
  cyclops_set_warnings(${name})
  add_test(NAME ${name} COMMAND ${name} --gtest_brief=1)
  set_tests_properties(${name} PROPERTIES LABELS "${ARG_LABELS}")
  if(ARG_ENVIRONMENT)
    set_tests_properties(${name} PROPERTIES ENVIRONMENT "${ARG_ENVIRONMENT}")
  endif()
endfunction()

# cyclops_program(<var> <target>): how a test starts program <target> as a process. Natively its
# file; in a cross build (the jetson preset) a launcher that runs it under the emulator, since
# user-mode emulation without binfmt_misc cannot start another architecture's program by itself.
function(cyclops_program var target)
  if(CMAKE_CROSSCOMPILING AND CMAKE_CROSSCOMPILING_EMULATOR)
    set(launcher "${CMAKE_BINARY_DIR}/emulated/${target}")
    set(${var} "${launcher}" PARENT_SCOPE)
    get_property(made GLOBAL PROPERTY CYCLOPS_EMULATED_PROGRAMS)
    if(target IN_LIST made)
      return()
    endif()
    set_property(GLOBAL APPEND PROPERTY CYCLOPS_EMULATED_PROGRAMS ${target})
    list(JOIN CMAKE_CROSSCOMPILING_EMULATOR "\" \"" emulator)
    file(GENERATE OUTPUT "${launcher}"
      CONTENT "#!/bin/sh\nexec \"${emulator}\" \"$<TARGET_FILE:${target}>\" \"$@\"\n"
      FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ
                       WORLD_EXECUTE)
  else()
    set(${var} "$<TARGET_FILE:${target}>" PARENT_SCOPE)
  endif()
endfunction()
