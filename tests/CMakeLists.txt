# One test file per engine source, each added with one line (see cdp_test below).
include(GoogleTest)

# The test files compile at -O0 in every build: their run time is spent in the libraries they
# test, which keep their optimisation (-O3, or -O1 under the sanitizers), while optimising the
# test files themselves (GoogleTest's and Beast's templates, instantiated in each) was half of a
# build's compile time: a server test takes 27 s at -O0 against 63 s at -O1 under the sanitizers.
add_compile_options(-O0)

function(cdp_test name)
  add_executable(${name} engine/${name}.cpp)
  target_link_libraries(${name} PRIVATE cdp_engine GTest::gtest_main cdp_warnings)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE CDP_MAPS_DIR="${CDP_MAPS_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

cdp_test(grid_test)
cdp_test(distances_test)
cdp_test(visibility_test)
cdp_test(world_test)
cdp_test(match_test)
cdp_test(behavior_tree_test)
cdp_test(strategy_test)
cdp_test(random_exploration_test)
cdp_test(map_file_test)
cdp_test(render_test)
cdp_test(maps_test)
cdp_test(conformance_test)
cdp_test(episode_test)
cdp_test(experiment_test)
cdp_test(mechanism_test)
cdp_test(paired_test)
cdp_test(advantage_figure_test)
cdp_test(means_figure_test)
cdp_test(rules_test)
cdp_test(sweep_test)
cdp_test(policy_bank_test)
cdp_test(belief_test)
cdp_test(cdp_map_test)
cdp_test(rhp_planner_test)
cdp_test(rhp_subtree_test)
cdp_test(decision_case_test)
cdp_test(watch_seeker_test)
cdp_test(seekers_test)
cdp_test(seeker_settings_test)
cdp_test(match_runner_test)
cdp_test(ros_map_test)

# The command line, as a user meets it: exit codes and messages of cdp-sim.
add_subdirectory(sim)

# The session library: the protocol and the session log (see session/CMakeLists.txt).
add_subdirectory(session)
# The game server (see server/CMakeLists.txt).
add_subdirectory(server)
add_subdirectory(desktop)

# libFuzzer targets, in the sanitizer build made with clang (see tests/fuzz/CMakeLists.txt).
option(CDP_FUZZ "Build the fuzz targets (a sanitizer build with clang only)" ON)
if(CDP_FUZZ AND CDP_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  add_subdirectory(fuzz)
endif()

# The web client: unit tests and browser tests (see tests/web/CMakeLists.txt).
add_subdirectory(web)
