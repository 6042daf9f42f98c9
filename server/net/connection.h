// One client's TCP connection: reads length-delimited frames and hands each to the
// server; writes what the server queues, one write in flight at a time. Reliable
// frames (replies, events) are queued in order and never dropped; a snapshot waits in
// a single slot, where a newer one replaces it if it has not gone out yet, so a slow
// client never slows anyone and always gets the newest state. A client whose reliable
// queue passes its limit is disconnected with QUEUE_OVERFLOW.
//
// Threads: every method runs on the network thread (the io_context's only thread).
// Lifetime: shared_ptr, kept alive by its pending asynchronous operations and the
// server's connection table.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <deque>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "server/net/asio.h"
#include "server/net/outbound.h"
#include "shared/wire/framing.h"
#include "sortie/v1/sortie.pb.h"

namespace sortie::server {

struct ConnectionLimits {
  std::size_t max_frame_bytes = wire::kDefaultMaxFrameBytes;
  std::size_t max_queued_bytes = 4 * 1024 * 1024;  // reliable frames waiting to be sent
};

struct ConnectionStats {
  std::uint64_t bytes_received = 0;
  std::uint64_t bytes_sent = 0;
  std::uint64_t frames_received = 0;
  std::uint64_t snapshots_sent = 0;
  std::uint64_t snapshots_replaced = 0;  // superseded before they could be sent
  std::uint64_t own_states_sent = 0;
  std::uint64_t own_states_replaced = 0;
};

class Connection : public std::enable_shared_from_this<Connection> {
 public:
  class Handler {
   public:
    virtual ~Handler() = default;
    virtual void OnFrame(Connection& connection, std::string_view payload) = 0;
    // Once, when the connection has closed for any reason.
    virtual void OnClosed(Connection& connection, const std::string& reason) = 0;
  };

  Connection(ConnectionId id, boost::asio::ip::tcp::socket socket, Handler& handler, ConnectionLimits limits);

  void Start();
  void SendReliable(Frame frame);
  void SendSnapshot(Frame frame);
  // The trainee's own vehicle state (OwnVehicleState): like a snapshot, a newer one
  // replaces one not yet sent; it goes out right after the snapshot it belongs to.
  void SendOwnState(Frame frame);
  // Sends an ErrorReply marked fatal (echoing `request_id`), then closes.
  void Fail(v1::ErrorCode code, const std::string& message, std::uint32_t request_id = 0);
  // Sends what is queued (within a second), then closes.
  void CloseAfterFlush(const std::string& reason);
  void Close(const std::string& reason);

  ConnectionId Id() const { return id_; }
  const std::string& Peer() const { return peer_; }
  bool Open() const { return !closed_; }
  std::chrono::steady_clock::time_point LastReceive() const { return last_receive_; }
  const ConnectionStats& Stats() const { return stats_; }

  // What the server knows about the client (network thread only).
  bool authenticated = false;
  v1::Role role = v1::ROLE_UNSPECIFIED;
  std::string client_name;
  std::uint32_t session = 0;
  std::uint32_t entity = 0;

 private:
  void ReadMore();
  void WriteMore();

  ConnectionId id_;
  boost::asio::ip::tcp::socket socket_;
  Handler& handler_;
  ConnectionLimits limits_;
  std::string peer_;
  wire::FrameReader reader_;
  std::array<char, 16 * 1024> read_buffer_{};
  std::deque<Frame> reliable_;
  std::size_t reliable_bytes_ = 0;
  Frame snapshot_;
  Frame own_state_;
  std::vector<Frame> in_flight_;  // what the current write sends (kept alive until it completes)
  bool writing_ = false;
  bool close_after_flush_ = false;
  bool closed_ = false;
  std::string close_reason_;
  std::chrono::steady_clock::time_point last_receive_;
  boost::asio::steady_timer flush_deadline_;
  ConnectionStats stats_;
};

}  // namespace sortie::server
