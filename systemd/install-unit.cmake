# Writes cosmikd.service for the prefix being installed to and installs it. Run by `cmake --install`
# and by cpack through install(CODE) in systemd/CMakeLists.txt, which sets
#   COSMIK_UNIT_TEMPLATE     cosmikd.service.in
#   COSMIK_UNIT_WORK_DIR     where the configured copies go (one per prefix: a `cpack` beside a
#                            `cmake --install` never installs the other's copy)
#   COSMIK_UNIT_INSTALL_DIR  the unit directory, and COSMIK_BINDIR, COSMIK_DOCDIR, COSMIK_DATADIR:
#                            install directories, relative to the prefix (or absolute)
foreach(dir IN ITEMS BINDIR DOCDIR DATADIR)
  cmake_path(ABSOLUTE_PATH COSMIK_${dir} BASE_DIRECTORY "${CMAKE_INSTALL_PREFIX}" NORMALIZE
             OUTPUT_VARIABLE COSMIK_INSTALL_FULL_${dir})
endforeach()
cmake_path(ABSOLUTE_PATH COSMIK_UNIT_INSTALL_DIR BASE_DIRECTORY "${CMAKE_INSTALL_PREFIX}" NORMALIZE
           OUTPUT_VARIABLE unit_dir)
set(unit "${COSMIK_UNIT_WORK_DIR}/${CMAKE_INSTALL_PREFIX}/cosmikd.service")
cmake_path(NORMAL_PATH unit)
configure_file("${COSMIK_UNIT_TEMPLATE}" "${unit}" @ONLY)
# file(INSTALL) adds DESTDIR and records the file in install_manifest.txt.
file(INSTALL DESTINATION "${unit_dir}" TYPE FILE FILES "${unit}")
