# The web client's tests, kept beside its code in client/web (they use its npm packages):
#   web_unit          the client's logic (ray casting, controls, tree layout) and protocol.ts
#                     against tests/session/golden, in Node, with Vitest
#   web_e2e_play      the lobby, a whole game with the keyboard, the hider's information hiding
#   web_e2e_inspect   the live inspector (belief, tree, pause and step), the token
#   web_e2e_study     a participant's whole run of a study (study-two-conditions.yaml): the
#                     pages of every stage, reloads, held keys, no condition shown, the export
#   web_e2e_dashboard the operator's study dashboard (study-two-conditions.yaml): the rows, the
#                     live room and its Watch link, a dropped connection's alert, the download,
#                     aborting a game, the token's form, the lobby's link
#   web_e2e_debugger  the planner debugger: the timeline, a node opened three levels down,
#                     Baseline 2's what-if, a breakpoint, a decision exported as a case
# The browser tests drive Debian's Chromium (playwright-core) against this build's cdp-server and
# write their screenshots to build/screenshots/.
find_program(NODE node REQUIRED)
set(WEB_DIR ${CMAKE_SOURCE_DIR}/client/web)

add_test(NAME web_unit COMMAND ${WEB_DIR}/node_modules/.bin/vitest run --reporter=verbose
         WORKING_DIRECTORY ${WEB_DIR})
foreach(suite play inspect study dashboard debugger)
  add_test(NAME web_e2e_${suite} COMMAND ${NODE} --test e2e/${suite}.test.mjs WORKING_DIRECTORY ${WEB_DIR})
  set_tests_properties(web_e2e_${suite} PROPERTIES
    TIMEOUT 300
    ENVIRONMENT "CDP_SERVER=$<TARGET_FILE:cdp-server>;CDP_WEB_ROOT=${CMAKE_BINARY_DIR}/web;CDP_SCREENSHOTS=${CMAKE_BINARY_DIR}/screenshots;CDP_STUDY_FILE=${CMAKE_CURRENT_SOURCE_DIR}/study-two-conditions.yaml")
endforeach()
