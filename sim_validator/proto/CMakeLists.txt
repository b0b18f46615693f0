# proto/ — C++ code generated from pliant_validator.proto (pliant_validator_proto, static, private to
# the client library and the server). Python stubs come from the same file (docs/protocol.md).
set(_proto ${CMAKE_CURRENT_SOURCE_DIR}/pliant_validator.proto)
set(_gen ${CMAKE_CURRENT_BINARY_DIR}/gen)
file(MAKE_DIRECTORY ${_gen})
set(_srcs ${_gen}/pliant_validator.pb.cc ${_gen}/pliant_validator.grpc.pb.cc)
set(_hdrs ${_gen}/pliant_validator.pb.h ${_gen}/pliant_validator.grpc.pb.h)
add_custom_command(OUTPUT ${_srcs} ${_hdrs}
  COMMAND protobuf::protoc --proto_path=${CMAKE_CURRENT_SOURCE_DIR} --cpp_out=${_gen} --grpc_out=${_gen}
          --plugin=protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin> ${_proto}
  DEPENDS ${_proto} protobuf::protoc gRPC::grpc_cpp_plugin
  COMMENT "protoc: pliant_validator.proto")
add_library(pliant_validator_proto STATIC ${_srcs})
add_library(pliant::validator_proto ALIAS pliant_validator_proto)
set_target_properties(pliant_validator_proto PROPERTIES EXPORT_NAME validator_proto)
target_include_directories(pliant_validator_proto SYSTEM PUBLIC $<BUILD_INTERFACE:${_gen}>)
target_link_libraries(pliant_validator_proto PUBLIC gRPC::grpc++ protobuf::libprotobuf)
install(TARGETS pliant_validator_proto EXPORT pliantTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
