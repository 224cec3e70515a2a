# The session library: what the server and its clients share above the engine. The wire protocol
# (docs/protocol.md: the message structs, their JSON and their parsers, both ways), what each role
# is sent about the game (role_views), and the session log (SQLite) with its export. No network,
# no GUI: the server, the desktop client and the tests link it without Beast or ImGui.
find_package(SQLite3 REQUIRED)

add_library(cdp_session
  src/protocol.cpp
  src/decision_questions.cpp
  src/session_log.cpp
  src/export_command.cpp
  src/role_views.cpp
  src/study_plan.cpp
  src/study_log.cpp
  src/study_report.cpp
)
target_include_directories(cdp_session PUBLIC include)
target_link_libraries(cdp_session PUBLIC cdp_engine nlohmann_json::nlohmann_json SQLite::SQLite3
                                  PRIVATE yaml-cpp cdp_warnings)
