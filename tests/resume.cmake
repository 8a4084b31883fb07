# resume.cmake - interrupted sweeps resume exactly (journal, crash tests, bad input).
isw_add_script_test(resume_crash resume_crash.sh LABELS crash)
set_tests_properties(resume_crash PROPERTIES ENVIRONMENT "${ISW_TEST_ENV};ISW_MPIEXEC=${MPIEXEC_EXECUTABLE}"
  PROCESSORS 2 TIMEOUT 900)

# Fuzzing (optional, clang + libFuzzer): configure a separate build with
#   CC=clang cmake -S . -B build-fuzz -DISW_FUZZ=ON -DISW_WERROR=OFF && cmake --build build-fuzz \
#     --target fuzz_record fuzz_job
#   build-fuzz/fuzz_record -max_total_time=600 CORPUS_DIR tests/corpus/at2
# Crash inputs found are kept in tests/corpus/{at2,job}/ and replayed by test_corpus (unit).
option(ISW_FUZZ "Build the libFuzzer targets fuzz_record and fuzz_job (clang only)" OFF)
if(ISW_FUZZ)
  if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "ISW_FUZZ needs clang (CC=clang)")
  endif()
  # Coverage for libFuzzer in every project library; ASan and UBSan catch what parsing breaks.
  target_compile_options(isw_flags INTERFACE -fsanitize=fuzzer-no-link,address,undefined -g)
  target_link_options(isw_flags INTERFACE -fsanitize=address,undefined)
  foreach(f record job)
    add_executable(fuzz_${f} ${PROJECT_SOURCE_DIR}/tests/fuzz/fuzz_${f}.c)
    target_link_libraries(fuzz_${f} PRIVATE isw_par isw_flags)
    target_link_options(fuzz_${f} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()

isw_add_script_test(resume_badinput resume_badinput.sh LABELS script)

# One writer per output: two runs at once, kill -9 and rerun, a node's lock (tests/run_lock.sh).
isw_add_script_test(run_lock run_lock.sh LABELS script)
set_tests_properties(run_lock PROPERTIES PROCESSORS 2 TIMEOUT 600)
