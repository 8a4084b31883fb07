# resume.cmake - issue 5: interrupted sweeps resume exactly (journal, crash tests, bad input).
isw_add_script_test(resume_crash resume_crash.sh LABELS crash)
set_tests_properties(resume_crash PROPERTIES ENVIRONMENT "${ISW_TEST_ENV};ISW_MPIEXEC=${MPIEXEC_EXECUTABLE}"
  PROCESSORS 2 TIMEOUT 900)
