# Installation and the Debian package: `cmake --install <build>` puts the binaries, the data they
# read at run time, the systemd unit, the system user and the example configs in place;
# `cpack -G DEB` in <build> packs the same tree. The unit's ExecStart is fixed when CMake
# configures, so choose the prefix then (-DCMAKE_INSTALL_PREFIX=/usr for a package), not with
# `cmake --install --prefix`.
include(GNUInstallDirs)

# Relative to the prefix: systemd reads units from /usr/lib and /usr/local/lib alike, and
# GNUInstallDirs' LIBDIR would be the multiarch library directory on Debian.
set(COSMIK_SYSTEMD_UNIT_DIR lib/systemd/system CACHE STRING "Install directory of cosmikd.service")
set(COSMIK_SYSUSERS_DIR lib/sysusers.d CACHE STRING "Install directory of the sysusers.d file")
# Absolute on purpose, whatever the prefix: the unit runs `cosmikd --config /etc/cosmik/cosmikd.yaml`
# and ConfigurationDirectory=cosmik is /etc/cosmik.
set(COSMIK_CONFIG_DIR /etc/cosmik)
# Data keeps its source-tree layout below share/cosmik, so COSMIK_DATA_DIR=<prefix>/share/cosmik
# resolves the same relative paths as the source tree does.
set(COSMIK_DATA_INSTALL_DIR ${CMAKE_INSTALL_DATADIR}/cosmik)
set(COSMIK_EXAMPLE_CONFIG ${CMAKE_CURRENT_SOURCE_DIR}/cosmikd.yaml CACHE FILEPATH
    "Config installed as /etc/cosmik/cosmikd.yaml")

# Two components: `daemon` (what the service needs; tests/systemd installs only this one) and
# `tools`. A plain `cmake --install` and the .deb hold both.
if(TARGET cosmikd)
  install(TARGETS cosmikd RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT daemon)
endif()
foreach(program cosmik-simarm cosmik-bench cosmik-human cosmik-cli cosmik-pick-place cosmik-rt-latency)
  if(TARGET ${program})
    install(TARGETS ${program} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT tools)
  endif()
endforeach()
install(PROGRAMS ${PROJECT_SOURCE_DIR}/tools/cosmik-spy DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT tools)
if(COSMIK_LCMTYPES_JAR)
  install(FILES ${COSMIK_LCMTYPES_JAR} DESTINATION ${COSMIK_DATA_INSTALL_DIR} COMPONENT tools)
endif()

install(DIRECTORY ${PROJECT_SOURCE_DIR}/planner/robots DESTINATION ${COSMIK_DATA_INSTALL_DIR}/planner
        COMPONENT daemon)
install(FILES ${PROJECT_SOURCE_DIR}/drivers/arm/panda_sim_arm.yaml DESTINATION ${COSMIK_DATA_INSTALL_DIR}/drivers/arm
        COMPONENT tools)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/tools/scenarios DESTINATION ${COSMIK_DATA_INSTALL_DIR}/tools
        COMPONENT tools)
# cosmik-bench --sweep-out runs it from the data directory.
install(PROGRAMS ${PROJECT_SOURCE_DIR}/tools/plot_sweep.py DESTINATION ${COSMIK_DATA_INSTALL_DIR}/tools COMPONENT tools)

set(COSMIK_INSTALL_FULL_BINDIR ${CMAKE_INSTALL_FULL_BINDIR})
set(COSMIK_INSTALL_FULL_DOCDIR ${CMAKE_INSTALL_FULL_DOCDIR})
set(COSMIK_INSTALL_FULL_DATADIR ${CMAKE_INSTALL_FULL_DATADIR}/cosmik)
configure_file(cosmikd.service.in cosmikd.service @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/cosmikd.service DESTINATION ${COSMIK_SYSTEMD_UNIT_DIR} COMPONENT daemon)
install(FILES cosmik.sysusers.conf DESTINATION ${COSMIK_SYSUSERS_DIR} RENAME cosmik.conf COMPONENT daemon)

install(FILES ${COSMIK_EXAMPLE_CONFIG} DESTINATION ${COSMIK_CONFIG_DIR} RENAME cosmikd.yaml COMPONENT daemon)
# The daemon's default config path is systemd/cosmikd.yaml below the data directory.
install(FILES ${COSMIK_EXAMPLE_CONFIG} DESTINATION ${COSMIK_DATA_INSTALL_DIR}/systemd RENAME cosmikd.yaml COMPONENT daemon)
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT daemon)
install(FILES 80-can0.network DESTINATION ${CMAKE_INSTALL_DOCDIR}/examples COMPONENT daemon)

# Debian package. Runtime dependencies come from dpkg-shlibdeps on the installed binaries.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME cosmik)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_PACKAGE_CONTACT "cosmik maintainers" CACHE STRING "Maintainer field of the .deb")
set(CPACK_PACKAGING_INSTALL_PREFIX ${CMAKE_INSTALL_PREFIX})
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# Binaries stay unstripped: a watchdog abort leaves a core dump worth reading.
# systemd-sysusers and systemctl for postinst; cosmik-spy needs Java, LCM's jar and jchart2d.
set(CPACK_DEBIAN_PACKAGE_DEPENDS systemd)
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS can-utils)
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "default-jre, liblcm-java, libjchart2d-java")
# Maintainer scripts name the installed sysusers file, so they depend on the prefix.
set(COSMIK_SYSUSERS_FILE ${CMAKE_INSTALL_PREFIX}/${COSMIK_SYSUSERS_DIR}/cosmik.conf)
configure_file(debian/postinst.in debian/postinst @ONLY)
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
  ${CMAKE_CURRENT_SOURCE_DIR}/debian/conffiles
  ${CMAKE_CURRENT_BINARY_DIR}/debian/postinst
  ${CMAKE_CURRENT_SOURCE_DIR}/debian/postrm)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
include(CPack)
