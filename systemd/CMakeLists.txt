# Installation and the Debian package: `cmake --install <build>` puts the binaries, the data they
# read at run time, the systemd unit, the system user and the example configs in place;
# `cpack -G DEB` in <build> packs the same tree for /usr, whatever prefix <build> has (the
# default /usr/local of tools/build included). The unit names the binary and the data: it is
# written when it is installed, for the prefix of that install (install-unit.cmake).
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
install(FILES ${PROJECT_SOURCE_DIR}/drivers/arm/panda_sim_arm.yaml ${PROJECT_SOURCE_DIR}/drivers/arm/openarm.yaml
        DESTINATION ${COSMIK_DATA_INSTALL_DIR}/drivers/arm COMPONENT tools)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/tools/pick_place/cells DESTINATION ${COSMIK_DATA_INSTALL_DIR}/tools/pick_place
        COMPONENT tools)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/tools/scenarios DESTINATION ${COSMIK_DATA_INSTALL_DIR}/tools
        COMPONENT tools)
# cosmik-bench --sweep-out runs it from the data directory with /usr/bin/python3, so it is
# installed not executable: the package need not depend on python3 (matplotlib is suggested).
install(FILES ${PROJECT_SOURCE_DIR}/tools/plot_sweep.py DESTINATION ${COSMIK_DATA_INSTALL_DIR}/tools COMPONENT tools)

# cosmikd.service from cosmikd.service.in at install time, for the install's CMAKE_INSTALL_PREFIX:
# the configured one, `cmake --install --prefix`'s, or /usr when cpack packs (its DEB generator
# installs with DESTDIR=<staging dir> and CMAKE_INSTALL_PREFIX=CPACK_PACKAGING_INSTALL_PREFIX).
install(CODE "
  set(COSMIK_UNIT_TEMPLATE [[${CMAKE_CURRENT_SOURCE_DIR}/cosmikd.service.in]])
  set(COSMIK_UNIT_WORK_DIR [[${CMAKE_CURRENT_BINARY_DIR}/unit]])
  set(COSMIK_UNIT_INSTALL_DIR [[${COSMIK_SYSTEMD_UNIT_DIR}]])
  set(COSMIK_BINDIR [[${CMAKE_INSTALL_BINDIR}]])
  set(COSMIK_DOCDIR [[${CMAKE_INSTALL_DOCDIR}]])
  set(COSMIK_DATADIR [[${COSMIK_DATA_INSTALL_DIR}]])
  include([[${CMAKE_CURRENT_SOURCE_DIR}/install-unit.cmake]])" COMPONENT daemon)
install(FILES cosmik.sysusers.conf DESTINATION ${COSMIK_SYSUSERS_DIR} RENAME cosmik.conf COMPONENT daemon)

install(FILES ${COSMIK_EXAMPLE_CONFIG} DESTINATION ${COSMIK_CONFIG_DIR} RENAME cosmikd.yaml COMPONENT daemon)
# The daemon's default config path is systemd/cosmikd.yaml below the data directory.
install(FILES ${COSMIK_EXAMPLE_CONFIG} DESTINATION ${COSMIK_DATA_INSTALL_DIR}/systemd RENAME cosmikd.yaml COMPONENT daemon)
install(FILES README.md debian/copyright DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT daemon)
# Debian's changelog as Debian ships it: gzip -9n (no name, no time stamp: the same bytes each time).
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS debian/changelog)
find_program(COSMIK_GZIP gzip REQUIRED)
execute_process(COMMAND ${COSMIK_GZIP} -9n -c ${CMAKE_CURRENT_SOURCE_DIR}/debian/changelog
                OUTPUT_FILE ${CMAKE_CURRENT_BINARY_DIR}/changelog.Debian.gz COMMAND_ERROR_IS_FATAL ANY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/changelog.Debian.gz DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT daemon)
install(FILES 80-can0.network DESTINATION ${CMAKE_INSTALL_DOCDIR}/examples COMPONENT daemon)
# What lintian reports on the package and is meant so, each with its reason.
install(FILES debian/lintian-overrides DESTINATION ${CMAKE_INSTALL_DATADIR}/lintian/overrides RENAME cosmik
        COMPONENT daemon)

# Manual pages, gzip -9n as well. help2man writes each from the program's own --help (so the text
# lives in one place); cosmik-spy's arguments go to lcm-spy, so its page is written by hand.
execute_process(COMMAND ${COSMIK_GZIP} -9n -c ${CMAKE_CURRENT_SOURCE_DIR}/debian/cosmik-spy.1
                OUTPUT_FILE ${CMAKE_CURRENT_BINARY_DIR}/cosmik-spy.1.gz COMMAND_ERROR_IS_FATAL ANY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS debian/cosmik-spy.1)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/cosmik-spy.1.gz DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 COMPONENT tools)
find_program(COSMIK_HELP2MAN help2man)
if(COSMIK_HELP2MAN)
  set(man_pages "")
  foreach(page IN ITEMS
      "cosmikd|8|daemon|real-time COSMIK-MPPI control daemon for a robot arm"
      "cosmik-cli|1|tools|send goals and commands to cosmikd and show its status"
      "cosmik-simarm|1|tools|simulated arm on a CAN bus that answers as MIT-mode motors"
      "cosmik-human|1|tools|publish a scripted person over LCM as a pose estimator would"
      "cosmik-pick-place|1|tools|run a pick-and-place sequence against a running cosmikd"
      "cosmik-bench|1|tools|COSMIK-MPPI and vanilla MPPI simulation benchmark"
      "cosmik-rt-latency|1|tools|1 kHz loop wake-up latency under planner load")
    string(REPLACE "|" ";" page "${page}")
    list(GET page 0 program)
    list(GET page 1 section)
    list(GET page 2 component)
    list(GET page 3 summary)
    if(NOT TARGET ${program})
      continue()
    endif()
    set(man ${CMAKE_CURRENT_BINARY_DIR}/man/${program}.${section})
    add_custom_command(OUTPUT ${man}.gz
      COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/man
      COMMAND ${COSMIK_HELP2MAN} --no-info --no-discard-stderr --section=${section}
              --version-string=${PROJECT_VERSION} --name=${summary}
              --include=${CMAKE_CURRENT_SOURCE_DIR}/debian/see-also.h2m --output=${man} $<TARGET_FILE:${program}>
      COMMAND ${COSMIK_GZIP} -9nf ${man}
      DEPENDS ${program} debian/see-also.h2m
      COMMENT "Manual page ${program}(${section})" VERBATIM)
    list(APPEND man_pages ${man}.gz)
    # OPTIONAL: a tree that builds only some targets (tests/sanitize/run) still installs the rest;
    # cpack builds every target first.
    install(FILES ${man}.gz DESTINATION ${CMAKE_INSTALL_MANDIR}/man${section} COMPONENT ${component} OPTIONAL)
  endforeach()
  add_custom_target(cosmik_man_pages ALL DEPENDS ${man_pages})
else()
  message(STATUS "systemd: no help2man, so no manual pages but cosmik-spy's (tools/setup-deps installs it)")
endif()

# The Debian package: everything above, installed for /usr (COSMIK_PACKAGE_PREFIX). cpack strips
# the ELF files and puts their symbols into cosmik-dbgsym (a .ddeb: /usr/lib/debug/.build-id/),
# which gdb and coredumpctl find by build id. Runtime dependencies come from dpkg-shlibdeps.
set(COSMIK_PACKAGE_PREFIX /usr)
set(COSMIK_PACKAGE_MAINTAINER "cosmik developers <cosmik@example.org>" CACHE STRING
    "Maintainer field of the .deb, \"Name <email>\"")
if(NOT COSMIK_PACKAGE_MAINTAINER MATCHES "^[^<>]*[^<> ] <[^<>@ ]+@[^<>@ ]+>$")
  message(FATAL_ERROR "COSMIK_PACKAGE_MAINTAINER is '${COSMIK_PACKAGE_MAINTAINER}'; the .deb's Maintainer "
                      "field needs \"Name <email>\"")
endif()
# Build trees configured before COSMIK_PACKAGE_MAINTAINER cached a contact without an address.
unset(CPACK_PACKAGE_CONTACT CACHE)
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME cosmik)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
# The Debian revision: the first package of upstream ${PROJECT_VERSION}; debian/changelog names it too.
set(CPACK_DEBIAN_PACKAGE_RELEASE 1)
set(CPACK_PACKAGE_CONTACT "${COSMIK_PACKAGE_MAINTAINER}")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "real-time COSMIK-MPPI control daemon for robot arms near people")
# CPack indents each line; an empty line becomes the paragraph separator " .".
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION
"cosmikd drives a torque-controlled robot arm (MIT-mode motors on CAN) at 1 kHz
and plans its motion with COSMIK-MPPI: sampling-based model predictive control
whose collision constraints end a rollout instead of adding a penalty, fed over
LCM with the body capsules of the people around it from a pose estimator, so
that the arm works next to people without touching them.

The package holds cosmikd, its systemd unit (installed, not enabled), the
cosmik system user and group, the operator key (made at installation), an
example /etc/cosmik/cosmikd.yaml and the Franka Panda robot model; and the
tools: cosmik-cli (goals, commands, status), cosmik-simarm (a simulated arm on
a CAN bus), cosmik-human (a scripted person), cosmik-pick-place, cosmik-bench
(the planner benchmark), cosmik-rt-latency and cosmik-spy (lcm-spy for the
cosmik messages).")
set(CPACK_PACKAGING_INSTALL_PREFIX ${COSMIK_PACKAGE_PREFIX})
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_DEBUGINFO_PACKAGE ON)
# CPack 3.25 writes the dbgsym package's md5sums with staging paths and leaves it without a
# documentation directory: debian/repair-dbgsym.cmake mends both.
set(CPACK_POST_BUILD_SCRIPTS ${CMAKE_CURRENT_SOURCE_DIR}/debian/repair-dbgsym.cmake)
# systemd: systemd-sysusers and systemctl for postinst. cosmik-spy needs Java, LCM's jar and
# jchart2d; tools/plot_sweep.py (cosmik-bench --sweep-out) matplotlib.
set(CPACK_DEBIAN_PACKAGE_DEPENDS systemd)
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS can-utils)
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "default-jre, liblcm-java, libjchart2d-java, python3-matplotlib")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
  ${CMAKE_CURRENT_SOURCE_DIR}/debian/conffiles
  ${CMAKE_CURRENT_SOURCE_DIR}/debian/postinst
  ${CMAKE_CURRENT_SOURCE_DIR}/debian/prerm
  ${CMAKE_CURRENT_SOURCE_DIR}/debian/postrm)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
include(CPack)
