// The client end of one connection to a Sortie range server (proto/sortie/v1/sortie.proto):
// connect, Hello, requests matched to their replies by request_id, pilot inputs, and the
// snapshots and events the server pushes, with the measurements every client reports
// (round trip, input-to-acknowledgement latency, snapshot intervals, bytes).
//
// Threads: a Link belongs to one boost::asio::io_context, and every handler and callback
// of the Link runs on whichever thread runs that io_context. Call a Link's methods from
// that thread only (or, before/between runs, from the thread that will run it). The
// asynchronous calls (Async*, SendInput) suit many links on one io_context driven by one
// thread (sortie-bot); the synchronous calls (Connect, Hello, CreateSession, ...) run the
// io_context themselves until their answer arrives or their timeout passes, so they are
// for a thread that owns the io_context and runs nothing else at the time (sortie-ctl,
// tests). Never call a synchronous method from inside a Link callback.
//
// Ownership: the caller owns the Link; callbacks are copied into it. Destroying the Link
// closes the connection and drops pending callbacks without calling them. One Link is one
// connection: after it closes, make a new Link.
#pragma once

#include <chrono>
#include <cstdint>
#include <expected>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "client/link/histogram.h"
#include "server/net/asio.h"
#include "shared/control/pilot_controls.h"
#include "shared/common/error.h"
#include "sortie/v1/sortie.pb.h"

namespace sortie::link {

enum class LinkErrorKind {
  kRefused,        // the server answered with an ErrorReply (code, fatal)
  kTimeout,        // no answer within the bound
  kConnectFailed,  // the address did not resolve or the connection was refused
  kDisconnected,   // the connection closed (by the server, the network or Close())
  kMalformed,      // the server sent bytes that are not a valid frame or message
  kNotConnected,   // a call that needs a connection (or a Welcome) before it had one
  kOverflow,       // too much queued for sending: the server is not reading
};
const char* ToString(LinkErrorKind kind);

// A failure of a Link call: an Error (one line, naming the peer or the server's code)
// plus what kind of failure it was, for callers that react to particular ones.
struct LinkError : Error {
  LinkErrorKind kind = LinkErrorKind::kDisconnected;
  v1::ErrorCode code = v1::ERROR_CODE_UNSPECIFIED;  // the server's code (kRefused)
  bool fatal = false;                               // the connection is closed or closing
};

template <class T>
using Result = std::expected<T, LinkError>;
template <class T>
using Callback = std::function<void(Result<T>)>;

struct LinkOptions {
  std::chrono::milliseconds connect_timeout{5000};  // resolve + connect
  std::chrono::milliseconds request_timeout{5000};  // each request until its reply
  // Server frames larger than this are malformed. Snapshots grow with the aircraft in a
  // session, so the bound is generous.
  std::size_t max_frame_bytes = 16u << 20;
  // Bytes waiting to be sent; beyond it the link fails with kOverflow.
  std::size_t max_send_queue_bytes = 1u << 20;
  // After the Welcome, send a Ping whenever nothing was sent for a third of the server's
  // heartbeat timeout, so a quiet link (an instructor watching) is not dropped.
  bool keepalive = true;
  // Inputs remembered until a snapshot acknowledges them (for the latency figure); the
  // oldest are forgotten (and counted) beyond it.
  std::size_t max_unacknowledged_inputs = 4096;
};

struct HelloRequest {
  v1::Role role = v1::ROLE_TRAINEE;
  std::string credentials;  // the instructor token; empty for other roles
  std::string client_name;
  std::string resume_token;  // a trainee taking its aircraft back (from Joined)
};

struct HelloResult {
  v1::Welcome welcome;
  std::optional<v1::Joined> resumed;  // set when a resume_token gave the aircraft back
};

// One pilot input; the link adds the sequence number and the send time.
struct Input {
  double stick_roll = 0.0;   // -1 (left) .. 1 (right)
  double stick_pitch = 0.0;  // -1 (push) .. 1 (pull)
  double stick_yaw = 0.0;    // -1 .. 1
  double throttle = 0.0;     // 0 .. 1
  bool trigger = false;
  std::uint32_t buttons = 0;  // PilotInput.buttons (trim, flaps)
  double brake_left = 0.0;    // 0 (released) .. 1 (full): wheel brakes, types with gear
  double brake_right = 0.0;
};

// What a link measured. Durations in microseconds.
struct LinkStats {
  std::uint64_t bytes_received = 0;
  std::uint64_t bytes_sent = 0;
  std::uint64_t frames_received = 0;
  std::uint64_t snapshots_received = 0;
  std::uint64_t event_batches_received = 0;
  std::uint64_t errors_received = 0;  // ErrorReply messages, matched or not
  std::uint64_t inputs_sent = 0;
  std::uint64_t inputs_acknowledged = 0;  // seen in a snapshot's last_input_sequence
  std::uint64_t inputs_forgotten = 0;     // beyond max_unacknowledged_inputs
  std::uint64_t late_replies = 0;         // replies to requests that had timed out
  std::uint32_t last_acknowledged_sequence = 0;
  std::uint64_t last_pong_server_tick = 0;  // Pong.server_tick: the joined session's tick
  Histogram round_trip_us;                  // Ping to Pong
  Histogram input_ack_us;  // input N sent to the first snapshot with own last_input_sequence >= N
  Histogram snapshot_interval_us;  // between consecutive snapshots (reset at each join)
};

class Link {
 public:
  explicit Link(boost::asio::io_context& io, LinkOptions options = {});
  ~Link();
  Link(const Link&) = delete;
  Link& operator=(const Link&) = delete;

  // ---- Asynchronous API: each call ends with exactly one call of `done` (posted, never
  // from inside the call), unless the Link is destroyed first.

  // Resolves `host` and connects (TCP_NODELAY), within connect_timeout.
  void AsyncConnect(const std::string& host, std::uint16_t port, Callback<void> done);
  // Sends Hello (protocol version 1) and waits for the Welcome, and with a resume token
  // also for the Joined that returns the aircraft.
  void AsyncHello(HelloRequest request, Callback<HelloResult> done);
  // Instructor: a new session. Its SessionInfo carries the join code.
  void AsyncCreateSession(const v1::CreateSession& request, Callback<v1::SessionInfo> done);
  // Joins (trainee: gets an aircraft; observer and instructor: watch). From then on
  // snapshots and events of the session arrive through the handlers below.
  void AsyncJoinSession(const v1::JoinSession& request, Callback<v1::Joined> done);
  void AsyncLeaveSession(std::uint32_t session_id, Callback<v1::CommandAck> done);
  // Instructor commands (start, pause, freeze, ...). A trainee gets PERMISSION_DENIED.
  void AsyncCommand(const v1::InstructorCommand& command, Callback<v1::CommandAck> done);
  void AsyncListSessions(Callback<v1::SessionList> done);
  // A session's gunnery scores (instructor, or a member of the session).
  void AsyncGetScores(std::uint32_t session_id, Callback<v1::Scores> done);
  // The round trip of one Ping (also recorded in Stats().round_trip_us).
  void AsyncPing(Callback<std::chrono::microseconds> done);

  // Queues one PilotInput with the next sequence number (1, 2, ...) and the send time.
  // Returns that sequence, or an error if the link is not open or its queue is full
  // (the link then fails: kOverflow). Errors the server reports about inputs arrive
  // through the error handler.
  Result<std::uint32_t> SendInput(const Input& input);
  // Queues a Ping whose Pong only feeds the round-trip figure.
  void SendPing();

  // Handlers for what the server pushes; each replaces the previous one. The snapshot
  // and event references are valid during the call only.
  void SetSnapshotHandler(std::function<void(const v1::Snapshot&)> handler);
  void SetEventHandler(std::function<void(const v1::EventBatch&)> handler);
  // A trainee's own aircraft exactly, after each snapshot (for prediction).
  void SetOwnStateHandler(std::function<void(const v1::OwnVehicleState&)> handler);
  // An ErrorReply that answers no pending request (e.g. about an input), or the end of
  // the connection for any reason other than Close(): lost, malformed data, a fatal
  // reply. Called at most once with fatal = true; the link is closed by then.
  void SetErrorHandler(std::function<void(const LinkError&)> handler);

  // ---- Synchronous API: runs the io_context (see the file comment) until the answer
  // arrives or the request's timeout passes.

  Result<void> Connect(const std::string& host, std::uint16_t port);
  Result<HelloResult> Hello(HelloRequest request);
  Result<v1::SessionInfo> CreateSession(const v1::CreateSession& request);
  Result<v1::Joined> JoinSession(const v1::JoinSession& request);
  Result<v1::CommandAck> LeaveSession(std::uint32_t session_id);
  Result<v1::CommandAck> Command(const v1::InstructorCommand& command);
  Result<v1::SessionList> ListSessions();
  Result<v1::Scores> GetScores(std::uint32_t session_id);
  Result<std::chrono::microseconds> Ping();
  // The next snapshot to arrive (a copy), within `timeout`. Fails if the link closes.
  Result<v1::Snapshot> WaitForSnapshot(std::chrono::milliseconds timeout);
  // Runs the io_context until `done()` returns true (checked after every handler) or
  // `timeout` passes. True if done. Returns early (false) if the io_context has no work
  // left, since nothing could then make `done()` true.
  bool RunUntil(const std::function<bool()>& done, std::chrono::milliseconds timeout);

  // ---- State

  // Closes the connection. Pending requests fail with kDisconnected ("closed by the
  // client"); the error handler is not called. Idempotent.
  void Close();
  bool IsOpen() const;
  std::string Peer() const;               // "host:port" as given to Connect
  const v1::Welcome* GetWelcome() const;  // null before the Welcome
  std::uint32_t JoinedSessionId() const;  // 0 if not in a session
  std::uint32_t OwnEntityId() const;      // the trainee's aircraft, else 0
  std::uint32_t SnapshotRateHz() const;   // of the joined session at join time, else 0
  // When the last Joined arrived (nullopt before any).
  std::optional<std::chrono::steady_clock::time_point> JoinedAt() const;
  const LinkStats& Stats() const;

 private:
  struct Core;
  template <class T, class Start>
  Result<T> Await(Start&& start, std::chrono::milliseconds bound);

  boost::asio::io_context& io_;
  std::shared_ptr<Core> core_;  // shared with the pending asynchronous operations
};

// The pilot's controls an input carries (the trigger aside).
control::PilotControls ControlsOf(const Input& input);

// The entity with `entity_id` in `snapshot`, or null.
const v1::EntityState* FindEntity(const v1::Snapshot& snapshot, std::uint32_t entity_id);

// The client clock sent in PilotInput.client_time_us and Ping.client_time_us:
// microseconds of the steady clock.
std::uint64_t ClientTimeUs();

}  // namespace sortie::link
