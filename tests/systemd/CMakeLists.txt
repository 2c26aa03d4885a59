# Installs the daemon component into a scratch DESTDIR and checks the installed unit with
# `systemd-analyze verify` plus the settings real time depends on (verify-unit).
find_program(SYSTEMD_ANALYZE_EXECUTABLE systemd-analyze)
if(NOT SYSTEMD_ANALYZE_EXECUTABLE OR NOT TARGET cosmikd)
  message(STATUS "tests/systemd: no systemd-analyze or no cosmikd target; unit test skipped")
  return()
endif()
# It installs and starts cosmikd.
cosmik_test_needs(cosmikd)
add_test(NAME systemd_unit_verify
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/verify-unit ${CMAKE_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/destdir
          ${CMAKE_INSTALL_PREFIX}/${COSMIK_SYSTEMD_UNIT_DIR}/cosmikd.service
          ${CMAKE_INSTALL_PREFIX}/${COSMIK_SYSUSERS_DIR}/cosmik.conf)
set_tests_properties(systemd_unit_verify PROPERTIES ENVIRONMENT CMAKE_COMMAND=${CMAKE_COMMAND})
