# The web client: TypeScript built with Vite into ${CMAKE_BINARY_DIR}/web, which cdp-server serves
# by default. Packages come from npm at the versions in package-lock.json (`npm ci`); nothing is
# fetched at run time.
find_program(NPM npm)
find_program(NODE node)
if(NOT NPM OR NOT NODE)
  message(FATAL_ERROR "The web client needs Node.js and npm (scripts/setup installs them).")
endif()

set(WEB_DIR ${CMAKE_CURRENT_SOURCE_DIR})
set(WEB_OUT ${CMAKE_BINARY_DIR}/web)

# npm ci again only when the lock file changes. node_modules is the source folder's, shared by
# every build folder (the release and the sanitizer build), so a copy of the lock file it was
# installed from is kept in it and a second build folder does not install it all again.
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/npm-ci.stamp
  COMMAND sh -c "cmp -s package-lock.json node_modules/.installed-lock.json || { ${NPM} ci --no-audit --no-fund --loglevel=error && cp package-lock.json node_modules/.installed-lock.json; }"
  COMMAND ${CMAKE_COMMAND} -E touch ${CMAKE_CURRENT_BINARY_DIR}/npm-ci.stamp
  DEPENDS ${WEB_DIR}/package.json ${WEB_DIR}/package-lock.json
  WORKING_DIRECTORY ${WEB_DIR}
  COMMENT "Installing the web client's npm packages"
  VERBATIM)

# Recursive: the inspector's panels are in src/inspect/.
file(GLOB_RECURSE WEB_SOURCES CONFIGURE_DEPENDS ${WEB_DIR}/src/*.ts ${WEB_DIR}/src/*.css)
set(WEB_PAGES ${WEB_DIR}/index.html ${WEB_DIR}/play/index.html ${WEB_DIR}/inspect/index.html
              ${WEB_DIR}/study/index.html ${WEB_DIR}/dashboard/index.html)
# The look both clients share (assets/README.md): style.json is imported by src/style.ts, and the
# fonts and sounds are bundled, so a change to any of them builds the web client again.
get_filename_component(ASSETS_DIR ${WEB_DIR}/../../assets ABSOLUTE)
file(GLOB WEB_ASSETS CONFIGURE_DEPENDS ${ASSETS_DIR}/style.json ${ASSETS_DIR}/fonts/* ${ASSETS_DIR}/sounds/*)
add_custom_command(
  OUTPUT ${WEB_OUT}/index.html
  COMMAND ${CMAKE_COMMAND} -E env CDP_WEB_OUT_DIR=${WEB_OUT} ${NPM} run --silent build
  DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/npm-ci.stamp ${WEB_SOURCES} ${WEB_PAGES} ${WEB_ASSETS}
          ${WEB_DIR}/vite.config.ts ${WEB_DIR}/tsconfig.json
  WORKING_DIRECTORY ${WEB_DIR}
  COMMENT "Building the web client (tsc + vite)"
  VERBATIM)
add_custom_target(web_client ALL DEPENDS ${WEB_OUT}/index.html)

# cdp-server serves this build's web client unless --web-root says otherwise.
target_compile_definitions(cdp-server PRIVATE CDP_WEB_ROOT="${WEB_OUT}")
add_dependencies(cdp-server web_client)
# Its tests: tests/web/CMakeLists.txt.
