# cdp-client: the desktop client (Dear ImGui + GLFW + OpenGL 3), one more client of the engine
# and of the protocol. cdp_client_core is everything but the window (the snapshot, the network
# thread, replay, the panels' logic), so that the tests use it without a display.
find_package(Boost 1.74 REQUIRED)
find_package(Threads REQUIRED)
find_package(OpenGL REQUIRED)
pkg_check_modules(GLFW3 REQUIRED IMPORTED_TARGET glfw3)
# Debian's libimgui-dev ships imgui and its backends (imgui_impl_glfw, imgui_impl_opengl3) in
# one static library, built without our warnings, over libstb (pkg-config imgui names both).
# An imported target's headers are SYSTEM headers, so our warnings do not reach into imgui's.
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
find_path(IMGUI_BACKENDS_DIR imgui_impl_glfw.h PATHS ${IMGUI_INCLUDE_DIRS} PATH_SUFFIXES backends REQUIRED NO_DEFAULT_PATH)
add_library(cdp_imgui INTERFACE)
target_include_directories(cdp_imgui SYSTEM INTERFACE ${IMGUI_BACKENDS_DIR})
target_link_libraries(cdp_imgui INTERFACE PkgConfig::IMGUI PkgConfig::GLFW3 OpenGL::GL ${CMAKE_DL_LIBS})

# The one look both clients share (assets/README.md): assets/style.json compiled in, read again
# whenever it changes.
set(CDP_ASSETS_DIR ${CMAKE_SOURCE_DIR}/assets)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CDP_ASSETS_DIR}/style.json)
file(READ ${CDP_ASSETS_DIR}/style.json CDP_STYLE_JSON)
configure_file(src/model/style_json.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/style_json.cpp @ONLY)

add_library(cdp_client_core
  src/model/snapshot.cpp
  src/model/style.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/generated/style_json.cpp
  src/model/debugger_state.cpp
  src/net/ws_url.cpp
  src/net/connection.cpp
  src/replay/replay.cpp
  src/logic/tree_layout.cpp
  src/logic/watch_view.cpp
  src/logic/heatmap.cpp
  src/logic/first_person.cpp
  src/logic/plan_marks.cpp
  src/logic/hider_input.cpp
  src/logic/debugger_logic.cpp
)
target_include_directories(cdp_client_core PUBLIC src)
target_link_libraries(cdp_client_core PUBLIC cdp_session cdp_engine Boost::headers
                                             nlohmann_json::nlohmann_json Threads::Threads PRIVATE cdp_warnings)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # The same exemption as the server's: GCC 12 with the sanitizers warns inside Beast.
  target_compile_options(cdp_client_core PUBLIC -Wno-maybe-uninitialized)
endif()

add_executable(cdp-client
  src/app/main.cpp
  src/app/app.cpp
  src/app/screenshot.cpp
  src/panels/panel.cpp
  src/panels/map_panel.cpp
  src/panels/belief_panel.cpp
  src/panels/tree_panel.cpp
  src/panels/timings_panel.cpp
  src/panels/controls_panel.cpp
  src/panels/replay_panel.cpp
  src/panels/first_person_panel.cpp
  src/panels/first_person_scene.cpp
  src/panels/debugger_panel.cpp
)
target_link_libraries(cdp-client PRIVATE cdp_client_core cdp_imgui cdp_opencv CLI11::CLI11 cdp_warnings)
target_compile_definitions(cdp-client PRIVATE CDP_MAPS_DIR="${CDP_MAPS_DIR}" CDP_ASSETS_DIR="${CDP_ASSETS_DIR}")
