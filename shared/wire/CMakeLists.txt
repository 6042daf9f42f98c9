# sortie_wire: core types <-> protocol messages, and stream framing. Knows both the
# core and the protocol so that neither knows the other.
add_library(sortie_wire STATIC framing.cc entity_codec.cc event_codec.cc pilot_input_codec.cc)
target_link_libraries(sortie_wire PUBLIC sortie_core sortie_proto)
