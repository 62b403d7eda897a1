# mudcrack: the command-line client — stand-alone runner (presets, validate, run) and remote commands.
file(GLOB MUDCRACK_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(mudcrack ${MUDCRACK_CLI_SOURCES})
target_include_directories(mudcrack PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mudcrack PRIVATE mudcrack_proto_convert mudcrack_proto mudcrack_engine
  gRPC::grpc++ CLI11::CLI11 nlohmann_json::nlohmann_json Threads::Threads mudcrack_options)
