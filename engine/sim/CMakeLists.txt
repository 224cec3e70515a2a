# The study's files (CSV, Markdown, JSON, gnuplot data and scripts, pictures): the engine computes
# the study, and this library of cdp-sim writes and reads what it computed. A library of its own
# so that its tests link it without the command line.
add_library(cdp_study_report STATIC
  report/format.cpp
  report/episodes_csv.cpp
  report/gnuplot.cpp
  report/experiment.cpp
  report/paired.cpp
  report/mechanism.cpp
  report/sweep.cpp
)
target_include_directories(cdp_study_report PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cdp_study_report PUBLIC cdp_engine nlohmann_json::nlohmann_json PRIVATE cdp_warnings)

# cdp-sim: the headless command line over the engine (maps, validation, pictures, games).
add_executable(cdp-sim main.cpp play.cpp plan_text.cpp plan_case.cpp method_options.cpp experiment.cpp sweep.cpp import_ros.cpp)
target_link_libraries(cdp-sim PRIVATE cdp_study_report cdp_engine CLI11::CLI11 nlohmann_json::nlohmann_json cdp_warnings)
target_compile_definitions(cdp-sim PRIVATE CDP_DEFAULT_MAPS_DIR="${CDP_MAPS_DIR}")
