// Core events <-> the protocol's Event, both ways: the server encodes what its World
// raised, a client decodes what it receives. The two enums are mapped by one table that
// is checked at compile time to cover both completely. Pure functions; any thread.
#pragma once

#include <expected>
#include <optional>

#include "shared/common/error.h"
#include "shared/wire/event.h"
#include "sortie/v1/sortie.pb.h"

namespace sortie::wire {

v1::EventType ToProto(EventType type);
// The core type of a protocol value, if it has one (not for UNSPECIFIED or a value
// from a newer protocol).
std::optional<EventType> FromProto(v1::EventType type);

// Fills `out` (cleared first) with the event's fields, quantised as the protocol says.
// The TARGET_PLACED event's entity_info is the publisher's to add.
void EncodeEvent(const Event& event, v1::Event& out);

// Reads an Event; fails naming the field for an unknown type or a vector field with
// other than three components.
std::expected<Event, Error> DecodeEvent(const v1::Event& in);

}  // namespace sortie::wire
