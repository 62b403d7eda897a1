# mudcrack: hybrid DEM–continuum simulation of desiccation cracking in clay, as a library, a daemon and a CLI.
cmake_minimum_required(VERSION 3.25)
project(mudcrack VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MUDCRACK_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
# OFF: with MUDCRACK_SANITIZE, the engine library is built as in a plain build (and can come from ccache);
# the server, CLI, proto conversion and tests are instrumented (deploy/test-sanitizers.sh)
option(MUDCRACK_SANITIZE_ENGINE "With MUDCRACK_SANITIZE, instrument the engine library too" ON)
option(MUDCRACK_BUILD_TESTS "Build the GoogleTest suites and benchmarks" ON)
option(MUDCRACK_NATIVE "Tune for the build machine (-march=native)" OFF)

# ccache, when installed, makes rebuilds after a branch switch or a clean build directory cheap.
find_program(MUDCRACK_CCACHE ccache)
if(MUDCRACK_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_C_COMPILER_LAUNCHER ${MUDCRACK_CCACHE})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${MUDCRACK_CCACHE})
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_SOURCE_DIR}/cmake)
include(MudcrackCompilerOptions)

find_package(Threads REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(HDF5 REQUIRED COMPONENTS C CXX)
find_package(PNG REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(Protobuf REQUIRED)
find_package(gRPC CONFIG REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(NLopt CONFIG REQUIRED)  # derivative-free optimisers for `mudcrack calibrate`
find_package(OpenSSL REQUIRED)
find_path(HTTPLIB_INCLUDE_DIR httplib.h REQUIRED)  # cpp-httplib is header-only

add_subdirectory(engine)
add_subdirectory(proto)
add_subdirectory(server)
add_subdirectory(client_cli)
add_subdirectory(python)  # the Python client's generated gRPC stubs
if(MUDCRACK_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
