# The Debian package of this tree (systemd/CMakeLists.txt), end to end: cpack, lintian, then
# apt-get install on this machine, checks of what it installed, purge (deb-install). Left out
# of an instrumented tree: cpack builds and installs every program, sanitized ones are not what a
# robot PC installs.
if(COSMIK_SANITIZE OR NOT TARGET cosmikd)
  return()
endif()
add_test(NAME package_deb_install
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/deb-install ${CMAKE_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/scratch)
# Exit 77: a tool it needs is missing, or it does not run as root (it says which).
set_tests_properties(package_deb_install PROPERTIES RUN_SERIAL TRUE SKIP_RETURN_CODE 77 TIMEOUT 900
  ENVIRONMENT CPACK_COMMAND=${CMAKE_CPACK_COMMAND})
