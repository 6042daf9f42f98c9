// A station's (or a motion platform's) connection to its session, on its own thread:
// connects, says Hello, joins (or takes its aircraft back with the resume token after a
// loss), tells its listener everything that arrives, sends the newest controls at the
// input rate from a steady timer (trainees), and when the connection fails or ends tells
// the listener and tries again with back-off (0.5 s doubling to 8 s). A restarted
// server has forgotten the token: the link then joins afresh.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "client/link/endpoint.h"
#include "client/link/link.h"
#include "client/link/session_listener.h"

namespace sortie::link {

struct SessionLinkOptions {
  Endpoint server;
  std::uint32_t session_id = 0;
  std::string join_code;
  std::string callsign;
  int aircraft_type = 0;  // the protocol's AircraftType
  bool observer = false;
  double input_rate_hz = 250.0;
  std::string client_name = "sortie-station";  // the Hello's, with the callsign appended
};

class SessionLink {
 public:
  // `listener` outlives the link; it is called on the link's thread.
  SessionLink(SessionLinkOptions options, SessionListener& listener);
  ~SessionLink();  // stops the thread; the connection closes
  SessionLink(const SessionLink&) = delete;
  SessionLink& operator=(const SessionLink&) = delete;

  // The controls the next inputs carry (any thread; a copy under a mutex).
  void SetControls(const control::PilotControls& controls, bool trigger);
  bool EverJoined() const { return ever_joined_; }
  std::uint64_t InputsSent() const { return inputs_sent_; }
  // What the link is doing, for the screen ("connecting to ...", "joined session 3").
  std::string Status() const;

 private:
  void Connect();
  void Joined(const v1::Joined& joined);
  void Lost(const std::string& reason);
  void Retry();
  void SendInput();
  void SetStatus(std::string status);

  SessionLinkOptions options_;
  SessionListener& listener_;
  boost::asio::io_context io_;
  boost::asio::steady_timer input_timer_{io_};
  boost::asio::steady_timer retry_timer_{io_};
  std::unique_ptr<Link> link_;
  std::string resume_token_;
  double backoff_s_ = 0.5;
  std::chrono::steady_clock::time_point next_input_{};
  bool joined_ = false;  // network thread
  std::atomic<bool> ever_joined_ = false;
  std::atomic<std::uint64_t> inputs_sent_ = 0;
  mutable std::mutex mutex_;
  control::PilotControls controls_;  // guarded by mutex_
  bool trigger_ = false;             // guarded by mutex_
  std::string status_;               // guarded by mutex_
  std::thread thread_;
};

}  // namespace sortie::link
