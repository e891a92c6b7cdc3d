# Protocol messages of package bis.v1, compiled into a static library.
add_library(bis_proto STATIC
  bis/scenario.proto bis/experiment.proto bis/result.proto
  bis/leaderboard.proto bis/falsification.proto bis/certificate.proto)
target_link_libraries(bis_proto PUBLIC protobuf::libprotobuf)
target_include_directories(bis_proto PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
protobuf_generate(TARGET bis_proto LANGUAGE cpp
  IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
  PROTOC_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR})
# Generated code is not ours to warn about.
target_compile_options(bis_proto PRIVATE -w)
