#include "client/link/link.h"

#include <google/protobuf/arena.h>

#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <deque>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

#include "shared/wire/framing.h"
#include "shared/wire/pilot_input_codec.h"

namespace sortie::link {

namespace asio = boost::asio;
using asio::ip::tcp;
using Clock = std::chrono::steady_clock;
using BodyCase = v1::ServerMessage::BodyCase;

namespace {

// A synchronous call waits this much longer than the request's own timer, which is what
// normally ends it; the margin only matters if that timer could not run.
constexpr std::chrono::milliseconds kSyncGrace{1000};

LinkError MakeLinkError(LinkErrorKind kind, std::string message, bool fatal = false) {
  LinkError e;
  e.message = std::move(message);
  e.kind = kind;
  e.fatal = fatal;
  return e;
}

LinkError Refused(const v1::ErrorReply& reply) {
  LinkError e =
      MakeLinkError(LinkErrorKind::kRefused,
                    v1::ErrorCode_Name(reply.code()) + ": " + reply.message(), reply.fatal());
  // Keep the code even if a newer server sends one this build does not know by name.
  e.code = reply.code();
  if (!v1::ErrorCode_IsValid(reply.code()))
    e.message =
        "error code " + std::to_string(static_cast<int>(reply.code())) + ": " + reply.message();
  return e;
}

const char* BodyName(BodyCase body) {
  switch (body) {
    case v1::ServerMessage::kWelcome:
      return "Welcome";
    case v1::ServerMessage::kSessionInfo:
      return "SessionInfo";
    case v1::ServerMessage::kJoined:
      return "Joined";
    case v1::ServerMessage::kSnapshot:
      return "Snapshot";
    case v1::ServerMessage::kEvents:
      return "EventBatch";
    case v1::ServerMessage::kError:
      return "ErrorReply";
    case v1::ServerMessage::kPong:
      return "Pong";
    case v1::ServerMessage::kSessionList:
      return "SessionList";
    case v1::ServerMessage::kAck:
      return "CommandAck";
    case v1::ServerMessage::kScores:
      return "Scores";
    case v1::ServerMessage::kOwnState:
      return "OwnVehicleState";
    case v1::ServerMessage::BODY_NOT_SET:
      break;
  }
  return "an empty message";
}

std::chrono::microseconds Since(std::uint64_t client_time_us) {
  const std::uint64_t now = ClientTimeUs();
  return std::chrono::microseconds(
      now >= client_time_us ? static_cast<std::int64_t>(now - client_time_us) : 0);
}

}  // namespace

const char* ToString(LinkErrorKind kind) {
  switch (kind) {
    case LinkErrorKind::kRefused:
      return "refused";
    case LinkErrorKind::kTimeout:
      return "timeout";
    case LinkErrorKind::kConnectFailed:
      return "connect failed";
    case LinkErrorKind::kDisconnected:
      return "disconnected";
    case LinkErrorKind::kMalformed:
      return "malformed";
    case LinkErrorKind::kNotConnected:
      return "not connected";
    case LinkErrorKind::kOverflow:
      return "overflow";
  }
  return "error";
}

std::uint64_t ClientTimeUs() {
  return static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::microseconds>(Clock::now().time_since_epoch())
          .count());
}

google::protobuf::ArenaOptions ArenaOptionsFor(std::vector<char>& block) {
  google::protobuf::ArenaOptions options;
  options.initial_block = block.data();
  options.initial_block_size = block.size();
  options.start_block_size = 64 * 1024;
  options.max_block_size = 1024 * 1024;
  return options;
}

const v1::EntityState* FindEntity(const v1::Snapshot& snapshot, std::uint32_t entity_id) {
  for (const v1::EntityState& e : snapshot.entities())
    if (e.entity_id() == entity_id) return &e;
  return nullptr;
}

// Everything the asynchronous operations touch. Shared with their handlers, so that a
// Link destroyed with operations in flight leaves them a live (but inert) object.
struct Link::Core : std::enable_shared_from_this<Link::Core> {
  enum class State { kIdle, kConnecting, kOpen, kClosed };
  using Reply = std::function<void(Result<v1::ServerMessage>)>;

  struct Pending {
    BodyCase expect = v1::ServerMessage::BODY_NOT_SET;
    std::string what;  // "JoinSession", for messages
    Reply done;
    std::unique_ptr<asio::steady_timer> timer;
  };

  Core(asio::io_context& io_context, LinkOptions link_options)
      : io(io_context),
        options(link_options),
        socket(io_context),
        resolver(io_context),
        connect_timer(io_context),
        keepalive_timer(io_context),
        reader(link_options.max_frame_bytes) {}

  asio::io_context& io;
  LinkOptions options;
  tcp::socket socket;
  tcp::resolver resolver;
  asio::steady_timer connect_timer;
  asio::steady_timer keepalive_timer;
  wire::FrameReader reader;
  std::array<char, 16 * 1024> read_buffer{};
  // Messages are parsed into an arena over a block this link owns, reset after each
  // dispatch: a snapshot of 200 aircraft is some 1400 small allocations otherwise, which
  // cost a bot process more than everything else it does.
  std::vector<char> arena_block = std::vector<char>(128 * 1024);
  google::protobuf::Arena arena{ArenaOptionsFor(arena_block)};

  State state = State::kIdle;
  bool destroyed = false;  // the Link is gone: call nothing of the user's any more
  bool connect_timed_out = false;
  std::string peer = "(not connected)";
  std::optional<LinkError> failure;  // why the connection ended, if it did

  // Sending: frames wait here, then go out in one gathered write.
  std::deque<std::string> queue;
  std::vector<std::string> in_flight;
  std::size_t in_flight_bytes = 0;
  std::size_t queued_bytes = 0;  // queue + in_flight
  bool writing = false;
  Clock::time_point last_send = Clock::now();

  std::uint32_t next_request_id = 1;
  std::unordered_map<std::uint32_t, Pending> pending;

  std::optional<v1::Welcome> welcome;
  std::uint32_t session_id = 0;
  std::uint32_t entity_id = 0;
  std::uint32_t snapshot_rate_hz = 0;
  std::optional<Clock::time_point> joined_at;

  std::uint32_t next_sequence = 1;
  std::deque<std::pair<std::uint32_t, Clock::time_point>> unacknowledged;  // sequence, sent
  std::optional<Clock::time_point> last_snapshot_at;
  bool capture_snapshot = false;
  std::optional<v1::Snapshot> captured;

  LinkStats stats;
  std::function<void(const v1::Snapshot&)> on_snapshot;
  std::function<void(const v1::EventBatch&)> on_events;
  std::function<void(const v1::OwnVehicleState&)> on_own_state;
  std::function<void(const LinkError&)> on_error;

  // Runs `f` later on the io thread, unless the Link is destroyed by then.
  template <class F>
  void Later(F f) {
    asio::post(io, [self = shared_from_this(), f = std::move(f)]() mutable {
      if (!self->destroyed) f();
    });
  }

  void Connect(const std::string& host, std::uint16_t port, Callback<void> done);
  void FinishConnect(const boost::system::error_code& ec, const Callback<void>& done);
  void Request(v1::ClientMessage message, BodyCase expect, std::string what, Reply done);
  // Registers the wait for a reply with request id `id`, failing it after the timeout.
  void Expect(std::uint32_t id, BodyCase expect, std::string what, Reply done);
  bool Send(const google::protobuf::MessageLite& message);
  void WriteMore();
  void ReadMore();
  void Dispatch(v1::ServerMessage& message);
  void OnSnapshot(const v1::Snapshot& snapshot);
  void OnEvents(const v1::EventBatch& batch);
  void StartKeepalive();
  void Keepalive(std::chrono::milliseconds interval);
  void Fail(LinkError error);
  void Close();
  void Destroy();
  void CloseSocket();
};

void Link::Core::Connect(const std::string& host, std::uint16_t port, Callback<void> done) {
  if (state != State::kIdle) {
    const char* why =
        state == State::kClosed ? "this link has closed (make a new one)" : "already connected";
    return Later([done = std::move(done),
                  e = MakeLinkError(LinkErrorKind::kNotConnected, peer + ": " + why)] {
      done(std::unexpected(e));
    });
  }
  state = State::kConnecting;
  const bool v6 = host.find(':') != std::string::npos;
  peer = (v6 ? "[" + host + "]" : host) + ":" + std::to_string(port);
  connect_timer.expires_after(options.connect_timeout);
  connect_timer.async_wait([self = shared_from_this()](const boost::system::error_code& ec) {
    if (ec || self->state != State::kConnecting) return;
    self->connect_timed_out = true;
    self->resolver.cancel();
    boost::system::error_code ignored;
    self->socket.close(ignored);
  });
  resolver.async_resolve(
      host, std::to_string(port),
      [self = shared_from_this(), done = std::move(done)](
          const boost::system::error_code& ec, const tcp::resolver::results_type& results) mutable {
        if (ec || self->state != State::kConnecting || self->connect_timed_out)
          return self->FinishConnect(ec, done);
        asio::async_connect(self->socket, results,
                            [self, done = std::move(done)](
                                const boost::system::error_code& connect_ec, const tcp::endpoint&) {
                              self->FinishConnect(connect_ec, done);
                            });
      });
}

void Link::Core::FinishConnect(const boost::system::error_code& ec, const Callback<void>& done) {
  if (destroyed) return;
  connect_timer.cancel();
  if (state == State::kClosed)  // Close() while connecting
    return done(std::unexpected(
        MakeLinkError(LinkErrorKind::kDisconnected, peer + ": closed by the client", true)));
  if (ec || connect_timed_out) {
    state = State::kClosed;
    CloseSocket();
    LinkError e = connect_timed_out
                      ? MakeLinkError(LinkErrorKind::kTimeout,
                                      peer + ": no connection within " +
                                          std::to_string(options.connect_timeout.count()) + " ms",
                                      true)
                      : MakeLinkError(LinkErrorKind::kConnectFailed,
                                      peer + ": cannot connect: " + ec.message(), true);
    failure = e;
    return done(std::unexpected(e));
  }
  // Inputs and snapshots are small and latency-bound: no Nagle batching.
  boost::system::error_code ignored;
  socket.set_option(tcp::no_delay(true), ignored);
  state = State::kOpen;
  last_send = Clock::now();
  ReadMore();
  done({});
}

void Link::Core::Request(v1::ClientMessage message, BodyCase expect, std::string what, Reply done) {
  if (state != State::kOpen) {
    LinkError e = failure ? *failure
                          : MakeLinkError(LinkErrorKind::kNotConnected,
                                          peer + ": " + what + " before the connection is open");
    return Later([done = std::move(done), e = std::move(e)] { done(std::unexpected(e)); });
  }
  if (!welcome && !message.has_hello()) {
    return Later([done = std::move(done),
                  e = MakeLinkError(LinkErrorKind::kNotConnected,
                                    peer + ": " + what + " before the server's Welcome")] {
      done(std::unexpected(e));
    });
  }
  // Never 0, which means "no reply needed"; wraps after four billion requests.
  const std::uint32_t id = next_request_id++;
  if (next_request_id == 0) next_request_id = 1;
  message.set_request_id(id);
  Expect(id, expect, std::move(what), std::move(done));
  Send(message);  // on overflow the link fails, and with it this request
}

void Link::Core::Expect(std::uint32_t id, BodyCase expect, std::string what, Reply done) {
  Pending p;
  p.expect = expect;
  p.what = std::move(what);
  p.done = std::move(done);
  p.timer = std::make_unique<asio::steady_timer>(io);
  p.timer->expires_after(options.request_timeout);
  p.timer->async_wait([self = shared_from_this(), id](const boost::system::error_code& ec) {
    if (ec || self->destroyed) return;
    const auto it = self->pending.find(id);
    if (it == self->pending.end()) return;
    Pending expired = std::move(it->second);
    self->pending.erase(it);
    expired.done(std::unexpected(MakeLinkError(
        LinkErrorKind::kTimeout, self->peer + ": no reply to " + expired.what + " within " +
                                     std::to_string(self->options.request_timeout.count()) +
                                     " ms")));
  });
  pending.emplace(id, std::move(p));
}

bool Link::Core::Send(const google::protobuf::MessageLite& message) {
  if (state != State::kOpen) return false;
  std::string frame = wire::EncodeFrame(message);
  if (queued_bytes + frame.size() > options.max_send_queue_bytes) {
    Fail(MakeLinkError(LinkErrorKind::kOverflow,
                       peer + ": more than " + std::to_string(options.max_send_queue_bytes) +
                           " bytes waiting to be sent (the server is not reading)",
                       true));
    return false;
  }
  stats.bytes_sent += frame.size();
  queued_bytes += frame.size();
  queue.push_back(std::move(frame));
  last_send = Clock::now();
  WriteMore();
  return true;
}

void Link::Core::WriteMore() {
  if (writing || state != State::kOpen || queue.empty()) return;
  in_flight.clear();
  in_flight_bytes = 0;
  while (!queue.empty()) {
    in_flight_bytes += queue.front().size();
    in_flight.push_back(std::move(queue.front()));
    queue.pop_front();
  }
  std::vector<asio::const_buffer> buffers;
  buffers.reserve(in_flight.size());
  for (const std::string& f : in_flight) buffers.emplace_back(asio::buffer(f));
  writing = true;
  asio::async_write(
      socket, buffers,
      [self = shared_from_this()](const boost::system::error_code& ec, std::size_t) {
        self->writing = false;
        if (self->state != State::kOpen) return;
        if (ec)
          return self->Fail(MakeLinkError(LinkErrorKind::kDisconnected,
                                          self->peer + ": write failed: " + ec.message(), true));
        self->queued_bytes -= self->in_flight_bytes;
        self->in_flight_bytes = 0;
        self->WriteMore();
      });
}

void Link::Core::ReadMore() {
  socket.async_read_some(
      asio::buffer(read_buffer),
      [self = shared_from_this()](const boost::system::error_code& ec, std::size_t n) {
        if (self->state != State::kOpen) return;
        if (ec) {
          return self->Fail(MakeLinkError(
              LinkErrorKind::kDisconnected,
              self->peer + (ec == asio::error::eof ? ": the server closed the connection"
                                                   : ": read failed: " + ec.message()),
              true));
        }
        self->stats.bytes_received += n;
        self->reader.Append(self->read_buffer.data(), n);
        while (self->state == State::kOpen) {
          auto frame = self->reader.Next();
          if (!frame) {
            return self->Fail(
                MakeLinkError(LinkErrorKind::kMalformed,
                              self->peer + ": " + wire::Describe(frame.error()) + " (maximum " +
                                  std::to_string(self->options.max_frame_bytes) + " bytes)",
                              true));
          }
          if (!*frame) break;
          const std::string_view payload = **frame;
          auto* incoming = google::protobuf::Arena::CreateMessage<v1::ServerMessage>(&self->arena);
          if (!incoming->ParseFromArray(payload.data(), static_cast<int>(payload.size()))) {
            return self->Fail(MakeLinkError(LinkErrorKind::kMalformed,
                                            self->peer + ": a frame of " +
                                                std::to_string(payload.size()) +
                                                " bytes does not parse as a ServerMessage",
                                            true));
          }
          ++self->stats.frames_received;
          self->Dispatch(*incoming);
          // Handlers ran synchronously and copied what they keep.
          self->arena.Reset();
        }
        if (self->state == State::kOpen) self->ReadMore();
      });
}

void Link::Core::Dispatch(v1::ServerMessage& m) {
  const BodyCase body = m.body_case();
  if (body == v1::ServerMessage::BODY_NOT_SET)
    return Fail(MakeLinkError(LinkErrorKind::kMalformed,
                              peer + ": a message without a known body (a newer protocol?)", true));
  if (body == v1::ServerMessage::kError) ++stats.errors_received;
  if (body == v1::ServerMessage::kPong) {
    stats.round_trip_us.Add(Since(m.pong().client_time_us()).count());
    stats.last_pong_server_tick = m.pong().server_tick();
  }

  if (m.request_id() != 0) {
    if (const auto it = pending.find(m.request_id()); it != pending.end()) {
      Pending p = std::move(it->second);
      pending.erase(it);
      p.timer->cancel();
      if (body == v1::ServerMessage::kError) {
        const LinkError e = Refused(m.error());
        p.done(std::unexpected(e));
        if (e.fatal) Fail(e);
        return;
      }
      if (body != p.expect) {
        const LinkError e = MakeLinkError(LinkErrorKind::kMalformed,
                                          peer + ": the reply to " + p.what + " is a " +
                                              BodyName(body) + ", expected " + BodyName(p.expect),
                                          true);
        p.done(std::unexpected(e));
        return Fail(e);
      }
      // Hand over a heap copy: the parsed message lives in the arena, reset after this.
      v1::ServerMessage reply;
      reply.Swap(&m);  // across arenas, Swap copies
      p.done(std::move(reply));
      return;
    }
  }

  switch (body) {
    case v1::ServerMessage::kSnapshot:
      return OnSnapshot(m.snapshot());
    case v1::ServerMessage::kEvents:
      return OnEvents(m.events());
    case v1::ServerMessage::kOwnState:
      if (on_own_state && !destroyed) on_own_state(m.own_state());
      return;
    case v1::ServerMessage::kError: {
      const LinkError e = Refused(m.error());
      if (e.fatal) return Fail(e);
      if (on_error && !destroyed) on_error(e);
      return;
    }
    case v1::ServerMessage::kPong:
      if (m.request_id() != 0) ++stats.late_replies;
      return;
    default:
      // A reply whose request already timed out (or one nobody asked for): nothing to
      // match it with, and nothing it could break.
      ++stats.late_replies;
      spdlog::debug("link {}: a {} for request {} nobody waits for", peer, BodyName(body),
                    m.request_id());
      return;
  }
}

void Link::Core::OnSnapshot(const v1::Snapshot& snapshot) {
  const Clock::time_point now = Clock::now();
  ++stats.snapshots_received;
  if (last_snapshot_at)
    stats.snapshot_interval_us.Add(
        std::chrono::duration_cast<std::chrono::microseconds>(now - *last_snapshot_at).count());
  last_snapshot_at = now;
  if (entity_id != 0) {
    if (const v1::EntityState* own = FindEntity(snapshot, entity_id)) {
      const std::uint32_t acknowledged = own->last_input_sequence();
      stats.last_acknowledged_sequence = std::max(stats.last_acknowledged_sequence, acknowledged);
      while (!unacknowledged.empty() && unacknowledged.front().first <= acknowledged) {
        stats.input_ack_us.Add(std::chrono::duration_cast<std::chrono::microseconds>(
                                   now - unacknowledged.front().second)
                                   .count());
        ++stats.inputs_acknowledged;
        unacknowledged.pop_front();
      }
    }
  }
  if (capture_snapshot) {
    captured = snapshot;
    capture_snapshot = false;
  }
  if (on_snapshot && !destroyed) on_snapshot(snapshot);
}

void Link::Core::OnEvents(const v1::EventBatch& batch) {
  ++stats.event_batches_received;
  // The server keeps a trainee whose aircraft was removed as a spectator: stop
  // expecting acknowledgements for an aircraft that is gone.
  for (const v1::Event& e : batch.events())
    if (e.type() == v1::EVENT_TYPE_REMOVED && e.entity_id() != 0 && e.entity_id() == entity_id &&
        batch.session_id() == session_id)
      entity_id = 0;
  if (on_events && !destroyed) on_events(batch);
}

void Link::Core::StartKeepalive() {
  if (!options.keepalive || !welcome) return;
  const std::uint32_t heartbeat_ms =
      welcome->heartbeat_timeout_ms() != 0 ? welcome->heartbeat_timeout_ms() : 9000;
  const auto interval =
      std::clamp(std::chrono::milliseconds(heartbeat_ms / 3), std::chrono::milliseconds(50),
                 std::chrono::milliseconds(10'000));
  Keepalive(interval);
}

void Link::Core::Keepalive(std::chrono::milliseconds interval) {
  keepalive_timer.expires_after(interval);
  keepalive_timer.async_wait(
      [self = shared_from_this(), interval](const boost::system::error_code& ec) {
        if (ec || self->state != State::kOpen) return;
        if (Clock::now() - self->last_send >= interval) {
          v1::ClientMessage ping;
          ping.mutable_ping()->set_client_time_us(ClientTimeUs());
          self->Send(ping);
        }
        self->Keepalive(interval);
      });
}

void Link::Core::CloseSocket() {
  boost::system::error_code ignored;
  resolver.cancel();
  connect_timer.cancel();
  keepalive_timer.cancel();
  if (socket.is_open()) {
    socket.shutdown(tcp::socket::shutdown_both, ignored);
    socket.close(ignored);
  }
}

void Link::Core::Fail(LinkError error) {
  if (state == State::kClosed) return;
  spdlog::debug("link {}: {} ({})", peer, error.message, ToString(error.kind));
  error.fatal = true;
  state = State::kClosed;
  failure = error;
  CloseSocket();
  // Move the table out first: a callback may start (and so fail) new requests.
  auto failed = std::move(pending);
  pending.clear();
  for (auto& [id, p] : failed) {
    p.timer->cancel();
    if (!destroyed) p.done(std::unexpected(error));
  }
  if (on_error && !destroyed) on_error(error);
}

void Link::Core::Close() {
  if (state == State::kClosed) return;
  // A connect in progress is reported by its own handler, which sees the state.
  state = State::kClosed;
  const LinkError e =
      MakeLinkError(LinkErrorKind::kDisconnected, peer + ": closed by the client", true);
  failure = e;
  CloseSocket();
  auto closed = std::move(pending);
  pending.clear();
  for (auto& [id, p] : closed) {
    p.timer->cancel();
    Later([done = std::move(p.done), e] { done(std::unexpected(e)); });
  }
}

void Link::Core::Destroy() {
  destroyed = true;
  state = State::kClosed;
  CloseSocket();
  for (auto& [id, p] : pending) p.timer->cancel();
  // Release what the callbacks hold once no handler of ours can be running any more.
  asio::post(io, [self = shared_from_this()] {
    self->pending.clear();
    self->on_snapshot = nullptr;
    self->on_events = nullptr;
    self->on_own_state = nullptr;
    self->on_error = nullptr;
  });
}

// ---- Link

control::PilotControls ControlsOf(const Input& input) {
  control::PilotControls c;
  c.stick = {input.stick_roll, input.stick_pitch, input.stick_yaw, input.throttle};
  c.brake_left = input.brake_left;
  c.brake_right = input.brake_right;
  c.buttons = input.buttons;
  return c;
}

Link::Link(asio::io_context& io, LinkOptions options)
    : io_(io), core_(std::make_shared<Core>(io, options)) {}

Link::~Link() { core_->Destroy(); }

void Link::AsyncConnect(const std::string& host, std::uint16_t port, Callback<void> done) {
  core_->Connect(host, port, std::move(done));
}

void Link::AsyncHello(HelloRequest request, Callback<HelloResult> done) {
  v1::ClientMessage m;
  v1::Hello* hello = m.mutable_hello();
  hello->set_protocol_version(1);
  hello->set_role(request.role);
  hello->set_credentials(request.credentials);
  hello->set_client_name(request.client_name);
  hello->set_resume_token(request.resume_token);
  const bool resuming = !request.resume_token.empty();
  core_->Request(
      std::move(m), v1::ServerMessage::kWelcome, "Hello",
      [core = core_.get(), resuming,
       done = std::move(done)](Result<v1::ServerMessage> reply) mutable {
        if (!reply) return done(std::unexpected(reply.error()));
        if (reply->welcome().protocol_version() != 1) {
          LinkError e = MakeLinkError(LinkErrorKind::kMalformed,
                                      core->peer + ": the server speaks protocol version " +
                                          std::to_string(reply->welcome().protocol_version()) +
                                          ", this client 1",
                                      true);
          done(std::unexpected(e));
          return core->Fail(e);
        }
        core->welcome = reply->welcome();
        core->StartKeepalive();
        HelloResult result;
        result.welcome = reply->welcome();
        if (!resuming) return done(std::move(result));
        // The server answers a resume with the Welcome and then, under the same request
        // id, the Joined that hands the aircraft back (or an ErrorReply).
        v1::Welcome welcome = reply->welcome();
        const std::uint32_t id = reply->request_id();
        core->Expect(id, v1::ServerMessage::kJoined, "Hello (resume)",
                     [core, welcome = std::move(welcome),
                      done = std::move(done)](Result<v1::ServerMessage> joined) {
                       if (!joined) return done(std::unexpected(joined.error()));
                       core->session_id = joined->joined().session().session_id();
                       core->entity_id = joined->joined().entity_id();
                       core->snapshot_rate_hz = joined->joined().session().snapshot_rate_hz();
                       core->joined_at = Clock::now();
                       core->last_snapshot_at.reset();
                       done(HelloResult{welcome, joined->joined()});
                     });
      });
}

void Link::AsyncCreateSession(const v1::CreateSession& request, Callback<v1::SessionInfo> done) {
  v1::ClientMessage m;
  *m.mutable_create_session() = request;
  core_->Request(std::move(m), v1::ServerMessage::kSessionInfo, "CreateSession",
                 [done = std::move(done)](Result<v1::ServerMessage> reply) {
                   if (!reply) return done(std::unexpected(reply.error()));
                   done(std::move(*reply->mutable_session_info()));
                 });
}

void Link::AsyncJoinSession(const v1::JoinSession& request, Callback<v1::Joined> done) {
  v1::ClientMessage m;
  *m.mutable_join_session() = request;
  core_->Request(std::move(m), v1::ServerMessage::kJoined, "JoinSession",
                 [core = core_.get(), done = std::move(done)](Result<v1::ServerMessage> reply) {
                   if (!reply) return done(std::unexpected(reply.error()));
                   const v1::Joined& joined = reply->joined();
                   core->session_id = joined.session().session_id();
                   core->entity_id = joined.entity_id();
                   core->snapshot_rate_hz = joined.session().snapshot_rate_hz();
                   core->joined_at = Clock::now();
                   core->last_snapshot_at.reset();  // intervals do not span a join
                   done(std::move(*reply->mutable_joined()));
                 });
}

void Link::AsyncLeaveSession(std::uint32_t session_id, Callback<v1::CommandAck> done) {
  v1::ClientMessage m;
  m.mutable_leave_session()->set_session_id(session_id);
  core_->Request(
      std::move(m), v1::ServerMessage::kAck, "LeaveSession",
      [core = core_.get(), session_id, done = std::move(done)](Result<v1::ServerMessage> reply) {
        if (!reply) return done(std::unexpected(reply.error()));
        if (core->session_id == session_id) {
          core->session_id = 0;
          core->entity_id = 0;
          core->snapshot_rate_hz = 0;
        }
        done(std::move(*reply->mutable_ack()));
      });
}

void Link::AsyncCommand(const v1::InstructorCommand& command, Callback<v1::CommandAck> done) {
  v1::ClientMessage m;
  *m.mutable_instructor_command() = command;
  core_->Request(std::move(m), v1::ServerMessage::kAck, "InstructorCommand",
                 [done = std::move(done)](Result<v1::ServerMessage> reply) {
                   if (!reply) return done(std::unexpected(reply.error()));
                   done(std::move(*reply->mutable_ack()));
                 });
}

void Link::AsyncListSessions(Callback<v1::SessionList> done) {
  v1::ClientMessage m;
  m.mutable_list_sessions();
  core_->Request(std::move(m), v1::ServerMessage::kSessionList, "ListSessions",
                 [done = std::move(done)](Result<v1::ServerMessage> reply) {
                   if (!reply) return done(std::unexpected(reply.error()));
                   done(std::move(*reply->mutable_session_list()));
                 });
}

void Link::AsyncGetScores(std::uint32_t session_id, Callback<v1::Scores> done) {
  v1::ClientMessage m;
  m.mutable_get_scores()->set_session_id(session_id);
  core_->Request(std::move(m), v1::ServerMessage::kScores, "GetScores",
                 [done = std::move(done)](Result<v1::ServerMessage> reply) {
                   if (!reply) return done(std::unexpected(reply.error()));
                   done(std::move(*reply->mutable_scores()));
                 });
}

void Link::AsyncPing(Callback<std::chrono::microseconds> done) {
  v1::ClientMessage m;
  m.mutable_ping()->set_client_time_us(ClientTimeUs());
  core_->Request(std::move(m), v1::ServerMessage::kPong, "Ping",
                 [done = std::move(done)](Result<v1::ServerMessage> reply) {
                   if (!reply) return done(std::unexpected(reply.error()));
                   done(Since(reply->pong().client_time_us()));
                 });
}

Result<std::uint32_t> Link::SendInput(const Input& input) {
  Core& c = *core_;
  if (c.state != Core::State::kOpen)
    return std::unexpected(c.failure
                               ? *c.failure
                               : MakeLinkError(LinkErrorKind::kNotConnected,
                                               c.peer + ": input before the connection is open"));
  v1::ClientMessage m;
  v1::PilotInput* p = m.mutable_pilot_input();
  const std::uint32_t sequence = c.next_sequence++;
  p->set_sequence(sequence);
  p->set_client_time_us(ClientTimeUs());
  wire::EncodePilotControls(ControlsOf(input), input.trigger, *p);
  if (!c.Send(m)) return std::unexpected(*c.failure);
  ++c.stats.inputs_sent;
  // Without an aircraft no snapshot will ever acknowledge it (the server refuses it).
  if (c.entity_id != 0) c.unacknowledged.emplace_back(sequence, Clock::now());
  while (c.unacknowledged.size() > c.options.max_unacknowledged_inputs) {
    c.unacknowledged.pop_front();
    ++c.stats.inputs_forgotten;
  }
  return sequence;
}

void Link::SendPing() {
  v1::ClientMessage m;
  m.mutable_ping()->set_client_time_us(ClientTimeUs());
  core_->Send(m);
}

void Link::SetSnapshotHandler(std::function<void(const v1::Snapshot&)> handler) {
  core_->on_snapshot = std::move(handler);
}
void Link::SetEventHandler(std::function<void(const v1::EventBatch&)> handler) {
  core_->on_events = std::move(handler);
}
void Link::SetOwnStateHandler(std::function<void(const v1::OwnVehicleState&)> handler) {
  core_->on_own_state = std::move(handler);
}
void Link::SetErrorHandler(std::function<void(const LinkError&)> handler) {
  core_->on_error = std::move(handler);
}

// ---- Synchronous API

bool Link::RunUntil(const std::function<bool()>& done, std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  while (!done()) {
    if (Clock::now() >= deadline) return false;
    if (io_.stopped()) io_.restart();
    // Out of work (rather than out of time): nothing left could make `done` true.
    if (io_.run_one_until(deadline) == 0 && io_.stopped()) return done();
  }
  return true;
}

template <class T, class Start>
Result<T> Link::Await(Start&& start, std::chrono::milliseconds bound) {
  // Shared with the callback: should the wait end first, a late call writes here
  // rather than into a dead stack frame.
  auto slot = std::make_shared<std::optional<Result<T>>>();
  start([slot](Result<T> r) { *slot = std::move(r); });
  RunUntil([&slot] { return slot->has_value(); }, bound + kSyncGrace);
  if (!slot->has_value())
    return std::unexpected(
        MakeLinkError(LinkErrorKind::kTimeout,
                      Peer() + ": no answer within " + std::to_string(bound.count()) + " ms"));
  return std::move(**slot);
}

Result<void> Link::Connect(const std::string& host, std::uint16_t port) {
  return Await<void>([&](Callback<void> done) { AsyncConnect(host, port, std::move(done)); },
                     core_->options.connect_timeout);
}

Result<HelloResult> Link::Hello(HelloRequest request) {
  // A resume waits for two replies, each within the request timeout.
  const auto bound = core_->options.request_timeout * (request.resume_token.empty() ? 1 : 2);
  return Await<HelloResult>(
      [&](Callback<HelloResult> done) { AsyncHello(std::move(request), std::move(done)); }, bound);
}

Result<v1::SessionInfo> Link::CreateSession(const v1::CreateSession& request) {
  return Await<v1::SessionInfo>(
      [&](Callback<v1::SessionInfo> done) { AsyncCreateSession(request, std::move(done)); },
      core_->options.request_timeout);
}

Result<v1::Joined> Link::JoinSession(const v1::JoinSession& request) {
  return Await<v1::Joined>(
      [&](Callback<v1::Joined> done) { AsyncJoinSession(request, std::move(done)); },
      core_->options.request_timeout);
}

Result<v1::CommandAck> Link::LeaveSession(std::uint32_t session_id) {
  return Await<v1::CommandAck>(
      [&](Callback<v1::CommandAck> done) { AsyncLeaveSession(session_id, std::move(done)); },
      core_->options.request_timeout);
}

Result<v1::CommandAck> Link::Command(const v1::InstructorCommand& command) {
  return Await<v1::CommandAck>(
      [&](Callback<v1::CommandAck> done) { AsyncCommand(command, std::move(done)); },
      core_->options.request_timeout);
}

Result<v1::SessionList> Link::ListSessions() {
  return Await<v1::SessionList>(
      [&](Callback<v1::SessionList> done) { AsyncListSessions(std::move(done)); },
      core_->options.request_timeout);
}

Result<v1::Scores> Link::GetScores(std::uint32_t session_id) {
  return Await<v1::Scores>([&](Callback<v1::Scores> done) { AsyncGetScores(session_id, std::move(done)); },
                           core_->options.request_timeout);
}

Result<std::chrono::microseconds> Link::Ping() {
  return Await<std::chrono::microseconds>(
      [&](Callback<std::chrono::microseconds> done) { AsyncPing(std::move(done)); },
      core_->options.request_timeout);
}

Result<v1::Snapshot> Link::WaitForSnapshot(std::chrono::milliseconds timeout) {
  Core& c = *core_;
  if (c.state != Core::State::kOpen)
    return std::unexpected(
        c.failure ? *c.failure
                  : MakeLinkError(LinkErrorKind::kNotConnected, c.peer + ": not connected"));
  c.captured.reset();
  c.capture_snapshot = true;
  RunUntil([&c] { return c.captured.has_value() || c.state != Core::State::kOpen; }, timeout);
  c.capture_snapshot = false;
  if (c.captured) {
    v1::Snapshot out = std::move(*c.captured);
    c.captured.reset();
    return out;
  }
  if (c.state != Core::State::kOpen && c.failure) return std::unexpected(*c.failure);
  return std::unexpected(
      MakeLinkError(LinkErrorKind::kTimeout,
                    c.peer + ": no snapshot within " + std::to_string(timeout.count()) + " ms"));
}

// ---- State

void Link::Close() { core_->Close(); }
bool Link::IsOpen() const { return core_->state == Core::State::kOpen; }
std::string Link::Peer() const { return core_->peer; }
const v1::Welcome* Link::GetWelcome() const { return core_->welcome ? &*core_->welcome : nullptr; }
std::uint32_t Link::JoinedSessionId() const { return core_->session_id; }
std::uint32_t Link::OwnEntityId() const { return core_->entity_id; }
std::uint32_t Link::SnapshotRateHz() const { return core_->snapshot_rate_hz; }
std::optional<std::chrono::steady_clock::time_point> Link::JoinedAt() const {
  return core_->joined_at;
}
const LinkStats& Link::Stats() const { return core_->stats; }

}  // namespace sortie::link
