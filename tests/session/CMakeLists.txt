# One test file per source of the session library (session/src/), each added with one line:
#   cdp_session_test(NAME)
# builds tests/session/NAME.cpp against the session library. Each GoogleTest case is its own
# ctest entry.
find_package(Threads REQUIRED)

function(cdp_session_test name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE cdp_session nlohmann_json::nlohmann_json Threads::Threads
                                        GTest::gtest_main cdp_warnings)
  target_compile_definitions(${name} PRIVATE CDP_MAPS_DIR="${CDP_MAPS_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

cdp_session_test(protocol_test)
cdp_session_test(session_log_test)
cdp_session_test(role_views_test)
cdp_session_test(wire_golden_test)
cdp_session_test(study_plan_test)
cdp_session_test(study_log_test)
cdp_session_test(study_report_test)
cdp_session_test(debugger_replies_test)
cdp_session_test(decision_questions_test)
target_compile_definitions(wire_golden_test PRIVATE CDP_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden")
target_compile_definitions(debugger_replies_test PRIVATE CDP_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden")
