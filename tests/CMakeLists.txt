# Every tests/**/*_test.cpp is one GoogleTest executable registered with CTest.
# Labels: files under tests/server/ or tests/client_cli/ or named *_integration_test.cpp → integration;
# named *_slow_test.cpp → slow; everything else → unit. `deploy/test.sh` runs them all (SKIP_SLOW=1: all but slow).
find_package(GTest REQUIRED)
include(GoogleTest)

file(GLOB_RECURSE MUDCRACK_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(src ${MUDCRACK_TEST_SOURCES})
  file(RELATIVE_PATH rel ${CMAKE_CURRENT_SOURCE_DIR} ${src})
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
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
endforeach()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/benchmark/CMakeLists.txt)
  add_subdirectory(benchmark)
endif()
