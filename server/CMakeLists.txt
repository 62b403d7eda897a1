# mudcrackd: the daemon. mudcrack_server_lib holds everything but main() so tests can start a server in-process.
file(GLOB MUDCRACK_SERVER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM MUDCRACK_SERVER_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
# Debian's cpp-httplib is a compiled library: link it and use the same feature macros it was built with.
find_library(HTTPLIB_LIBRARY cpp-httplib REQUIRED)
add_library(mudcrack_server_lib STATIC ${MUDCRACK_SERVER_SOURCES})
target_include_directories(mudcrack_server_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${HTTPLIB_INCLUDE_DIR})
target_compile_definitions(mudcrack_server_lib PUBLIC
  CPPHTTPLIB_OPENSSL_SUPPORT CPPHTTPLIB_ZLIB_SUPPORT CPPHTTPLIB_BROTLI_SUPPORT
  PRIVATE MUDCRACK_VERSION="${PROJECT_VERSION}")
target_link_libraries(mudcrack_server_lib PUBLIC
  mudcrack_proto_convert mudcrack_proto mudcrack_engine gRPC::grpc++ gRPC::grpc++_reflection
  SQLite::SQLite3 spdlog::spdlog OpenSSL::Crypto OpenSSL::SSL ${HTTPLIB_LIBRARY} nlohmann_json::nlohmann_json
  CLI11::CLI11 Threads::Threads
  PRIVATE mudcrack_options)
add_executable(mudcrackd main.cpp)
target_compile_definitions(mudcrackd PRIVATE MUDCRACK_VERSION="${PROJECT_VERSION}")
target_link_libraries(mudcrackd PRIVATE mudcrack_server_lib mudcrack_options -Wl,--no-as-needed gRPC::grpc++_reflection -Wl,--as-needed)
