// The trainee's own aircraft, predicted: the station runs the same vehicle model as the
// server (the same core, compiled with the same flags) from the server's exact state
// (OwnVehicleState) and replays the inputs the server has not applied yet, so the stick
// moves the picture in the frame it moves, however far away the server is.
//
// Timing. The server applies an input from the tick after the one it arrived in, and
// tells (input_arrived_tick) when the input in force arrived. From those the predictor
// learns the offset between an input's send time (the local steady clock) and the tick
// it arrives in: the median of the last 32 such offsets. An input not yet applied is
// expected at its send time plus that offset; the aircraft is shown at the tick an
// input sent now would arrive in (the server's future by the one-way delay), which is
// where the pilot's stick acts. Gusts are held at the server's last value over the
// replay: a few tens of milliseconds of turbulence is below the goal's tolerance.
//
// Corrections. Each new server state is compared with what was predicted for its tick:
// that difference is the correction, measured (histograms in millimetres and
// millidegrees). The shown pose then blends from the old prediction to the new one with
// a time constant (an exponential decay of the offset), unless the jump is a teleport
// (a respawn or reposition), which is shown at once.
//
// Threads: one thread at a time (the station's render loop, through the world view);
// allocation-free once warm except the input list.
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <expected>
#include <optional>
#include <vector>

#include "client/link/histogram.h"
#include "shared/common/error.h"
#include "shared/control/pilot_controls.h"
#include "shared/environment/terrain.h"
#include "shared/vehicle/registry.h"
#include "sortie/v1/sortie.pb.h"

namespace sortie::link {

struct PredictionOptions {
  double blend_time_constant_s = 0.05;  // corrections fade with this time constant
  double teleport_distance_m = 50.0;    // a correction beyond this is shown at once
  std::size_t max_inputs = 2048;        // unapplied inputs remembered (8 s at 250 Hz)
  // Replay at most this many ticks at once (a stalled server: the prediction holds at
  // this horizon ahead of its last state rather than flying on unchecked).
  std::uint64_t max_replay_ticks = 500;
};

struct PredictionStats {
  std::uint64_t server_states = 0;   // OwnVehicleState messages taken
  std::uint64_t rejected_states = 0; // that did not decode (logged by the caller)
  std::uint64_t teleports = 0;       // corrections beyond teleport_distance_m
  std::uint64_t ticks_simulated = 0;
  Histogram correction_mm;    // |server position - predicted position| at the server's tick
  Histogram correction_mdeg;  // the attitude's difference, as one rotation angle
};

// What the station shows of its own aircraft.
struct PredictedPose {
  std::uint64_t tick = 0;  // the server tick this pose is predicted for
  vehicle::Pose pose;      // with the blending offset applied
  vehicle::Pose raw;       // the model's own prediction, without it
  bool frozen = false;     // the instructor froze it: held where the server has it
};

class OwnPrediction {
 public:
  // `models` and `terrain` outlive the prediction; `mode` is the session's control mode.
  OwnPrediction(const vehicle::VehicleModels& models, const environment::Terrain& terrain,
                control::ControlMode mode, PredictionOptions options = {});

  // An input just sent (its sequence from Link::SendInput), with the local time it was
  // sent at (steady clock, seconds). Controls as given; rounded here as the wire does.
  void OnInputSent(std::uint32_t sequence, const control::PilotControls& controls, double sent_s);

  // The server's exact state of the aircraft. Fails, naming what is wrong, for a type
  // this build does not know or a state that does not decode; nothing changes then.
  std::expected<void, Error> OnServerState(const v1::OwnVehicleState& state);

  // The aircraft at local time `now_s`, predicted and blended; nothing before the first
  // server state.
  std::optional<PredictedPose> PoseAt(double now_s);

  // The tick an input sent at `sent_s` is expected to arrive in, once known.
  std::optional<double> ArrivalTickOf(double sent_s) const;

  const PredictionStats& Stats() const { return stats_; }
  // The air at the aircraft in the server's last state (zero before one).
  math::Vec3 WindNed() const { return base_ ? base_->wind_ned_mps : math::Vec3::Zero(); }

 private:
  struct SentInput {
    std::uint32_t sequence = 0;
    control::PilotControls controls;  // as the server reads them
    double sent_s = 0.0;
  };
  // The newest server state, decoded.
  struct Base {
    vehicle::AnyVehicle<vehicle::StateOf> state;
    std::uint64_t tick = 0;
    std::uint32_t sequence = 0;  // input in force
    bool stale = false;
    bool frozen = false;
    math::Vec3 wind_ned_mps = math::Vec3::Zero();
  };
  struct HistoryEntry {
    std::uint64_t tick = ~std::uint64_t{0};
    vehicle::Pose pose;
  };
  static constexpr std::size_t kHistory = 1024;

  const SentInput* Find(std::uint32_t sequence) const;
  // The controls in force at `tick` (> base tick), by the inputs' expected arrivals.
  control::PilotControls ControlsAt(std::uint64_t tick) const;
  // Steps current_ from current_tick_ to `tick`, recording poses.
  void AdvanceTo(std::uint64_t tick);
  // Starts again from the server's state and flies to `tick`.
  void ReplayFromBase(std::uint64_t tick);
  void Remember(std::uint64_t tick, const vehicle::Pose& pose);
  const vehicle::Pose* Remembered(std::uint64_t tick) const;

  const vehicle::VehicleModels& models_;
  const environment::Terrain& terrain_;
  control::ControlMode mode_;
  PredictionOptions options_;

  std::deque<SentInput> inputs_;            // ascending sequence
  std::deque<double> arrival_offsets_;      // tick - sent_s * 1000, newest last
  std::optional<double> arrival_offset_;    // their median
  std::optional<Base> base_;
  bool rebase_ = false;                     // a new base since the last PoseAt
  bool resimulate_ = false;                 // an input for a tick already predicted
  vehicle::AnyVehicle<vehicle::StateOf> current_;  // the prediction, at current_tick_
  std::uint64_t current_tick_ = 0;
  std::array<HistoryEntry, kHistory> history_{};
  // The blend: shown = raw displaced by this offset, which decays.
  math::Vec3 offset_position_m_ = math::Vec3::Zero();
  math::Quat offset_rotation_ = math::Quat::Identity();  // shown q = offset * raw q
  std::optional<double> last_pose_s_;
  std::uint64_t last_shown_tick_ = 0;
  PredictionStats stats_;
};

}  // namespace sortie::link
