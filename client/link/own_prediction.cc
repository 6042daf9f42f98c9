#include "client/link/own_prediction.h"

#include <algorithm>
#include <cmath>
#include <span>

#include "shared/vehicle/state_pack.h"
#include "shared/wire/pilot_input_codec.h"

namespace sortie::link {
namespace {

// Arrival offsets kept for the median: about half a second of inputs at 60 Hz states.
constexpr std::size_t kOffsetSamples = 32;

double AngleBetween(const math::Quat& a, const math::Quat& b) {
  const double dot = std::min(1.0, std::fabs(a.dot(b)));
  return 2.0 * std::acos(dot);
}

template <class V>
vehicle::Pose PoseOfAny(const vehicle::AnyVehicle<vehicle::StateOf>& any) {
  return V::PoseOf(std::get<vehicle::kVehicleIndex<V>>(any));
}

vehicle::Pose PoseOf(const vehicle::AnyVehicle<vehicle::StateOf>& any) {
  return vehicle::WithVehicle(static_cast<vehicle::VehicleTypeIndex>(any.index()),
                              [&]<class V>() { return PoseOfAny<V>(any); });
}

}  // namespace

OwnPrediction::OwnPrediction(const vehicle::VehicleModels& models, const environment::Terrain& terrain,
                             control::ControlMode mode, PredictionOptions options)
    : models_(models), terrain_(terrain), mode_(mode), options_(options) {}

void OwnPrediction::OnInputSent(std::uint32_t sequence, const control::PilotControls& controls, double sent_s) {
  if (!inputs_.empty() && sequence <= inputs_.back().sequence) inputs_.clear();  // a new link counts from 1
  inputs_.push_back({sequence, wire::AsSent(controls), sent_s});
  while (inputs_.size() > options_.max_inputs) inputs_.pop_front();
  // An input that flies in a tick already predicted: predict again from the server's
  // state, so that the stick shows in this frame (no blending: the pilot did it).
  if (base_ && arrival_offset_ && std::floor(sent_s * 1000.0 + *arrival_offset_) + 1.0 <= static_cast<double>(current_tick_))
    resimulate_ = true;
}

const OwnPrediction::SentInput* OwnPrediction::Find(std::uint32_t sequence) const {
  const auto it = std::lower_bound(inputs_.begin(), inputs_.end(), sequence,
                                   [](const SentInput& i, std::uint32_t s) { return i.sequence < s; });
  return it != inputs_.end() && it->sequence == sequence ? &*it : nullptr;
}

std::expected<void, Error> OwnPrediction::OnServerState(const v1::OwnVehicleState& m) {
  const auto type = vehicle::FindVehicleByWireType(m.type());
  if (!type) {
    ++stats_.rejected_states;
    return std::unexpected(Error{"own state: aircraft type " + std::to_string(m.type()) + " is not known here"});
  }
  if (m.wind_ned_mps_size() != 3 || !std::isfinite(m.wind_ned_mps(0)) || !std::isfinite(m.wind_ned_mps(1)) ||
      !std::isfinite(m.wind_ned_mps(2))) {
    ++stats_.rejected_states;
    return std::unexpected(Error{"own state: wind_ned_mps must be three finite values"});
  }
  const std::span<const double> packed(m.state().data(), static_cast<std::size_t>(m.state_size()));
  auto state = vehicle::WithVehicle(
      *type, [&]<class V>() -> std::expected<vehicle::AnyVehicle<vehicle::StateOf>, Error> {
        auto unpacked = vehicle::UnpackState<V>(packed);
        if (!unpacked) return std::unexpected(unpacked.error());
        return vehicle::AnyVehicle<vehicle::StateOf>(std::in_place_index<vehicle::kVehicleIndex<V>>,
                                                     std::move(*unpacked));
      });
  if (!state) {
    ++stats_.rejected_states;
    return std::unexpected(state.error().WithContext("own state"));
  }
  if (base_ && m.tick() <= base_->tick) return {};  // older than what we have (cannot happen on TCP)
  ++stats_.server_states;

  // How far the prediction of this tick was off.
  const vehicle::Pose server = PoseOf(*state);
  if (const vehicle::Pose* predicted = Remembered(m.tick()); predicted && !(base_ && base_->frozen)) {
    const double distance = (server.position_ned_m - predicted->position_ned_m).norm();
    stats_.correction_mm.Add(std::llround(distance * 1000.0));
    stats_.correction_mdeg.Add(
        std::llround(AngleBetween(server.q_ned_from_body, predicted->q_ned_from_body) * 180.0 / M_PI * 1000.0));
  }

  // A newly arrived input tells when inputs arrive.
  const bool new_input = !base_ || m.last_input_sequence() != base_->sequence;
  if (const SentInput* input = Find(m.last_input_sequence()); input && new_input) {
    arrival_offsets_.push_back(static_cast<double>(m.input_arrived_tick()) - input->sent_s * 1000.0);
    while (arrival_offsets_.size() > kOffsetSamples) arrival_offsets_.pop_front();
    std::vector<double> sorted(arrival_offsets_.begin(), arrival_offsets_.end());
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(sorted.size() / 2), sorted.end());
    arrival_offset_ = sorted[sorted.size() / 2];
  }
  // Inputs before the one in force will not fly again.
  while (!inputs_.empty() && inputs_.front().sequence < m.last_input_sequence()) inputs_.pop_front();

  base_ = Base{std::move(*state), m.tick(), m.last_input_sequence(), m.input_stale(), m.frozen(),
               math::Vec3(m.wind_ned_mps(0), m.wind_ned_mps(1), m.wind_ned_mps(2))};
  rebase_ = true;
  return {};
}

std::optional<double> OwnPrediction::ArrivalTickOf(double sent_s) const {
  if (!arrival_offset_) return std::nullopt;
  return sent_s * 1000.0 + *arrival_offset_;
}

control::PilotControls OwnPrediction::ControlsAt(std::uint64_t tick) const {
  // The input in force at the base, then any later one expected to have arrived before
  // `tick` (an input flies from the tick after the one it arrives in).
  const SentInput* in_force = Find(base_->sequence);
  control::PilotControls controls;
  if (in_force && !base_->stale) {
    controls = in_force->controls;
  } else {
    // What the server flies on a stale input: stick centred, throttle held, brakes on.
    controls.stick.throttle = in_force ? in_force->controls.stick.throttle : 0.0;
    controls.brake_left = controls.brake_right = 1.0;
  }
  if (!arrival_offset_) return controls;
  for (const SentInput& input : inputs_) {
    if (input.sequence <= base_->sequence) continue;
    const double arrival = std::max(input.sent_s * 1000.0 + *arrival_offset_, static_cast<double>(base_->tick));
    if (std::floor(arrival) + 1.0 > static_cast<double>(tick)) break;  // later inputs arrive later
    controls = input.controls;
  }
  return controls;
}

void OwnPrediction::Remember(std::uint64_t tick, const vehicle::Pose& pose) {
  history_[tick % kHistory] = {tick, pose};
}

const vehicle::Pose* OwnPrediction::Remembered(std::uint64_t tick) const {
  const HistoryEntry& e = history_[tick % kHistory];
  return e.tick == tick ? &e.pose : nullptr;
}

void OwnPrediction::AdvanceTo(std::uint64_t tick) {
  const environment::Environment env{&terrain_, base_->wind_ned_mps};
  vehicle::WithVehicle(static_cast<vehicle::VehicleTypeIndex>(current_.index()), [&]<class V>() {
    const typename V::Model& model = models_.Get<V>();
    typename V::State& state = std::get<vehicle::kVehicleIndex<V>>(current_);
    while (current_tick_ < tick) {
      const std::uint64_t next = current_tick_ + 1;
      auto demand = V::DemandFrom(model, ControlsAt(next), mode_);
      if (!demand) demand = V::DemandFrom(model, control::PilotControls{}, mode_);
      // A fault (the model left its envelope) holds the prediction; the server's next
      // state decides what happened.
      if (!V::Tick(model, *demand, env, state)) return;
      current_tick_ = next;
      ++stats_.ticks_simulated;
      Remember(next, V::PoseOf(state));
    }
  });
}

void OwnPrediction::ReplayFromBase(std::uint64_t tick) {
  current_ = base_->state;
  current_tick_ = base_->tick;
  Remember(current_tick_, PoseOf(current_));
  AdvanceTo(tick);
}

std::optional<PredictedPose> OwnPrediction::PoseAt(double now_s) {
  if (!base_) return std::nullopt;
  // The tick an input sent now arrives in, and the first one it flies in.
  std::uint64_t target = base_->tick;
  if (arrival_offset_) {
    const double arrival = std::floor(now_s * 1000.0 + *arrival_offset_) + 1.0;
    if (arrival > static_cast<double>(base_->tick)) target = static_cast<std::uint64_t>(arrival);
  }
  target = std::min(target, base_->tick + options_.max_replay_ticks);

  if (base_->frozen) {
    current_ = base_->state;
    current_tick_ = base_->tick;
    offset_position_m_.setZero();
    offset_rotation_ = math::Quat::Identity();
    rebase_ = false;
    last_pose_s_ = now_s;
    const vehicle::Pose pose = PoseOf(current_);
    return PredictedPose{current_tick_, pose, pose, true};
  }

  if (rebase_) {
    // What was shown last, to blend from.
    std::optional<vehicle::Pose> shown;
    if (last_pose_s_)
      if (const vehicle::Pose* raw = Remembered(last_shown_tick_)) {
        shown = *raw;
        shown->position_ned_m += offset_position_m_;
        shown->q_ned_from_body = offset_rotation_ * raw->q_ned_from_body;
      }
    const std::uint64_t shown_tick = last_shown_tick_;
    ReplayFromBase(std::max(target, shown_tick));
    offset_position_m_.setZero();
    offset_rotation_ = math::Quat::Identity();
    if (shown) {
      if (const vehicle::Pose* now_raw = Remembered(shown_tick)) {
        const math::Vec3 jump = shown->position_ned_m - now_raw->position_ned_m;
        if (jump.norm() > options_.teleport_distance_m) {
          ++stats_.teleports;
        } else {
          offset_position_m_ = jump;
          offset_rotation_ = (shown->q_ned_from_body * now_raw->q_ned_from_body.conjugate()).normalized();
        }
      }
    }
    rebase_ = false;
  } else if (resimulate_) {
    ReplayFromBase(std::max(target, current_tick_));
  } else if (target > current_tick_) {
    AdvanceTo(target);
  }
  resimulate_ = false;

  if (last_pose_s_) {
    const double decay = std::exp(-std::max(0.0, now_s - *last_pose_s_) / options_.blend_time_constant_s);
    offset_position_m_ *= decay;
    offset_rotation_ = math::Quat::Identity().slerp(decay, offset_rotation_);
  }
  last_pose_s_ = now_s;
  last_shown_tick_ = current_tick_;

  PredictedPose out;
  out.tick = current_tick_;
  out.raw = PoseOf(current_);
  out.pose = out.raw;
  out.pose.position_ned_m += offset_position_m_;
  out.pose.q_ned_from_body = (offset_rotation_ * out.raw.q_ned_from_body).normalized();
  return out;
}

}  // namespace sortie::link
