# mudcrack_proto: C++ and gRPC code generated from proto/mudcrack/v1/*.proto, plus google.rpc error
# details and grpc.health.v1. mudcrack_proto_convert: Case message <-> engine CaseSpec (no server code).
set(GOOGLEAPIS_DIR /usr/share/gocode/src/github.com/gogo/googleapis)
set(GRPC_PROTO_DIR /usr/share/grpc-proto)
file(GLOB MUDCRACK_PROTOS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mudcrack/v1/*.proto)
set(PROTO_OUT ${CMAKE_CURRENT_BINARY_DIR}/gen)
file(MAKE_DIRECTORY ${PROTO_OUT})
get_target_property(GRPC_CPP_PLUGIN gRPC::grpc_cpp_plugin LOCATION)

set(PROTO_SRCS)
function(mudcrack_protoc file import_dir with_grpc)
  file(RELATIVE_PATH rel ${import_dir} ${file})
  string(REGEX REPLACE "\\.proto$" "" base ${rel})
  set(outs ${PROTO_OUT}/${base}.pb.cc ${PROTO_OUT}/${base}.pb.h)
  set(grpc_args)
  if(with_grpc)
    list(APPEND outs ${PROTO_OUT}/${base}.grpc.pb.cc ${PROTO_OUT}/${base}.grpc.pb.h)
    set(grpc_args --grpc_out=${PROTO_OUT} --plugin=protoc-gen-grpc=${GRPC_CPP_PLUGIN})
  endif()
  add_custom_command(OUTPUT ${outs}
    COMMAND protobuf::protoc --cpp_out=${PROTO_OUT} ${grpc_args}
            -I${CMAKE_CURRENT_SOURCE_DIR} -I${GOOGLEAPIS_DIR} -I${GRPC_PROTO_DIR} ${file}
    DEPENDS ${file} protobuf::protoc VERBATIM)
  set(PROTO_SRCS ${PROTO_SRCS} ${PROTO_OUT}/${base}.pb.cc PARENT_SCOPE)
  if(with_grpc)
    set(PROTO_SRCS ${PROTO_SRCS} ${PROTO_OUT}/${base}.pb.cc ${PROTO_OUT}/${base}.grpc.pb.cc PARENT_SCOPE)
  endif()
endfunction()

foreach(p ${MUDCRACK_PROTOS})
  mudcrack_protoc(${p} ${CMAKE_CURRENT_SOURCE_DIR} TRUE)
endforeach()
mudcrack_protoc(${GOOGLEAPIS_DIR}/google/rpc/status.proto ${GOOGLEAPIS_DIR} FALSE)
mudcrack_protoc(${GOOGLEAPIS_DIR}/google/rpc/error_details.proto ${GOOGLEAPIS_DIR} FALSE)
mudcrack_protoc(${GRPC_PROTO_DIR}/grpc/health/v1/health.proto ${GRPC_PROTO_DIR} TRUE)
list(REMOVE_DUPLICATES PROTO_SRCS)

add_library(mudcrack_proto STATIC ${PROTO_SRCS})
target_include_directories(mudcrack_proto PUBLIC ${PROTO_OUT})
target_link_libraries(mudcrack_proto PUBLIC protobuf::libprotobuf gRPC::grpc++)

file(GLOB MUDCRACK_PROTO_CONVERT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/convert/*.cpp)
add_library(mudcrack_proto_convert STATIC ${MUDCRACK_PROTO_CONVERT_SOURCES})
target_include_directories(mudcrack_proto_convert PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/convert)
target_link_libraries(mudcrack_proto_convert PUBLIC mudcrack_proto mudcrack_engine PRIVATE nlohmann_json::nlohmann_json mudcrack_options)
