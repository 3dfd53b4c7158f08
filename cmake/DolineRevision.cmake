# Writes OUT (a C header defining DOLINE_REVISION_STRING) from `git describe` of SRC, at every
# build, and only when the text changes (no rebuild otherwise). "unknown" outside a git checkout
# or without git. Run as: cmake -DSRC=... -DOUT=... -P DolineRevision.cmake
set(_rev "unknown")
find_program(_git git)
if(_git)
  execute_process(COMMAND ${_git} -C ${SRC} describe --always --dirty --abbrev=12
    OUTPUT_VARIABLE _out RESULT_VARIABLE _rc OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(_rc EQUAL 0 AND NOT _out STREQUAL "")
    set(_rev "${_out}")
  endif()
endif()
set(_text "/* Generated at build time by cmake/DolineRevision.cmake. */\n#define DOLINE_REVISION_STRING \"${_rev}\"\n")
if(EXISTS ${OUT})
  file(READ ${OUT} _old)
else()
  set(_old "")
endif()
if(NOT _old STREQUAL _text)
  file(WRITE ${OUT} "${_text}")
endif()
