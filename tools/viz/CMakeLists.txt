# cosmik-viz: the live 3D view (server: civetweb; page: three.js + uPlot, bundled by esbuild).
# Debian's civetweb-config.cmake also imports the `civetweb` server program (package civetweb)
# and fails without it, so the library is found directly.
find_path(COSMIK_CIVETWEB_INCLUDE_DIR civetweb.h)
find_library(COSMIK_CIVETWEB_LIBRARY civetweb)
if(NOT COSMIK_CIVETWEB_INCLUDE_DIR OR NOT COSMIK_CIVETWEB_LIBRARY)
  message(FATAL_ERROR "civetweb not found (install libcivetweb-dev; tools/setup-deps does)")
endif()
add_library(cosmik_civetweb UNKNOWN IMPORTED)
set_target_properties(cosmik_civetweb PROPERTIES
  IMPORTED_LOCATION ${COSMIK_CIVETWEB_LIBRARY}
  INTERFACE_INCLUDE_DIRECTORIES ${COSMIK_CIVETWEB_INCLUDE_DIR})

add_library(cosmik_viz_lib STATIC
  channel_store.cpp
  frame_json.cpp
  listen_address.cpp
  log_playback.cpp
  recording_page.cpp
  robot_view.cpp
  view_frame.cpp
  web_root.cpp
  web_server.cpp)
target_include_directories(cosmik_viz_lib PUBLIC ${CMAKE_SOURCE_DIR})
# cosmik_daemon: the daemon's config reader and its human motion fit; cosmik_cli_lib: the names
# of modes, phases, goal states and faults as cosmik-cli prints them.
target_link_libraries(cosmik_viz_lib PUBLIC cosmik_daemon cosmik_cli_lib cosmik_model cosmik_geometry cosmik_lcmtypes
  nlohmann_json::nlohmann_json cosmik_civetweb Threads::Threads)

add_executable(cosmik-viz main.cpp)
target_link_libraries(cosmik-viz PRIVATE cosmik_viz_lib CLI11::CLI11)

# The page. npm ci installs the locked packages (package-lock.json) into the build tree, with
# npm's cache there too and no install scripts; esbuild bundles the page into
# <build>/share/cosmik/viz, where cosmik-viz finds it (<bin>/../share/cosmik/viz). Nothing is
# fetched when the page runs.
find_program(COSMIK_NPM npm REQUIRED)
find_program(COSMIK_NODE node REQUIRED)
set(viz_web_src ${CMAKE_CURRENT_SOURCE_DIR}/web)
set(viz_node_dir ${CMAKE_CURRENT_BINARY_DIR}/web)
set(COSMIK_VIZ_NODE_MODULES ${viz_node_dir}/node_modules CACHE INTERNAL "node_modules of the page and its check")
set(viz_web_out ${CMAKE_BINARY_DIR}/share/cosmik/viz)
file(MAKE_DIRECTORY ${viz_node_dir})  # npm ci's working directory
add_custom_command(
  OUTPUT ${viz_node_dir}/node_modules/.package-lock.json
  COMMAND ${CMAKE_COMMAND} -E copy ${viz_web_src}/package.json ${viz_web_src}/package-lock.json ${viz_node_dir}
  COMMAND ${COSMIK_NPM} ci --ignore-scripts --no-audit --no-fund --loglevel=error --cache ${CMAKE_BINARY_DIR}/npm-cache
  WORKING_DIRECTORY ${viz_node_dir}
  DEPENDS ${viz_web_src}/package.json ${viz_web_src}/package-lock.json
  COMMENT "npm ci: the page's locked packages (three, uplot, esbuild, puppeteer-core)"
  VERBATIM)
file(GLOB viz_page_sources CONFIGURE_DEPENDS ${viz_web_src}/src/*.js ${viz_web_src}/src/*.css)
add_custom_command(
  OUTPUT ${viz_web_out}/viz.js ${viz_web_out}/viz.css ${viz_web_out}/index.html
  COMMAND ${CMAKE_COMMAND} -E make_directory ${viz_web_out}
  COMMAND ${CMAKE_COMMAND} -E env NODE_PATH=${viz_node_dir}/node_modules
          ${COSMIK_NODE} ${viz_node_dir}/node_modules/esbuild/bin/esbuild ${viz_web_src}/src/main.js
          --bundle --minify --format=iife --target=es2020 --log-level=warning --outfile=${viz_web_out}/viz.js
  COMMAND ${CMAKE_COMMAND} -E copy ${viz_web_src}/src/index.html ${viz_web_out}/index.html
  DEPENDS ${viz_node_dir}/node_modules/.package-lock.json ${viz_page_sources} ${viz_web_src}/src/index.html
  COMMENT "esbuild: the cosmik-viz page"
  VERBATIM)
add_custom_target(cosmik_viz_web ALL DEPENDS ${viz_web_out}/viz.js ${viz_web_out}/index.html)
add_dependencies(cosmik-viz cosmik_viz_web)
