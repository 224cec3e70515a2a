# The engine: a library with no network and no GUI. Everything else is a client of it.
add_library(cdp_engine
  src/world/grid.cpp
  src/world/distances.cpp
  src/world/visibility.cpp
  src/world/world.cpp
  src/world/hiding_spots.cpp
  src/game/rules.cpp
  src/game/match.cpp
  src/hider/behavior_tree.cpp
  src/hider/strategy.cpp
  src/inference/policy_bank.cpp
  src/inference/belief.cpp
  src/inference/cdp_map.cpp
  src/planning/random_exploration.cpp
  src/planning/rhp_planner.cpp
  src/planning/rhp_merged.cpp
  src/planning/rhp_watch.cpp
  src/planning/rhp_subtree.cpp
  src/planning/exact_search.cpp
  src/planning/watch_terms.cpp
  src/planning/seekers.cpp
  src/planning/seeker_settings.cpp
  src/play/match_runner.cpp
  src/study/episode.cpp
  src/study/experiment.cpp
  src/study/mechanism.cpp
  src/study/paired.cpp
  src/study/sweep.cpp
  src/io/map_file.cpp
  src/io/render.cpp
  src/io/advantage_figure.cpp
  src/io/means_figure.cpp
  src/io/ros_map.cpp
  src/io/decision_case.cpp
)
target_include_directories(cdp_engine PUBLIC include)
target_link_libraries(cdp_engine PUBLIC cdp_opencv Eigen3::Eigen PRIVATE yaml-cpp cdp_warnings)
# Settings as JSON (the rules, the seeker, the study's design), and the study's episodes run over
# threads. The study's files are cdp-sim's (sim/CMakeLists.txt).
find_package(Threads REQUIRED)
target_link_libraries(cdp_engine PRIVATE nlohmann_json::nlohmann_json Threads::Threads)

add_subdirectory(sim)
if(CDP_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
