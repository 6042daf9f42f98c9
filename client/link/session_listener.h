// What a session's connection tells those who follow it: the join, every snapshot with
// its arrival time, the events, the own aircraft's exact state, the inputs sent, and
// the loss of the connection. The world view (a station's render side) and the motion
// feed (a platform's) both listen; SessionLink calls them on its network thread, so an
// implementation must return quickly and hand off to its own thread itself.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "shared/control/pilot_controls.h"
#include "sortie/v1/sortie.pb.h"

namespace sortie::link {

class SessionListener {
 public:
  virtual ~SessionListener() = default;
  // Times are the local steady clock in seconds.
  virtual void OnJoined(const v1::Joined& joined, double now_s) = 0;
  virtual void OnSnapshot(const v1::Snapshot& snapshot, double arrival_s) = 0;
  virtual void OnEvents(const v1::EventBatch& batch) = 0;
  virtual void OnOwnState(const v1::OwnVehicleState& state) = 0;
  virtual void OnInputSent(std::uint32_t sequence, const control::PilotControls& controls, double sent_s) = 0;
  virtual void OnConnectionLost(const std::string& reason) = 0;
};

// Several listeners on one connection (a station that also drives its platform), called
// in the order given. Holds references: the listeners outlive it.
class ListenerFanOut final : public SessionListener {
 public:
  explicit ListenerFanOut(std::vector<SessionListener*> listeners) : listeners_(std::move(listeners)) {}
  void OnJoined(const v1::Joined& joined, double now_s) override {
    for (auto* l : listeners_) l->OnJoined(joined, now_s);
  }
  void OnSnapshot(const v1::Snapshot& snapshot, double arrival_s) override {
    for (auto* l : listeners_) l->OnSnapshot(snapshot, arrival_s);
  }
  void OnEvents(const v1::EventBatch& batch) override {
    for (auto* l : listeners_) l->OnEvents(batch);
  }
  void OnOwnState(const v1::OwnVehicleState& state) override {
    for (auto* l : listeners_) l->OnOwnState(state);
  }
  void OnInputSent(std::uint32_t sequence, const control::PilotControls& controls, double sent_s) override {
    for (auto* l : listeners_) l->OnInputSent(sequence, controls, sent_s);
  }
  void OnConnectionLost(const std::string& reason) override {
    for (auto* l : listeners_) l->OnConnectionLost(reason);
  }

 private:
  std::vector<SessionListener*> listeners_;
};

}  // namespace sortie::link
