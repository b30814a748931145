# Command-line tests (issue 7): run the real problem binaries and check the exit status, the message and the files
# left behind. One CTest test per case of test_cli.py (python3 tests/cli/test_cli.py --bin-dir ... --list).
# The binaries are targets of this project (problems/ is added before tests/), found through their build paths.
find_package(Python3 COMPONENTS Interpreter REQUIRED)

set(GRANSPH_CLI_CASES
    unknown_option
    unknown_config_key
    out_of_range
    unparsable_value
    dp_larger_than_domain
    slab_errors
    water_tank
    resume_3d
    unwritable_output
    resume_missing_checkpoint
    resume_other_problem
    help
    version
    normal_run
    max_steps
    sigterm_resume
    resume_equality
    resume_equality_verlet
    resume_keeps_series
    resume_other_parameters
    resume_changing
    no_duplicate_final_frame
    collapse_resume
    collapse_resume_verlet
    collapse_resume_lagged_strain
    collapse_resume_end_check_in_dt
    collapse_launch_ahead_outputs
    resume_vtp
    spheric_smoke)

# Cases that show a known engine bug: registered, but DISABLED until the engine is fixed (then move them above).
#   resume_keeps_series:       --resume rewrites diagnostics.h5/probes.h5 with only the rows after the checkpoint.
#   no_duplicate_final_frame:  the final frame is written twice when the last step also reached a frame time.
#   resume_other_parameters:   --resume ignores the parameters stored in the checkpoint; a run resumed without the
#                              same --scene.* options silently gets another h/domain and fails numerically (exit 3).
set(GRANSPH_CLI_KNOWN_BUGS)

foreach(case IN LISTS GRANSPH_CLI_CASES GRANSPH_CLI_KNOWN_BUGS)
  add_test(NAME cli.${case}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_cli.py
                   --bin-dir ${PROJECT_BINARY_DIR}/problems ${case})
  # 77: the case needs h5py and it is not importable.
  set_tests_properties(cli.${case} PROPERTIES TIMEOUT 120 SKIP_RETURN_CODE 77 LABELS cli)
endforeach()
foreach(case IN LISTS GRANSPH_CLI_KNOWN_BUGS)
  set_tests_properties(cli.${case} PROPERTIES DISABLED TRUE)
endforeach()
