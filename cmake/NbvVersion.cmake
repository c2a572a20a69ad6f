# Run at build time (cmake -P): writes OUT with the code version `git describe --always
# --dirty`, rewriting it only when it changed so that nothing rebuilds needlessly.
execute_process(COMMAND git describe --always --dirty --abbrev=12
                WORKING_DIRECTORY ${SOURCE_DIR}
                OUTPUT_VARIABLE version OUTPUT_STRIP_TRAILING_WHITESPACE
                RESULT_VARIABLE result ERROR_QUIET)
if(NOT result EQUAL 0 OR version STREQUAL "")
  set(version "unknown (not a git checkout)")
endif()
set(content "#pragma once\n#define NBV_CODE_VERSION \"${version}\"\n")
if(EXISTS ${OUT})
  file(READ ${OUT} old)
endif()
if(NOT "${old}" STREQUAL "${content}")
  file(WRITE ${OUT} "${content}")
endif()
