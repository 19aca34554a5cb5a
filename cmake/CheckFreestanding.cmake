cmake_minimum_required(VERSION 3.25)
# cmake -P script: fails if any object in the archives LIBS (;-separated) references the heap,
# exceptions, RTTI or stdio - what the firmware must never link. NM is the target's nm.
set(forbidden
  malloc calloc realloc free _malloc_r _free_r
  _Znwj _Znaj _ZdlPv _ZdaPv _ZdlPvj
  __cxa_throw __cxa_allocate_exception __cxa_begin_catch __gxx_personality_v0
  __dynamic_cast _ZTVN10__cxxabiv117__class_type_infoE
  printf sprintf snprintf vsnprintf puts fopen)
set(found "")
foreach(lib IN LISTS LIBS)
  execute_process(COMMAND "${NM}" --undefined-only --format=posix "${lib}"
    OUTPUT_VARIABLE symbols RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${NM} failed on ${lib}")
  endif()
  string(REPLACE "\n" ";" lines "${symbols}")
  foreach(line IN LISTS lines)
    string(REGEX MATCH "^[^ ]+" symbol "${line}")
    if(symbol IN_LIST forbidden)
      get_filename_component(name "${lib}" NAME)
      list(APPEND found "${name}: ${symbol}")
    endif()
  endforeach()
endforeach()
if(found)
  list(REMOVE_DUPLICATES found)
  string(REPLACE ";" "\n  " found "${found}")
  message(FATAL_ERROR "firmware code references what it must not (heap, exceptions, RTTI, stdio):\n  ${found}")
endif()
message(STATUS "freestanding check: no heap, exceptions, RTTI or stdio in ${LIBS}")
