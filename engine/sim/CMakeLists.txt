# cdp-sim: the headless command line over the engine (maps, validation, pictures, games).
add_executable(cdp-sim main.cpp play.cpp method_options.cpp experiment.cpp sweep.cpp import_ros.cpp)
target_link_libraries(cdp-sim PRIVATE cdp_engine CLI11::CLI11 nlohmann_json::nlohmann_json cdp_warnings)
target_compile_definitions(cdp-sim PRIVATE CDP_DEFAULT_MAPS_DIR="${CDP_MAPS_DIR}")
