# Message definitions of package `cosmik`. lcm-gen runs at build time: C++ headers for every
# consumer (target cosmik_lcmtypes) and, when a JDK and lcm.jar are present, a jar of the Java
# classes so lcm-spy can decode every cosmik channel (tools/cosmik-spy).

# Debian's lcm.pc names glib-2.0 in Requires although the C/C++ headers never include it, so
# pkg-config fails without libglib2.0-dev; then the library is found directly.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(LCM QUIET IMPORTED_TARGET lcm)
endif()
if(TARGET PkgConfig::LCM)
  set(COSMIK_LCM_TARGET PkgConfig::LCM)
else()
  find_path(COSMIK_LCM_INCLUDE_DIR lcm/lcm-cpp.hpp)
  find_library(COSMIK_LCM_LIBRARY lcm)
  if(NOT COSMIK_LCM_INCLUDE_DIR OR NOT COSMIK_LCM_LIBRARY)
    message(FATAL_ERROR "LCM not found (install liblcm-dev)")
  endif()
  message(STATUS "lcmtypes: pkg-config lcm unusable, using ${COSMIK_LCM_LIBRARY}")
  add_library(cosmik_lcm_lib UNKNOWN IMPORTED)
  set_target_properties(cosmik_lcm_lib PROPERTIES
    IMPORTED_LOCATION ${COSMIK_LCM_LIBRARY}
    INTERFACE_INCLUDE_DIRECTORIES ${COSMIK_LCM_INCLUDE_DIR})
  set(COSMIK_LCM_TARGET cosmik_lcm_lib)
endif()

find_program(LCM_GEN_EXECUTABLE lcm-gen REQUIRED)

set(COSMIK_LCM_MESSAGES
  operator_auth_t
  human_keypoints_t
  human_capsules_t
  scene_t
  goal_t
  command_t
  robot_state_t
  plan_t
  rollouts_t
  status_t
  black_box_cycle_t)

set(lcm_files "")
set(cpp_headers "")
set(java_sources "")
set(cpp_dir ${CMAKE_CURRENT_BINARY_DIR}/cpp)
set(java_dir ${CMAKE_CURRENT_BINARY_DIR}/java)
foreach(msg IN LISTS COSMIK_LCM_MESSAGES)
  list(APPEND lcm_files ${CMAKE_CURRENT_SOURCE_DIR}/${msg}.lcm)
  list(APPEND cpp_headers ${cpp_dir}/cosmik/${msg}.hpp)
  list(APPEND java_sources ${java_dir}/cosmik/${msg}.java)
endforeach()

add_custom_command(
  OUTPUT ${cpp_headers}
  COMMAND ${LCM_GEN_EXECUTABLE} --cpp --cpp-hpath ${cpp_dir} ${lcm_files}
  DEPENDS ${lcm_files}
  COMMENT "lcm-gen --cpp: cosmik messages"
  VERBATIM)
add_custom_target(cosmik_lcmtypes_cpp ALL DEPENDS ${cpp_headers})

# #include "cosmik/human_capsules_t.hpp" (generated; SYSTEM: not ours to warn about) and
# #include "lcmtypes/wire_check.hpp" (check received buffers before decoding them).
add_library(cosmik_lcmtypes INTERFACE)
target_include_directories(cosmik_lcmtypes SYSTEM INTERFACE ${cpp_dir})
target_include_directories(cosmik_lcmtypes INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(cosmik_lcmtypes INTERFACE ${COSMIK_LCM_TARGET})
add_dependencies(cosmik_lcmtypes cosmik_lcmtypes_cpp)

# #include "lcmtypes/operator_mac.hpp": sign and verify goal_t, command_t and scene_t (OpenSSL).
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
add_library(cosmik_operator_mac STATIC operator_mac.cpp)
target_link_libraries(cosmik_operator_mac PUBLIC cosmik_lcmtypes PRIVATE OpenSSL::Crypto)

# Java jar for lcm-spy: <build>/share/cosmik/cosmik_lcmtypes.jar
set(COSMIK_LCM_JAVA_JAR /usr/share/java/lcm.jar CACHE FILEPATH "lcm.jar the Java types compile against")
find_package(Java QUIET COMPONENTS Development)
if(Java_JAVAC_EXECUTABLE AND Java_JAR_EXECUTABLE AND EXISTS ${COSMIK_LCM_JAVA_JAR})
  set(jar ${CMAKE_BINARY_DIR}/share/cosmik/cosmik_lcmtypes.jar)
  set(class_dir ${CMAKE_CURRENT_BINARY_DIR}/classes)
  add_custom_command(
    OUTPUT ${jar}
    COMMAND ${CMAKE_COMMAND} -E rm -rf ${java_dir} ${class_dir}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${java_dir} ${class_dir} ${CMAKE_BINARY_DIR}/share/cosmik
    COMMAND ${LCM_GEN_EXECUTABLE} --java --jpath ${java_dir} ${lcm_files}
    COMMAND ${Java_JAVAC_EXECUTABLE} -nowarn -encoding UTF-8 -cp ${COSMIK_LCM_JAVA_JAR} -d ${class_dir} ${java_sources}
    COMMAND ${Java_JAR_EXECUTABLE} cf ${jar} -C ${class_dir} .
    DEPENDS ${lcm_files}
    COMMENT "lcm-gen --java + javac + jar: cosmik_lcmtypes.jar"
    VERBATIM)
  add_custom_target(cosmik_lcmtypes_jar ALL DEPENDS ${jar})
  set(COSMIK_LCMTYPES_JAR ${jar} CACHE INTERNAL "jar of the cosmik LCM types")
else()
  message(STATUS "lcmtypes: no JDK (javac, jar) or no ${COSMIK_LCM_JAVA_JAR} (liblcm-java); "
                 "skipping cosmik_lcmtypes.jar, tools/cosmik-spy will not decode cosmik channels")
endif()
