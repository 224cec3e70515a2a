# cdp-bench: Google Benchmark timings of planning decisions and of loading a map.
find_package(benchmark REQUIRED)
add_executable(cdp-bench planner_bench.cpp)
target_link_libraries(cdp-bench PRIVATE cdp_engine benchmark::benchmark cdp_warnings)
target_compile_definitions(cdp-bench PRIVATE CDP_MAPS_DIR="${CDP_MAPS_DIR}")
