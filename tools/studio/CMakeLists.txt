# tools/studio: the live style studio (stylecost studio): the planning API (studio.cc) and its
# web server (studio_server.cc). The page's 3D view is three.js from npm, vendored here at build
# time from package-lock.json (nothing is fetched at run time).
set(STUDIO_VENDOR ${CMAKE_CURRENT_BINARY_DIR}/web)
find_program(STYLECOST_NPM npm)
if(STYLECOST_NPM)
  add_custom_command(OUTPUT ${STUDIO_VENDOR}/node_modules/three/build/three.module.js
    COMMAND ${CMAKE_COMMAND} -E make_directory ${STUDIO_VENDOR}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/package.json
      ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json ${STUDIO_VENDOR}/
    COMMAND ${STYLECOST_NPM} ci --prefix ${STUDIO_VENDOR} --no-audit --no-fund --ignore-scripts
      --loglevel=error
    COMMAND ${CMAKE_COMMAND} -E touch ${STUDIO_VENDOR}/node_modules/three/build/three.module.js
    DEPENDS package.json package-lock.json
    COMMENT "Vendoring three.js from npm (tools/studio/package-lock.json)")
  add_custom_target(stylecost_studio_vendor ALL
    DEPENDS ${STUDIO_VENDOR}/node_modules/three/build/three.module.js)
else()
  message(WARNING "npm not found: the studio's 3D view (three.js) is not vendored; "
    "tools/scripts/bootstrap.sh installs npm")
endif()
add_library(stylecost_studio studio.cc studio_server.cc)
target_include_directories(stylecost_studio PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(stylecost_studio PUBLIC stylecost_runner stylecost_cli_util PRIVATE stylecost_people stylecost_sim
  PkgConfig::HTTPLIB mujoco::mujoco)
target_compile_definitions(stylecost_studio PRIVATE STYLECOST_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  STYLECOST_STUDIO_VENDOR_DIR="${STUDIO_VENDOR}/node_modules/three")
if(STYLECOST_NPM)
  add_dependencies(stylecost_studio stylecost_studio_vendor)
endif()
