# The cdp-sim command line, as a user meets it: exit codes, messages and outputs. One ctest entry
# per case of cli_test.sh, so that a failure names the case.
set(cdp_cli_cases
  validate_shipped
  validate_bad
  maps
  render
  play_deterministic
  play_seed_matters
  play_tree
  play_bad_strategy
  play_bad_map
  import_ros
  import_ros_errors
  sweep_shards_join
  sweep_merge_wrong_flags
  sweep_merge_other_seed
  sweep_bad_axis
  experiment_rules
  experiment_map_step_limits
  experiment_shards_merge
  play_paper_rules
  switching_help
  seeker_flags
  plan_cases
  plan_case_differs
  plan_case_errors
)
foreach(case IN LISTS cdp_cli_cases)
  add_test(NAME cdp_sim_cli.${case}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh ${case}
                   $<TARGET_FILE:cdp-sim> ${CDP_MAPS_DIR})
endforeach()

# The study's report library (engine/sim/report/): one test file per source, as for the engine.
function(cdp_report_test name)
  add_executable(report_${name} report/${name}.cpp)
  target_link_libraries(report_${name} PRIVATE cdp_study_report GTest::gtest_main cdp_warnings)
  target_include_directories(report_${name} PRIVATE ${CMAKE_SOURCE_DIR}/tests)
  gtest_discover_tests(report_${name} DISCOVERY_TIMEOUT 60)
endfunction()

cdp_report_test(format_test)
cdp_report_test(episodes_csv_test)
cdp_report_test(gnuplot_test)
cdp_report_test(experiment_test)
cdp_report_test(paired_test)
cdp_report_test(mechanism_test)
cdp_report_test(sweep_test)
