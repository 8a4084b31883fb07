# Test registration. Unit tests are found by name; other kinds come from tests/*.cmake files,
# one per area, so that parallel work never edits the same list.
#
#   isw_add_test(NAME [LIBS libs...] [LABELS labels...] [NPROCS n] [ARGS args...])
#   isw_add_script_test(NAME SCRIPT [LABELS labels...] [ARGS args...])
set(ISW_TEST_ENV
  "ISW_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  "ISW_SHARED_DIR=${ISW_SHARED_DIR}"
  "ISW_BIN=$<TARGET_FILE:isosweep>"
  "OMPI_ALLOW_RUN_AS_ROOT=1" "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1"
  "OMPI_MCA_rmaps_base_oversubscribe=1"
  "OMPI_MCA_btl=self,vader" "OMPI_MCA_oob_tcp_if_include=lo"
  "ASAN_OPTIONS=detect_leaks=0")
set(ISW_MPIEXEC ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe)

function(isw_add_test name)
  cmake_parse_arguments(T "" "NPROCS" "LABELS;LIBS;ARGS" ${ARGN})
  add_executable(test_${name} ${PROJECT_SOURCE_DIR}/tests/test_${name}.c)
  target_include_directories(test_${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests
    ${PROJECT_BINARY_DIR}/generated)
  target_link_libraries(test_${name} PRIVATE isw_par ${T_LIBS} isw_flags)
  if(T_NPROCS)
    add_test(NAME ${name} COMMAND ${ISW_MPIEXEC} ${MPIEXEC_NUMPROC_FLAG} ${T_NPROCS}
             $<TARGET_FILE:test_${name}> ${T_ARGS})
    set_tests_properties(${name} PROPERTIES PROCESSORS ${T_NPROCS})
  else()
    add_test(NAME ${name} COMMAND test_${name} ${T_ARGS})
  endif()
  if(NOT T_LABELS)
    set(T_LABELS unit)
  endif()
  set_tests_properties(${name} PROPERTIES LABELS "${T_LABELS}" ENVIRONMENT "${ISW_TEST_ENV}"
    SKIP_RETURN_CODE 77)
endfunction()

function(isw_add_script_test name script)
  cmake_parse_arguments(T "" "" "LABELS;ARGS" ${ARGN})
  add_test(NAME ${name} COMMAND bash ${PROJECT_SOURCE_DIR}/tests/${script} ${T_ARGS})
  if(NOT T_LABELS)
    set(T_LABELS script)
  endif()
  set_tests_properties(${name} PROPERTIES LABELS "${T_LABELS}" ENVIRONMENT "${ISW_TEST_ENV}"
    SKIP_RETURN_CODE 77)
endfunction()

# Unit tests by file name, unless a tests/*.cmake file registers that name itself.
file(GLOB ISW_TEST_CMAKE CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/*.cmake)
list(FILTER ISW_TEST_CMAKE EXCLUDE REGEX "isw_testing\\.cmake$")
set(ISW_CUSTOM_TESTS "")
foreach(f ${ISW_TEST_CMAKE})
  include(${f})
endforeach()
file(GLOB ISW_UNIT_TESTS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/test_*.c)
foreach(f ${ISW_UNIT_TESTS})
  get_filename_component(n ${f} NAME_WE)
  string(REGEX REPLACE "^test_" "" n ${n})
  if(NOT TARGET test_${n})
    isw_add_test(${n})
  endif()
endforeach()
