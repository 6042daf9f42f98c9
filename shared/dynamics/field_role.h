// What a field of a vehicle's state is to the rest of the range: integrated (needed to
// reproduce the future: snapshots that restore a state carry it, determinism tests
// compare it) or derived (written by the last step, recomputable, shown and recorded).
// Every type's state list (VisitF16State, VisitC172State, ...) tags its fields with it.
#pragma once

namespace sortie::dynamics {

enum class FieldRole { kIntegrated, kDerived };

}  // namespace sortie::dynamics
