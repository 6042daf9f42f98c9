#include "client/link/session_link.h"

#include <spdlog/spdlog.h>

#include <chrono>

namespace sortie::link {
namespace {

constexpr double kMaxBackoffS = 8.0;

double NowS() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

SessionLink::SessionLink(SessionLinkOptions options, SessionListener& listener)
    : options_(std::move(options)), listener_(listener) {
  controls_.stick.throttle = 0.7;
  boost::asio::post(io_, [this] { Connect(); });
  thread_ = std::thread([this] {
    // One catch-all: a failure here must end the link cleanly, not the process.
    try {
      auto work = boost::asio::make_work_guard(io_);
      io_.run();
    } catch (const std::exception& e) {
      spdlog::error("session link: {}", e.what());
      listener_.OnConnectionLost(std::string("network thread failed: ") + e.what());
    }
  });
}

SessionLink::~SessionLink() {
  io_.stop();
  thread_.join();
  link_.reset();
}

void SessionLink::SetControls(const control::PilotControls& controls, bool trigger) {
  std::lock_guard lock(mutex_);
  controls_ = controls;
  trigger_ = trigger;
}

std::string SessionLink::Status() const {
  std::lock_guard lock(mutex_);
  return status_;
}

void SessionLink::SetStatus(std::string status) {
  std::lock_guard lock(mutex_);
  status_ = std::move(status);
}

void SessionLink::Connect() {
  joined_ = false;
  link_ = std::make_unique<Link>(io_);
  SetStatus("connecting to " + options_.server.ToString());
  link_->SetSnapshotHandler([this](const v1::Snapshot& s) { listener_.OnSnapshot(s, NowS()); });
  link_->SetEventHandler([this](const v1::EventBatch& b) { listener_.OnEvents(b); });
  link_->SetOwnStateHandler([this](const v1::OwnVehicleState& s) { listener_.OnOwnState(s); });
  link_->SetErrorHandler([this](const LinkError& e) {
    if (e.fatal) return Lost(e.message);
    spdlog::warn("server: {}", e.message);  // about an input: logged, the link stays
  });
  link_->AsyncConnect(options_.server.host, options_.server.port, [this](Result<void> connected) {
    if (!connected) return Lost("cannot reach " + options_.server.ToString() + ": " + connected.error().message);
    HelloRequest hello;
    hello.role = options_.observer ? v1::ROLE_OBSERVER : v1::ROLE_TRAINEE;
    hello.client_name = options_.client_name + " " + options_.callsign;
    hello.resume_token = resume_token_;
    link_->AsyncHello(hello, [this](Result<HelloResult> welcome) {
      if (!welcome) {
        // A token the server no longer knows (it restarted): join afresh.
        if (!resume_token_.empty() && welcome.error().code == v1::ERROR_CODE_INVALID_ARGUMENT) {
          spdlog::warn("{}: the aircraft could not be taken back ({}); joining anew", options_.client_name,
                       welcome.error().message);
          resume_token_.clear();
          return Retry();
        }
        return Lost("hello refused: " + welcome.error().message);
      }
      if (welcome->resumed) return Joined(*welcome->resumed);
      v1::JoinSession join;
      join.set_session_id(options_.session_id);
      join.set_join_code(options_.join_code);
      if (!options_.observer) {
        join.set_callsign(options_.callsign);
        join.set_aircraft_type(static_cast<v1::AircraftType>(options_.aircraft_type));
      }
      link_->AsyncJoinSession(join, [this](Result<v1::Joined> joined) {
        if (!joined) return Lost("join refused: " + joined.error().message);
        Joined(*joined);
      });
    });
  });
}

void SessionLink::Joined(const v1::Joined& joined) {
  joined_ = true;
  ever_joined_ = true;
  backoff_s_ = 0.5;
  if (!joined.resume_token().empty()) resume_token_ = joined.resume_token();
  listener_.OnJoined(joined, NowS());
  SetStatus("session " + std::to_string(joined.session().session_id()) + " (" + joined.session().name() + ")");
  spdlog::info("{}: joined session {} as entity {}", options_.client_name, joined.session().session_id(),
               joined.entity_id());
  if (!options_.observer) SendInput();
}

void SessionLink::Lost(const std::string& reason) {
  spdlog::warn("{}: {}", options_.client_name, reason);
  listener_.OnConnectionLost(reason);
  SetStatus(reason);
  joined_ = false;
  input_timer_.cancel();
  Retry();
}

void SessionLink::Retry() {
  retry_timer_.expires_after(std::chrono::milliseconds(static_cast<int>(backoff_s_ * 1000)));
  backoff_s_ = std::min(kMaxBackoffS, backoff_s_ * 2.0);
  retry_timer_.async_wait([this](const boost::system::error_code& ec) {
    if (ec) return;
    // The old link is destroyed from here, never from inside its own callback.
    link_.reset();
    Connect();
  });
}

void SessionLink::SendInput() {
  if (!joined_ || !link_) return;
  Input input;
  {
    std::lock_guard lock(mutex_);
    input.stick_roll = controls_.stick.roll;
    input.stick_pitch = controls_.stick.pitch;
    input.stick_yaw = controls_.stick.yaw;
    input.throttle = controls_.stick.throttle;
    input.brake_left = controls_.brake_left;
    input.brake_right = controls_.brake_right;
    input.buttons = controls_.buttons;
    input.trigger = trigger_;
  }
  const double sent = NowS();
  if (auto sequence = link_->SendInput(input)) {
    listener_.OnInputSent(*sequence, ControlsOf(input), sent);
    ++inputs_sent_;
  }
  // A steady rate: each deadline from the last, not from when the send finished.
  const auto period = std::chrono::microseconds(static_cast<long>(1e6 / options_.input_rate_hz));
  const auto now = std::chrono::steady_clock::now();
  next_input_ = next_input_ + period < now ? now + period : next_input_ + period;
  input_timer_.expires_at(next_input_);
  input_timer_.async_wait([this](const boost::system::error_code& ec) {
    if (!ec) SendInput();
  });
}

}  // namespace sortie::link
