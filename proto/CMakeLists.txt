# sortie_proto: the wire protocol's generated message classes. Only message
# definitions live here; translating simulation state to messages is shared/wire.
add_library(sortie_proto STATIC sortie/v1/sortie.proto)
protobuf_generate(TARGET sortie_proto LANGUAGE cpp
                  IMPORT_DIRS "${CMAKE_CURRENT_SOURCE_DIR}"
                  PROTOC_OUT_DIR "${CMAKE_CURRENT_BINARY_DIR}")
# Consumers include "sortie/v1/sortie.pb.h"; generated code is not ours to keep
# warning-free, so it comes in as a system header and compiles without warnings.
target_include_directories(sortie_proto SYSTEM PUBLIC "${CMAKE_CURRENT_BINARY_DIR}")
target_link_libraries(sortie_proto PUBLIC protobuf::libprotobuf)
target_compile_options(sortie_proto PRIVATE -w)
