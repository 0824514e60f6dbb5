cmake_minimum_required(VERSION 3.22)
project(graspga VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

option(GRASPGA_BUILD_TESTS "Build the gtest suites" ON)
option(GRASPGA_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)

add_compile_options(-Wall -Wextra -Wpedantic)

# Install layout and graspga_export_library(), used by each directory's install rules.
include(cmake/GraspgaInstall.cmake)

# Sanitizers for every target (CMakePresets.json: asan, tsan, fuzz; scripts/sanitize.sh runs them).
set(GRASPGA_SANITIZE "" CACHE STRING
    "Sanitizers for every target, as -fsanitize takes them: address,undefined or thread")
if(GRASPGA_SANITIZE)
  add_compile_options(-fsanitize=${GRASPGA_SANITIZE} -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${GRASPGA_SANITIZE})
endif()
# libFuzzer targets of the readers (fuzz/): clang only.
option(GRASPGA_FUZZ "Build the libFuzzer targets in fuzz/ (needs clang)" OFF)
if(GRASPGA_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "GRASPGA_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # Coverage feedback from every library the targets call; the targets link libFuzzer itself.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# Debian's interpreter (with numpy, pytest, pybind11), not whatever python3 comes first on PATH.
set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python for the graspga module and tests")
set(PYTHON_EXECUTABLE ${Python3_EXECUTABLE})
find_package(Python3 REQUIRED COMPONENTS Interpreter Development)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Qhull REQUIRED)
find_package(assimp REQUIRED)
find_package(CGAL REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_package(Threads REQUIRED)
# Robot hands (hand/): URDF, kinematic chains, collisions, and the hand description's YAML.
find_package(urdfdom REQUIRED)
find_package(orocos_kdl REQUIRED)
find_package(fcl REQUIRED)
find_package(yaml-cpp REQUIRED)

add_subdirectory(core)
add_subdirectory(hand)
add_subdirectory(io)
add_subdirectory(cli)
add_subdirectory(apps)
add_subdirectory(idl)
add_subdirectory(protocol)
add_subdirectory(viz)
add_subdirectory(server)
add_subdirectory(client/cpp)
add_subdirectory(client/python)

if(GRASPGA_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()

if(GRASPGA_FUZZ)
  add_subdirectory(fuzz)
endif()

if(GRASPGA_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

# Installation: the package configuration of the libraries each directory exported
# (graspga::client and what it links), and the Debian package of the whole install (cpack).
include(CMakePackageConfigHelpers)
set(GRASPGA_INSTALL_PROFILESDIR ${CMAKE_INSTALL_DATADIR}/graspga/profiles)
install(EXPORT graspgaTargets NAMESPACE graspga:: DESTINATION ${GRASPGA_INSTALL_CMAKEDIR})
configure_package_config_file(cmake/graspgaConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/cmake/graspgaConfig.cmake
  INSTALL_DESTINATION ${GRASPGA_INSTALL_CMAKEDIR}
  PATH_VARS GRASPGA_INSTALL_PROFILESDIR)
# 0.x: a minor release may change the API.
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/cmake/graspgaConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/cmake/graspgaConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/cmake/graspgaConfigVersion.cmake
        DESTINATION ${GRASPGA_INSTALL_CMAKEDIR})
include(cmake/GraspgaPackage.cmake)
