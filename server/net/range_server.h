// The range server's network side and its threads: a listener on the network thread
// (the io_context's only thread), the simulation thread running the fixed 1 ms loop
// over a Simulation, and the link to the recorder through a SessionLog. Requests
// travel network -> simulation through a queue whose lock is held only to swap a
// vector; what the simulation publishes travels back as one posted batch per tick.
//
// Construct, Listen(), Start(), then run the io_context on one thread; Stop() ends every
// session, flushes, tells the clients and closes. Any thread may call Stop().
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <unordered_map>
#include <vector>

#include "server/net/asio.h"
#include "server/net/connection.h"
#include "server/net/simulation.h"
#include "server/net/tick_stats.h"
#include "server/net/trim_worker.h"
#include "shared/environment/terrain.h"
#include "shared/environment/wind.h"

namespace sortie::server {

struct RangeServerOptions {
  std::string listen_address = "127.0.0.1";
  std::uint16_t port = 47800;  // 0: any free port (tests)
  std::string instructor_token;
  ConnectionLimits limits;
  std::size_t max_connections = 512;
  std::chrono::milliseconds heartbeat_timeout{10'000};
  std::chrono::milliseconds reconnect_grace{30'000};
  int max_catchup_ticks = 5;  // a late loop runs up to this many ticks back to back, then skips
  // Run the simulation thread at real-time priority (SCHED_FIFO) when the system allows
  // it, so a busy machine wakes it on time; without the privilege it runs as usual.
  bool realtime_priority = true;
  geodesy::Geodetic default_origin{22.99, 120.21, 10.0};
  // The weather of a session created without one (validated).
  environment::WeatherConfig default_weather;
  std::string server_version = "sortie 0.1.0";
};

class RangeServer : public Connection::Handler {
 public:
  // `assets`, `range_terrain` and `log` must outlive the server. `range_terrain` is the
  // ground at the range's origin (options.default_origin): sessions created there fly
  // over it; a session created at another origin gets flat ground of its own.
  // `first_session_id` is above every session id already stored.
  RangeServer(boost::asio::io_context& io, RangeServerOptions options, const range::RangeAssets& assets,
              const environment::Terrain& range_terrain, SessionLog& log, std::uint32_t first_session_id);
  ~RangeServer() override;

  std::expected<void, Error> Listen();
  std::uint16_t Port() const { return port_; }
  void Start();  // the simulation thread and the heartbeat sweep
  // Ends the sessions, waits for the simulation thread, tells and closes the clients.
  // Blocks until the network thread has sent the last batch (or 2 s). Idempotent.
  void Stop();

  // Tells the simulation (and so the instructors) that the recorder failed. Any thread.
  void NotifyRecorderFailure(const std::string& message);

  TickStats TickStatsCopy() const;
  SimulationStats SimulationStatsCopy() const;
  std::size_t ConnectionCount() const { return connection_count_.load(); }

 private:
  void Accept();
  void SweepHeartbeats();
  void OnFrame(Connection& connection, std::string_view payload) override;
  void OnClosed(Connection& connection, const std::string& reason) override;
  void OnHello(Connection& connection, const v1::ClientMessage& message);
  void Forward(Connection& connection, std::uint32_t request_id, decltype(Inbound::body) body);
  void ReplyNow(Connection& connection, std::uint32_t request_id, v1::ServerMessage message);
  void ReplyError(Connection& connection, std::uint32_t request_id, v1::ErrorCode code, const std::string& message);
  void Apply(Outbound outbound);
  void SimulationLoop();
  // Any thread: a request for the simulation thread's next tick.
  void Deliver(Inbound request);
  // A session's weather when its creation gives none: the range's default, a new seed.
  std::expected<range::SessionWeather, Error> DefaultWeather() const;
  // The ground a new session at `origin` flies over.
  range::SessionTerrain TerrainFor(const geodesy::Geodetic& origin) const;

  boost::asio::io_context& io_;
  RangeServerOptions options_;
  const range::RangeAssets& assets_;
  const environment::Terrain& range_terrain_;
  boost::asio::ip::tcp::acceptor acceptor_;
  boost::asio::steady_timer heartbeat_timer_;
  std::uint16_t port_ = 0;

  // Network thread only.
  ConnectionId next_connection_id_ = 1;
  std::unordered_map<ConnectionId, std::shared_ptr<Connection>> connections_;
  std::unordered_map<std::uint32_t, std::set<ConnectionId>> members_;  // session -> connections
  std::shared_ptr<const std::vector<v1::SessionSummary>> summaries_;
  std::atomic<std::size_t> connection_count_{0};

  // Network -> simulation.
  std::mutex inbound_mutex_;
  std::vector<Inbound> inbound_;

  // Trims (network and simulation threads post to it). Made before the simulation, which
  // holds it; stopped first in the destructor, since its jobs read the sessions.
  std::unique_ptr<TrimWorker> trims_;
  // Simulation thread only (and the stats copies under stats_mutex_).
  Simulation simulation_;
  std::thread simulation_thread_;
  std::atomic<bool> stopping_{false};
  std::atomic<bool> simulation_done_{false};
  mutable std::mutex stats_mutex_;
  TickStats tick_stats_;
  SimulationStats simulation_stats_;
};

}  // namespace sortie::server
