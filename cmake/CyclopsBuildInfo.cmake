# The build id reported in Hello: `git describe`, or "unknown" outside a checkout.
find_package(Git QUIET)
set(CYCLOPS_BUILD_ID "unknown")
if(GIT_FOUND AND EXISTS "${CMAKE_SOURCE_DIR}/.git")
  execute_process(COMMAND "${GIT_EXECUTABLE}" describe --always --dirty --abbrev=12
    WORKING_DIRECTORY "${CMAKE_SOURCE_DIR}" OUTPUT_VARIABLE _describe
    OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE _rc)
  if(_rc EQUAL 0 AND _describe)
    set(CYCLOPS_BUILD_ID "${_describe}")
  endif()
endif()
