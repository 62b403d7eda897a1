# Every tests/**/*_test.cpp is one GoogleTest executable registered with CTest.
# Labels: files under tests/server/ or tests/client_cli/ or named *_integration_test.cpp → integration;
# named *_slow_test.cpp → slow; everything else → unit. `deploy/test.sh` runs them all (SKIP_SLOW=1: all but slow).
# tests/python/: the Python client's pytest files, registered by tests/python/CMakeLists.txt with the same labels.
# MUDCRACK_TEST_AREAS: the folders of tests/ whose suites this build builds and registers (default: all;
# deploy/test-sanitizers.sh: server;client_cli;proto;python), so that `ctest` runs exactly what was built.
set(MUDCRACK_TEST_AREAS "engine;proto;server;client_cli;python;benchmark" CACHE STRING
    "Folders of tests/ whose suites are built and registered")
find_package(GTest REQUIRED)
include(GoogleTest)

set(MUDCRACK_SLURM_DIR ${CMAKE_BINARY_DIR}/slurm-test-cluster)
file(GLOB_RECURSE MUDCRACK_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(src ${MUDCRACK_TEST_SOURCES})
  file(RELATIVE_PATH rel ${CMAKE_CURRENT_SOURCE_DIR} ${src})
  string(REGEX REPLACE "/.*" "" area ${rel})
  if(NOT area IN_LIST MUDCRACK_TEST_AREAS)
    continue()
  endif()
  string(REGEX REPLACE "\\.cpp$" "" name ${rel})
  string(REPLACE "/" "_" name ${name})
  if(rel MATCHES "_slow_test\\.cpp$")
    set(label slow)
  elseif(rel MATCHES "^(server|client_cli)/" OR rel MATCHES "_integration_test\\.cpp$")
    set(label integration)
  else()
    set(label unit)
  endif()
  add_executable(${name} ${src})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  target_link_libraries(${name} PRIVATE mudcrack_engine_internal GTest::gtest GTest::gtest_main GTest::gmock mudcrack_options)
  if(rel MATCHES "^(server|client_cli|proto)/")
    target_link_libraries(${name} PRIVATE mudcrack_server_lib mudcrack_proto_convert)
  endif()
  target_compile_definitions(${name} PRIVATE
    MUDCRACK_BIN_DIR="${CMAKE_BINARY_DIR}/bin"
    MUDCRACK_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    MUDCRACK_TESTDATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/testdata")
  if(rel STREQUAL "server/slurm_runner_test.cpp")
    # the Slurm executor's tests share one test cluster: one at a time, stopped after the last
    target_compile_definitions(${name} PRIVATE MUDCRACK_SLURM_DIR="${MUDCRACK_SLURM_DIR}")
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${label} RESOURCE_LOCK slurm_cluster
                         FIXTURES_REQUIRED slurm_cluster TIMEOUT 900)
  else()
    gtest_discover_tests(${name} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
  endif()
endforeach()

# The one-node Slurm cluster of tests/server/slurm_runner_test.cpp (deploy/slurm-test-cluster.sh): the
# tests start it when it is not up; this stops it after the last of them (a no-op when none started it).
add_test(NAME slurm_test_cluster_stop COMMAND bash ${CMAKE_SOURCE_DIR}/deploy/slurm-test-cluster.sh stop ${MUDCRACK_SLURM_DIR})
set_tests_properties(slurm_test_cluster_stop PROPERTIES LABELS integration FIXTURES_CLEANUP slurm_cluster RESOURCE_LOCK slurm_cluster)

# The dashboard page in a real browser: headless Chromium driven by Selenium (Debian's chromium,
# chromium-driver and python3-selenium, from deploy/install-deps.sh) against a real daemon and demo run.
# Debian's own python3 (/usr/bin first: a pyenv shim earlier on PATH lacks the Debian modules).
if("server" IN_LIST MUDCRACK_TEST_AREAS)
  find_program(MUDCRACK_SYSTEM_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
  find_program(MUDCRACK_SYSTEM_PYTHON3 python3 REQUIRED)
  add_test(NAME server_dashboard_browser
           COMMAND ${MUDCRACK_SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/server/dashboard/dashboard_browser_test.py ${CMAKE_BINARY_DIR}/bin)
  set_tests_properties(server_dashboard_browser PROPERTIES LABELS integration TIMEOUT 1500)
endif()

if("benchmark" IN_LIST MUDCRACK_TEST_AREAS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/benchmark/CMakeLists.txt)
  add_subdirectory(benchmark)
endif()

if("python" IN_LIST MUDCRACK_TEST_AREAS)
  add_subdirectory(python)  # the Python client's pytest suites
endif()
