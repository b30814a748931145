# Python tools on fake run folders: the plotting tools (tools/plot_point_a.py, plot_front.py, plot_profiles.py) and
# validation/long_run/deposit_regions.py.
# Needs Python 3 with numpy, h5py and matplotlib (tools/requirements.txt); fails if they are missing.
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME tools.plot_tools COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_plot_tools.py)
set_tests_properties(tools.plot_tools PROPERTIES TIMEOUT 120 LABELS tools ENVIRONMENT MPLBACKEND=Agg)
# validation/long_run/deposit_regions.py (issue 7, item 5) on synthetic frames and checkpoints.
add_test(NAME tools.long_run_tools COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_long_run_tools.py)
set_tests_properties(tools.long_run_tools PROPERTIES TIMEOUT 120 LABELS tools)
