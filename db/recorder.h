// The recorder: a thread that writes a running server's samples and events to the
// session store in batched transactions, so the simulation thread never waits on the
// disk. The sim thread hands over batches with Submit (a mutex held only to swap a
// vector); the recorder commits what it has at least every `commit_interval`
// (default 100 ms), so a killed server loses at most that much.
//
// When the store fails (locked, read-only, full, I/O error), nothing stops: the
// recorder keeps the unwritten records (up to `max_pending` samples, then it drops the
// oldest and counts them), retries at the next commit, and reports every failure
// through Status() and the error callback, which the server turns into an event for
// the instructors. Never silently.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <expected>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "db/detail/mutex.h"
#include "db/records.h"
#include "db/store.h"
#include "shared/common/error.h"

namespace sortie::db {

struct RecorderOptions {
  std::chrono::milliseconds commit_interval{100};
  std::size_t max_pending = 2'000'000;  // samples kept in memory while the store fails
  // Called on the recorder thread after a failed commit, with the store's message.
  std::function<void(const std::string& message)> on_error;
};

// A commit is one attempt to write everything pending: the events in one transaction,
// then the samples in another (events first, so a sample batch the disk cannot take
// does not hold back the few, never-dropped events).
struct RecorderStatus {
  std::uint64_t samples_written = 0;
  std::uint64_t events_written = 0;
  std::uint64_t commits = 0;          // attempts that wrote everything they had
  std::uint64_t failed_commits = 0;   // attempts where either transaction failed
  std::uint64_t samples_dropped = 0;  // beyond max_pending while failing
  std::size_t samples_pending = 0;    // submitted or kept after a failure, not yet written
  std::size_t events_pending = 0;
  std::uint64_t tasks_done = 0;
  std::uint64_t tasks_dropped = 0;    // failed kMaxTaskAttempts times in a row
  std::size_t tasks_pending = 0;
  std::string last_error;             // empty once a commit succeeds again
};

class Recorder {
 public:
  // Takes ownership of the store (the recorder's own connection) and starts the thread.
  // Pre: `store` is open; options.commit_interval > 0.
  Recorder(SessionStore store, RecorderOptions options);
  // Flush(), then stop: one more attempt for whatever still fails, then what is left is
  // lost (and was reported through on_error).
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  // Any thread; never blocks on I/O.
  void Submit(std::vector<SampleRecord> samples, std::vector<EventRecord> events);

  // A write the store must do in order with everything else (a session row, a state
  // change, a participant): tasks run on the recorder thread, in submission order,
  // before the events and samples of the same commit, so a sample never reaches the
  // store before its session. A failing task is retried at the next commit, holding
  // back the tasks, events and samples after it; after kMaxTaskAttempts failures in a
  // row it is dropped and counted (tasks_dropped), and reported through on_error. Any
  // thread; never blocks on I/O.
  using Task = std::function<std::expected<void, Error>(SessionStore&)>;
  static constexpr int kMaxTaskAttempts = 50;  // 5 s at the default interval
  void SubmitTask(Task task);
  // Blocks until everything submitted before the call is committed or has failed once:
  // it wakes the recorder for one commit of all it holds (including records kept from
  // earlier failures) and waits for that commit to finish, on_error included. Not from
  // inside on_error (that runs on the recorder thread, which Flush waits for).
  void Flush();
  RecorderStatus Status() const;

  // Forward to the store's write-failure hook (SessionStore::FailWritesAfterForTest),
  // which is safe to flip while the recorder thread writes.
  void FailStoreWritesAfterForTest(int n);
  void ClearStoreWriteFailuresForTest();

 private:
  void Run();
  // One commit of what the recorder thread holds; the message of the first failure, or
  // empty. Recorder thread only.
  std::string CommitHeld();
  // Run's catch-all: marks the thread dead (Flush stops waiting, Submit drops samples)
  // and reports `message` once.
  void StopAfterFailure(const std::string& message);

  SessionStore store_;  // used by the recorder thread only (but for the ForTest hooks)
  const RecorderOptions options_;

  // What the recorder thread holds between commits, oldest first: taken from the pending
  // buffers, kept after a failure. Samples before held_samples_begin_ are dropped ones
  // not yet erased (erasing lazily keeps the cap O(1) per dropped sample).
  struct HeldTask {
    Task task;
    int failures = 0;
  };
  std::vector<HeldTask> held_tasks_;
  std::vector<EventRecord> held_events_;
  std::vector<SampleRecord> held_samples_;
  std::size_t held_samples_begin_ = 0;

  mutable detail::Mutex mutex_;
  std::condition_variable_any wake_;     // Submit's buffers, Flush, stop -> recorder thread
  std::condition_variable_any flushed_;  // recorder thread -> Flush
  std::vector<SampleRecord> pending_samples_ SORTIE_GUARDED_BY(mutex_);
  std::vector<EventRecord> pending_events_ SORTIE_GUARDED_BY(mutex_);
  std::vector<Task> pending_tasks_ SORTIE_GUARDED_BY(mutex_);
  std::uint64_t flush_requested_ SORTIE_GUARDED_BY(mutex_) = 0;  // tickets handed out by Flush
  std::uint64_t flush_done_ SORTIE_GUARDED_BY(mutex_) = 0;       // tickets whose commit finished
  bool stop_ SORTIE_GUARDED_BY(mutex_) = false;
  bool thread_failed_ SORTIE_GUARDED_BY(mutex_) = false;  // Run's catch-all fired
  RecorderStatus status_ SORTIE_GUARDED_BY(mutex_);       // samples_pending: held part only

  std::thread thread_;  // last: starts once everything above exists
};

}  // namespace sortie::db
