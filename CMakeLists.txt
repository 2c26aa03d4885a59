cmake_minimum_required(VERSION 3.25)
project(cosmik VERSION 0.1.0 DESCRIPTION "Real-time COSMIK-MPPI control daemon" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# The rollout kernels are written lane-wise for the auto-vectoriser; x86-64-v3 (AVX2, FMA)
# is the oldest ISA a robot PC of this decade ships with.
set(COSMIK_ARCH "x86-64-v3" CACHE STRING "Value for -march (empty: compiler default)")
option(COSMIK_WERROR "Treat warnings as errors" OFF)
option(COSMIK_BUILD_TESTS "Build unit and integration tests" ON)
# AddressSanitizer + UBSan on every target (tests/sanitize/run builds such a tree in
# build-sanitize/). Tests that cannot run instrumented are left out of that tree.
option(COSMIK_SANITIZE "Instrument everything with -fsanitize=address,undefined" OFF)
# libFuzzer targets of the input decoders (tests/fuzz/run-fuzzers); needs clang and COSMIK_SANITIZE.
option(COSMIK_FUZZ "Build the libFuzzer targets in tests/fuzz (clang only)" OFF)

add_compile_options(-Wall -Wextra -Wpedantic -Wno-psabi)
if(COSMIK_WERROR)
  add_compile_options(-Werror)
endif()
if(COSMIK_ARCH)
  add_compile_options(-march=${COSMIK_ARCH})
endif()
# Hardening, as Debian builds its packages. BIND_NOW also suits real time: no symbol of the
# torque loop is resolved lazily on its first call. (FORTIFY needs the optimised, uninstrumented build.)
add_link_options(-Wl,-z,relro,-z,now)
if(NOT COSMIK_SANITIZE)
  add_compile_options(-U_FORTIFY_SOURCE -D_FORTIFY_SOURCE=2)
endif()
# AddressSanitizer + UBSan: the whole tree with COSMIK_SANITIZE, else tests/ builds one target so.
# -O1 after the build type's -O3: a sanitized build is for finding bugs, not for speed.
# -g1: the line tables a report's stack trace needs; full -g makes the tree take ~35 % longer.
set(COSMIK_ASAN_UBSAN_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=undefined
                            -fno-omit-frame-pointer -O1 -g1)
if(COSMIK_SANITIZE)
  add_compile_options(${COSMIK_ASAN_UBSAN_FLAGS})
  add_link_options(-fsanitize=address,undefined)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # GCC 12's flow analysis under ASan reports uninitialised reads inside libstdc++ (std::regex,
    # std::function) that the uninstrumented build does not; the sanitizer checks the real thing.
    add_compile_options(-Wno-maybe-uninitialized)
    # GCC 12's -fsanitize=vptr miscompiles calls through a pointer to member function made inside
    # a polymorphic class (LCM's subscription callbacks): false "member access within null
    # pointer" reports, and a crash once those are silenced. clang's vptr check is fine.
    add_compile_options(-fno-sanitize=vptr)
  endif()
endif()
if(COSMIK_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang" OR NOT COSMIK_SANITIZE)
    message(FATAL_ERROR "COSMIK_FUZZ needs CMAKE_CXX_COMPILER=clang++ and COSMIK_SANITIZE=ON")
  endif()
  # Coverage feedback from every project source; only the fuzz targets link the fuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(urdfdom REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(mujoco REQUIRED)
find_package(fcl REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# Data shipped with the sources (robot models, scenarios) is found through this path at run time
# unless COSMIK_DATA_DIR is set in the environment.
set(COSMIK_SOURCE_DATA_DIR ${CMAKE_SOURCE_DIR})

add_subdirectory(rt)
add_subdirectory(lcmtypes)
add_subdirectory(planner)
add_subdirectory(drivers)
add_subdirectory(daemon)
add_subdirectory(tools)
# Install rules and the .deb; after every folder that defines a program it installs.
add_subdirectory(systemd)

if(COSMIK_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(COSMIK_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
