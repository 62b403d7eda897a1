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
  # the engine internals it shares: io/csv.h (CSV cells), calibration/optimizer.h (InitialPoint),
  # calibration/observables.h (a speed-vs-error run's figures at w*)
  PRIVATE mudcrack_engine_internal mudcrack_options)
add_executable(mudcrackd main.cpp)
target_compile_definitions(mudcrackd PRIVATE MUDCRACK_VERSION="${PROJECT_VERSION}")
target_link_libraries(mudcrackd PRIVATE mudcrack_server_lib mudcrack_options -Wl,--no-as-needed gRPC::grpc++_reflection -Wl,--as-needed)

# The dashboard page, compiled into the daemon (it serves every asset itself: no internet, no CDN): the
# page's own files and Chart.js from Debian's libjs-chart.js (deploy/install-deps.sh installs it).
find_file(MUDCRACK_CHART_JS chart.min.js HINTS /usr/share/javascript/chart.js NO_CACHE)
if(NOT MUDCRACK_CHART_JS)
  message(FATAL_ERROR "chart.min.js of Chart.js not found (Debian: /usr/share/javascript/chart.js/): the dashboard "
                      "page plots with it. Install Debian's libjs-chart.js (deploy/install-deps.sh does).")
endif()
set(MUDCRACK_DASHBOARD_FILES
  index.html=${CMAKE_CURRENT_SOURCE_DIR}/dashboard/index.html
  dashboard.js=${CMAKE_CURRENT_SOURCE_DIR}/dashboard/dashboard.js
  dashboard.css=${CMAKE_CURRENT_SOURCE_DIR}/dashboard/dashboard.css
  chart.min.js=${MUDCRACK_CHART_JS})
set(MUDCRACK_DASHBOARD_DEPS ${MUDCRACK_DASHBOARD_FILES})
list(TRANSFORM MUDCRACK_DASHBOARD_DEPS REPLACE "^[^=]*=" "")
string(REPLACE ";" "|" MUDCRACK_DASHBOARD_PAIRS "${MUDCRACK_DASHBOARD_FILES}")
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/dashboard_assets.cpp
  COMMAND ${CMAKE_COMMAND} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/dashboard_assets.cpp -DHEADER=http_dashboard.h
          -DFUNCTION=DashboardAssetTable "-DFILES=${MUDCRACK_DASHBOARD_PAIRS}" -P ${PROJECT_SOURCE_DIR}/cmake/EmbedFiles.cmake
  DEPENDS ${MUDCRACK_DASHBOARD_DEPS} ${PROJECT_SOURCE_DIR}/cmake/EmbedFiles.cmake
  COMMENT "Embedding the dashboard page's files"
  VERBATIM)
target_sources(mudcrack_server_lib PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/dashboard_assets.cpp)
