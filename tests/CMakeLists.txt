# One test file per engine source, each added with one line (see cdp_test below).
include(GoogleTest)

function(cdp_test name)
  add_executable(${name} engine/${name}.cpp)
  target_link_libraries(${name} PRIVATE cdp_engine GTest::gtest_main cdp_warnings)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE CDP_MAPS_DIR="${CDP_MAPS_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()
