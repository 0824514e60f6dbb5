# A program outside the graspga tree that uses the installed C++ client as any consumer would:
#   cmake -S tests/install/consumer -B B -DCMAKE_PREFIX_PATH=<prefix> && cmake --build B
# (tests/install/consumer_test.sh installs the prefix, builds this and runs it on a server).
cmake_minimum_required(VERSION 3.22)
project(graspga_consumer LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(graspga 0.1 REQUIRED)

add_executable(graspga-consumer main.cc)
target_link_libraries(graspga-consumer PRIVATE graspga::client)
# Where the package says its profiles are, to check they are installed.
target_compile_definitions(graspga-consumer PRIVATE
  GRASPGA_PROFILES_DIR="${graspga_PROFILES_DIR}")
