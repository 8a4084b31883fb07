# isw_version.cmake - writes generated/isosweep_version.h with the git revision of the tree as
# it is at build time (run by the isw_version target on every build; configure_file leaves the
# header untouched when nothing changed, so nothing recompiles needlessly).
#   cmake -DSRC=<source dir> -DIN=<version.h.in> -DOUT=<header> -DPROJECT_VERSION=<x.y.z> -P ...
execute_process(COMMAND git describe --always --dirty --tags
  WORKING_DIRECTORY ${SRC} OUTPUT_VARIABLE ISW_GIT_REV
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT ISW_GIT_REV)
  set(ISW_GIT_REV "unknown")
endif()
configure_file(${IN} ${OUT} @ONLY)
