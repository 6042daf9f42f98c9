// The trim worker: one thread that computes trims (milliseconds each) away from the
// network thread and the simulation thread's 1 ms budget. Jobs run in the order posted;
// each produces the request the simulation thread then applies, which the worker hands
// to its `deliver` callback (the server's inbound queue). A session's creation or a
// reposition waits only for its own trims and those posted before it; a join never
// waits for a trim at all (it uses the session's spawn trims).
//
// Threads: Post from any thread; `deliver` is called on the worker thread. Destroying
// the worker stops it after the job in progress; jobs not yet started are dropped.
#pragma once

#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>

#include "server/net/inbound.h"

namespace sortie::server {

class TrimWorker {
 public:
  using Job = std::function<Inbound()>;
  explicit TrimWorker(std::function<void(Inbound)> deliver);
  ~TrimWorker();
  TrimWorker(const TrimWorker&) = delete;
  TrimWorker& operator=(const TrimWorker&) = delete;

  void Post(Job job);
  // Jobs posted and not finished (for the server's figures and tests).
  std::size_t Pending() const;

 private:
  void Run();

  std::function<void(Inbound)> deliver_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<Job> jobs_;     // guarded by mutex_
  std::size_t running_ = 0;  // guarded by mutex_
  bool stopping_ = false;    // guarded by mutex_
  std::thread thread_;
};

}  // namespace sortie::server
