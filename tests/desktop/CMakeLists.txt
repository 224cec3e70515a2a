# The desktop client's tests: its logic without a window (client_logic_test), and the client
# itself under Xvfb with Mesa's software OpenGL against a cdp-server child (client_xvfb_test).
include(GoogleTest)
find_package(Boost 1.74 REQUIRED)
find_package(Threads REQUIRED)

add_executable(client_logic_test client_logic_test.cpp)
target_link_libraries(client_logic_test PRIVATE cdp_client_core GTest::gtest_main cdp_warnings)
target_compile_definitions(client_logic_test PRIVATE CDP_MAPS_DIR="${CDP_MAPS_DIR}")
gtest_discover_tests(client_logic_test DISCOVERY_TIMEOUT 60)

# The client under Xvfb (Mesa's software OpenGL) against a cdp-server child. Without xvfb-run
# the window tests skip, saying so; the command-line tests run everywhere.
find_program(XVFB_RUN xvfb-run)
if(NOT XVFB_RUN)
  set(XVFB_RUN "")
endif()
add_executable(client_xvfb_test client_xvfb_test.cpp)
target_link_libraries(client_xvfb_test PRIVATE Boost::headers nlohmann_json::nlohmann_json cdp_opencv Threads::Threads
                                               GTest::gtest_main cdp_warnings)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(client_xvfb_test PRIVATE -Wno-maybe-uninitialized)
endif()
target_compile_definitions(client_xvfb_test PRIVATE CDP_CLIENT="$<TARGET_FILE:cdp-client>"
                                                    CDP_SERVER="$<TARGET_FILE:cdp-server>" XVFB_RUN="${XVFB_RUN}")
add_dependencies(client_xvfb_test cdp-client cdp-server)
# Mesa, GLFW and X allocate for the process's life and leave it to the exit; LeakSanitizer is
# told so for those libraries only (lsan.supp), never for ours. One X server at a time: xvfb-run
# -a picks a free display, but two starting at once can pick the same.
gtest_discover_tests(client_xvfb_test DISCOVERY_TIMEOUT 60
                     PROPERTIES RESOURCE_LOCK xvfb TIMEOUT 300
                                ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0")
