gransph_add_test(test_ouriemi test_ouriemi.cpp)
target_include_directories(test_ouriemi PRIVATE ${PROJECT_SOURCE_DIR}/validation/ouriemi)

# Self-test of the Python comparison metrics (validation/ouriemi/compare_profiles.py --self-test); registered only
# when a Python 3 interpreter with NumPy is available.
find_package(Python3 COMPONENTS Interpreter QUIET)
if(Python3_Interpreter_FOUND)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import numpy" RESULT_VARIABLE _gransph_numpy_rc
                  OUTPUT_QUIET ERROR_QUIET)
  if(_gransph_numpy_rc EQUAL 0)
    add_test(NAME ouriemi_metrics_selftest
             COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/validation/ouriemi/compare_profiles.py --self-test)
    set_tests_properties(ouriemi_metrics_selftest PROPERTIES LABELS test_ouriemi)
    execute_process(COMMAND ${Python3_EXECUTABLE} -c "import matplotlib" RESULT_VARIABLE _gransph_mpl_rc
                    OUTPUT_QUIET ERROR_QUIET)
    if(_gransph_mpl_rc EQUAL 0)
      add_test(NAME ouriemi_plot_runs COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_plot_runs.py)
      set_tests_properties(ouriemi_plot_runs PROPERTIES LABELS test_ouriemi ENVIRONMENT MPLBACKEND=Agg)
    endif()
  endif()
endif()
