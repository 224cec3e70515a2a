# One test file per server source, each added with one line:
#   cdp_server_test(NAME [LIBRARY...])
# builds tests/server/NAME.cpp against the session library, and the LIBRARYs given (cdp_server,
# cdp_engine, ...) for a test that needs more. Each GoogleTest case is its own ctest entry.
# room, websocket_session and http_session are tested through a whole server in-process
# (test_server.hpp, which also runs server.cpp's start and stop in every one of them); listener,
# server_state, step_stats, step_pacing and room_members on their own (room_messages.cpp with
# room.cpp); main by cli_test.sh against the built cdp-server.
find_package(Threads REQUIRED)

# cdp_server_test(NAME [SERIAL] LIBRARY...): SERIAL runs its cases alone, not beside the suite's
# other tests on the two cores.
function(cdp_server_test name)
  cmake_parse_arguments(ARG "SERIAL" "" "" ${ARGN})
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARG_UNPARSED_ARGUMENTS} cdp_session nlohmann_json::nlohmann_json
                                        Threads::Threads GTest::gtest_main cdp_warnings)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
  target_compile_definitions(${name} PRIVATE CDP_MAPS_DIR="${CDP_MAPS_DIR}")
  if(ARG_SERIAL)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES RUN_SERIAL TRUE)
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

cdp_server_test(http_session_test cdp_server)
cdp_server_test(websocket_session_test cdp_server)
cdp_server_test(room_test cdp_server)
cdp_server_test(server_state_test cdp_server)
cdp_server_test(step_stats_test cdp_server)
cdp_server_test(step_pacing_test cdp_server)
cdp_server_test(room_members_test cdp_server)
cdp_server_test(listener_test cdp_server)
cdp_server_test(rate_limits_test cdp_server)
# The soak test's hiders wait at most 20 s for a message; beside the desktop client's Xvfb tests
# (software OpenGL) under the sanitizers, one waited that long once. Alone it takes 4.5 s.
cdp_server_test(soak_test SERIAL cdp_server)
cdp_server_test(log_writer_test cdp_server)
cdp_server_test(study_runner_test cdp_server)
cdp_server_test(debugger_test cdp_server)

# The cdp-server command line: flags and their errors, a real start that serves the web client and
# the room --open-room made, export's errors, a kill -9 mid-game and the restart that closes its
# session. One ctest entry per case of cli_test.sh.
foreach(case bad_flags serves_web_client_and_open_room export_errors closes_interrupted_sessions)
  add_test(NAME cdp_server_cli.${case}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh ${case} $<TARGET_FILE:cdp-server>
                   ${CDP_MAPS_DIR} ${CMAKE_BINARY_DIR}/web)
endforeach()

# A kill -9 under load (cdp-server-load, built with the benchmarks): 200 rooms stepping every
# 50 ms with a spectator each, the server killed after 4 s; every step a spectator was shown must
# be in the log, though the log's writer commits the rooms' steps in groups.
if(TARGET cdp-server-load)
  add_test(NAME cdp_server_load.kill_9_keeps_every_step_shown
           COMMAND cdp-server-load --rooms 200 --spectators 200 --period-ms 50 --steps 1000
                   --map large-sparse-room --kill-after 4)
endif()
