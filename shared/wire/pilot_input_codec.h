// A pilot's controls <-> the protocol's PilotInput, both ways: the station encodes what
// its stick says, the server decodes it (then validates it), and a station predicting
// its own aircraft decodes its own encoding so that it flies exactly the controls the
// server will (the wire carries floats). Pure functions; any thread.
#pragma once

#include "shared/control/pilot_controls.h"
#include "sortie/v1/sortie.pb.h"

namespace sortie::wire {

// Sets the stick, throttle, brakes, buttons and trigger of `out`; its sequence and
// client time are the sender's.
void EncodePilotControls(const control::PilotControls& controls, bool trigger, v1::PilotInput& out);

// The controls an input carries, not yet validated (ValidatePilotControls does that).
control::PilotControls DecodePilotControls(const v1::PilotInput& in);

// `controls` as the receiver of their encoding reads them (rounded to the wire's floats).
control::PilotControls AsSent(const control::PilotControls& controls);

}  // namespace sortie::wire
