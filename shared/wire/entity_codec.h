// Core entity state <-> protocol EntityState, with the quantisation the protocol
// documents. Pure functions; any thread may call them.
#pragma once

#include <expected>

#include "shared/common/error.h"
#include "shared/wire/entity_state.h"
#include "sortie/v1/sortie.pb.h"

namespace sortie::wire {

// Fills `out` (cleared first). Values beyond what a field can hold are clamped to it.
void EncodeEntity(const EntitySample& sample, v1::EntityState& out);

// Reads an EntityState; fails (naming the field) if a vector field has the wrong number
// of components, more effectors than kMaxEffectors come, or the quaternion is zero. The
// three dynamics fields (rates, specific force, angular acceleration) may all be empty:
// an entity without dynamics.
std::expected<EntitySample, Error> DecodeEntity(const v1::EntityState& in);

}  // namespace sortie::wire
