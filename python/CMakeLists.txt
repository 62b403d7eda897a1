# mudcrack_python: the Python client's gRPC stubs, generated at build time from proto/mudcrack/v1/*.proto
# (plus google.rpc's status and error details, for the server's field violations) by protoc's Python
# generator and Debian's grpc_python_plugin, into <build>/python (never committed). The hand-written
# package is python/mudcrack; with PYTHONPATH=<source>/python:<build>/python, `import mudcrack` finds
# both halves (python/mudcrack/__init__.py extends its path). MUDCRACK_PYTHON is the interpreter the
# tests and the example run with: the first python3 on PATH that can import Debian's grpc and protobuf.
find_program(GRPC_PYTHON_PLUGIN grpc_python_plugin REQUIRED)  # protobuf-compiler-grpc

if(NOT MUDCRACK_PYTHON)
  string(REPLACE ":" ";" _path_dirs "$ENV{PATH}")
  foreach(_dir ${_path_dirs})
    if(EXISTS ${_dir}/python3)
      execute_process(COMMAND ${_dir}/python3 -c "import grpc, google.protobuf"
                      RESULT_VARIABLE _rc OUTPUT_QUIET ERROR_QUIET)
      if(_rc EQUAL 0)
        set(MUDCRACK_PYTHON ${_dir}/python3)
        break()
      endif()
    endif()
  endforeach()
  if(MUDCRACK_PYTHON)
    set(MUDCRACK_PYTHON ${MUDCRACK_PYTHON} CACHE FILEPATH "python3 with grpc, protobuf, pandas and pytest (Debian's)")
  else()  # not cached: the next configure looks again, once the packages are installed
    set(MUDCRACK_PYTHON python3)
    message(STATUS "mudcrack: no python3 on PATH imports grpc (deploy/install-deps.sh installs python3-grpcio); "
                   "the Python client's tests will fail")
  endif()
endif()

set(GOOGLEAPIS_DIR /usr/share/gocode/src/github.com/gogo/googleapis)
file(GLOB MUDCRACK_PY_PROTOS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/proto/mudcrack/v1/*.proto)

set(py_outs)
foreach(p ${MUDCRACK_PY_PROTOS})
  get_filename_component(base ${p} NAME_WE)
  list(APPEND py_outs ${CMAKE_CURRENT_BINARY_DIR}/mudcrack/v1/${base}_pb2.py
                      ${CMAKE_CURRENT_BINARY_DIR}/mudcrack/v1/${base}_pb2_grpc.py)
endforeach()
set(rpc_protos ${GOOGLEAPIS_DIR}/google/rpc/status.proto ${GOOGLEAPIS_DIR}/google/rpc/error_details.proto)
list(APPEND py_outs ${CMAKE_CURRENT_BINARY_DIR}/google/rpc/status_pb2.py
                    ${CMAKE_CURRENT_BINARY_DIR}/google/rpc/error_details_pb2.py)

add_custom_command(OUTPUT ${py_outs}
  COMMAND protobuf::protoc --python_out=${CMAKE_CURRENT_BINARY_DIR} --grpc_python_out=${CMAKE_CURRENT_BINARY_DIR}
          --plugin=protoc-gen-grpc_python=${GRPC_PYTHON_PLUGIN}
          -I${PROJECT_SOURCE_DIR}/proto -I${GOOGLEAPIS_DIR} ${MUDCRACK_PY_PROTOS}
  COMMAND protobuf::protoc --python_out=${CMAKE_CURRENT_BINARY_DIR} -I${GOOGLEAPIS_DIR} ${rpc_protos}
  DEPENDS ${MUDCRACK_PY_PROTOS} ${rpc_protos} protobuf::protoc
  COMMENT "Generating the Python client's gRPC stubs"
  VERBATIM)
add_custom_target(mudcrack_python ALL DEPENDS ${py_outs})
