# Smoke run of the benchmark program (issue 6): tiny sizes, few steps, both a fluid and a two-phase case; checks the
# JSON/CSV records, not the timings.
if(TARGET gransph_bench)
  find_package(Python3 COMPONENTS Interpreter REQUIRED)
  add_test(NAME benchmarks.smoke
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_bench_smoke.py $<TARGET_FILE:gransph_bench>)
  set_tests_properties(benchmarks.smoke PROPERTIES TIMEOUT 300 LABELS benchmarks)
endif()
# The bed-load run-time-against-error script (tiny spacings, 0.03 s).
if(TARGET gransph_poiseuille_bedload)
  find_package(Python3 COMPONENTS Interpreter REQUIRED)
  add_test(NAME benchmarks.bedload_runtime_smoke
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_bedload_runtime_smoke.py
                   $<TARGET_FILE_DIR:gransph_poiseuille_bedload>/../..)
  set_tests_properties(benchmarks.bedload_runtime_smoke PROPERTIES TIMEOUT 300 LABELS benchmarks)
endif()
