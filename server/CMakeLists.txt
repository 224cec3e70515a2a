# The game server: rooms, the authoritative step, HTTP + WebSocket (Boost.Beast). The protocol and
# the session log it writes are the session library's (session/).
# The server proper (all but main), a library so that the tests run it in-process.
find_package(Boost 1.74 REQUIRED)
find_package(spdlog REQUIRED)
find_package(Threads REQUIRED)
add_library(cdp_server
  src/room.cpp
  src/room_messages.cpp
  src/room_debugger.cpp
  src/step_pacing.cpp
  src/rate_limits.cpp
  src/websocket_session.cpp
  src/http_session.cpp
  src/listener.cpp
  src/server_state.cpp
  src/server.cpp
  src/step_stats.cpp
  src/log_writer.cpp
  src/study_runner.cpp
)
target_include_directories(cdp_server PUBLIC src)
target_link_libraries(cdp_server PUBLIC cdp_session cdp_engine Boost::headers nlohmann_json::nlohmann_json
                                        spdlog::spdlog Threads::Threads PRIVATE cdp_warnings)
# GCC 12 at -O2 with the sanitizers reports -Wmaybe-uninitialized inside Beast's HTTP parser
# (boost::optional in basic_parser.hpp), a false positive in code that is not ours; every user of
# Beast here gets the exemption.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(cdp_server PUBLIC -Wno-maybe-uninitialized)
endif()

add_executable(cdp-server src/main.cpp)
target_link_libraries(cdp-server PRIVATE cdp_server CLI11::CLI11 cdp_warnings)
target_compile_definitions(cdp-server PRIVATE CDP_MAPS_DIR="${CDP_MAPS_DIR}")

if(CDP_BUILD_BENCHMARKS)
  # The load generator: N rooms with simulated hiders plus M spectators against a child cdp-server.
  add_executable(cdp-server-load bench/load.cpp)
  target_link_libraries(cdp-server-load PRIVATE cdp_session Boost::headers nlohmann_json::nlohmann_json CLI11::CLI11 Threads::Threads
                                                cdp_warnings)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(cdp-server-load PRIVATE -Wno-maybe-uninitialized)
  endif()
  # What a planner debugger's question costs: the subtree's time and bytes (Google Benchmark).
  find_package(benchmark REQUIRED)
  add_executable(cdp-debugger-bench bench/debugger_bench.cpp)
  target_link_libraries(cdp-debugger-bench PRIVATE cdp_session benchmark::benchmark cdp_warnings)
  target_compile_definitions(cdp-debugger-bench PRIVATE CDP_MAPS_DIR="${CDP_MAPS_DIR}")
  # The situations it times are cdp-bench's (engine/bench/planning_situations.hpp).
  target_include_directories(cdp-debugger-bench PRIVATE ${CMAKE_SOURCE_DIR}/engine/bench)
  # A pilot of a study with simulated participants (the paper's simulated human in each game).
  add_executable(cdp-study-dry-run bench/study_dry_run.cpp)
  target_link_libraries(cdp-study-dry-run PRIVATE cdp_session Boost::headers nlohmann_json::nlohmann_json CLI11::CLI11 Threads::Threads
                                                  cdp_warnings)
  target_compile_definitions(cdp-study-dry-run PRIVATE CDP_MAPS_DIR="${CDP_MAPS_DIR}")
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(cdp-study-dry-run PRIVATE -Wno-maybe-uninitialized)
  endif()
endif()
