# The desktop client's tests. One test file per source of client/desktop/src that holds logic,
# in the same folders, each added with one line:
#   cdp_client_test(FOLDER/NAME [LIBRARY...])
# builds FOLDER/NAME.cpp into client_NAME against cdp_client_core (no window, no display), and
# the LIBRARYs given for a test that needs more. Each GoogleTest case is its own ctest entry.
#   model/snapshot_test      model/snapshot: the messages applied, what contradicts the map refused
#   model/debugger_state_test  model/debugger_state: the debugger's answers merged, paths read
#   model/style_test         model/style: assets/style.json compiled in, read, refused naming the field
#   net/ws_url_test          net/ws_url: --connect's URL
#   net/connection_test      net/connection: pick_room, and the live link against an in-process
#                            cdp-server (tests/server/test_server.hpp)
#   replay/replay_test       replay/replay: a logged session rebuilt, plans included
#   logic/*_test             logic/tree_layout, watch_view, heatmap, first_person, plan_marks,
#                            hider_input, debugger_logic
#   panels/panel_test        panels/panel: the colours the panels share (built with imgui, no
#                            context); the other panels only draw, and are tested under Xvfb
# client_xvfb_test runs the client itself (app/: main, app, screenshot) under Xvfb with Mesa's
# software OpenGL against a cdp-server child. test_environment.hpp holds what several share.
include(GoogleTest)
find_package(Boost 1.74 REQUIRED)
find_package(Threads REQUIRED)

function(cdp_client_test path)
  get_filename_component(name ${path} NAME)
  add_executable(client_${name} ${path}.cpp)
  target_link_libraries(client_${name} PRIVATE ${ARGN} cdp_client_core GTest::gtest_main cdp_warnings)
  target_include_directories(client_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/tests)
  target_compile_definitions(client_${name} PRIVATE CDP_MAPS_DIR="${CDP_MAPS_DIR}")
  gtest_discover_tests(client_${name} DISCOVERY_TIMEOUT 60)
endfunction()

cdp_client_test(model/snapshot_test)
cdp_client_test(model/debugger_state_test)
cdp_client_test(model/style_test)
# It compares the style compiled in with assets/style.json.
target_compile_definitions(client_style_test PRIVATE CDP_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
cdp_client_test(net/ws_url_test)
cdp_client_test(net/connection_test cdp_server)
cdp_client_test(replay/replay_test)
cdp_client_test(logic/tree_layout_test)
cdp_client_test(logic/watch_view_test)
cdp_client_test(logic/heatmap_test)
cdp_client_test(logic/first_person_test)
# It reads (and with CDP_UPDATE_GOLDEN=1 writes) tests/clients/first-person-depths.json.
target_compile_definitions(client_first_person_test PRIVATE CDP_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
cdp_client_test(logic/plan_marks_test)
cdp_client_test(logic/hider_input_test)
cdp_client_test(logic/debugger_logic_test)
# panel.cpp is part of cdp-client, not of cdp_client_core: its test builds it in.
cdp_client_test(panels/panel_test cdp_imgui)
target_sources(client_panel_test PRIVATE ${CMAKE_SOURCE_DIR}/client/desktop/src/panels/panel.cpp)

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
# Under LeakSanitizer the client is started with Mesa's software driver preloaded. Mesa loads
# that driver with dlopen and unloads it at exit, before the leak check; the blocks it keeps
# until then would be reported with frames in an unmapped module, which no suppression can name.
# Preloaded, the driver stays mapped, its frames carry its name and lsan.supp's swrast_dri.so
# line matches them. Nothing of ours is hidden by it.
set(GL_DRIVER_TO_KEEP "")
if(CDP_SANITIZE)
  find_file(MESA_SWRAST_DRI swrast_dri.so PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/dri /usr/lib/dri NO_DEFAULT_PATH)
  if(MESA_SWRAST_DRI)
    set(GL_DRIVER_TO_KEEP "${MESA_SWRAST_DRI}")
  endif()
endif()
target_compile_definitions(client_xvfb_test PRIVATE CDP_CLIENT="$<TARGET_FILE:cdp-client>"
                                                    CDP_SERVER="$<TARGET_FILE:cdp-server>" XVFB_RUN="${XVFB_RUN}"
                                                    GL_DRIVER_TO_KEEP="${GL_DRIVER_TO_KEEP}"
                                                    CDP_SCREENSHOTS_DIR="${CMAKE_BINARY_DIR}/screenshots"
                                                    CDP_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(client_xvfb_test cdp-client cdp-server)
# Mesa, GLFW and X allocate for the process's life and leave it to the exit; LeakSanitizer is
# told so for those libraries only (lsan.supp), never for ours. One X server at a time: xvfb-run
# -a picks a free display, but two starting at once can pick the same.
gtest_discover_tests(client_xvfb_test DISCOVERY_TIMEOUT 60
                     PROPERTIES RESOURCE_LOCK xvfb TIMEOUT 300
                                ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0")
