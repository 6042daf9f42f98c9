#include "db/recorder.h"

#include <cassert>
#include <exception>
#include <iterator>
#include <span>
#include <utility>

namespace sortie::db {
namespace {

// Appends `from` to `to`, stealing its buffer when `to` is empty (the usual case: the
// other side took everything since the last time).
template <typename T>
void MoveAppend(std::vector<T>& to, std::vector<T>& from) {
  if (to.empty()) {
    to.swap(from);
  } else {
    to.insert(to.end(), std::make_move_iterator(from.begin()), std::make_move_iterator(from.end()));
  }
  from.clear();
}

}  // namespace

Recorder::Recorder(SessionStore store, RecorderOptions options)
    : store_(std::move(store)), options_(std::move(options)) {
  // A zero interval would spin the thread.
  assert(options_.commit_interval.count() > 0);
  thread_ = std::thread(&Recorder::Run, this);
}

Recorder::~Recorder() {
  Flush();
  {
    detail::MutexLock lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

void Recorder::Submit(std::vector<SampleRecord> samples, std::vector<EventRecord> events) {
  // The vectors' old buffers are freed when the parameters die, after the lock is gone.
  detail::MutexLock lock(mutex_);
  if (thread_failed_) {
    // Nobody will write them; count the loss instead of growing without bound. Events
    // are kept (and shown as pending), as they are never dropped.
    status_.samples_dropped += samples.size();
    samples.clear();
  }
  MoveAppend(pending_samples_, samples);
  MoveAppend(pending_events_, events);
}

void Recorder::SubmitTask(Task task) {
  detail::MutexLock lock(mutex_);
  pending_tasks_.push_back(std::move(task));
}

void Recorder::Flush() {
  detail::MutexLock lock(mutex_);
  if (thread_failed_) return;
  const std::uint64_t ticket = ++flush_requested_;
  wake_.notify_one();
  while (flush_done_ < ticket && !thread_failed_) flushed_.wait(mutex_);
}

RecorderStatus Recorder::Status() const {
  detail::MutexLock lock(mutex_);
  RecorderStatus status = status_;
  status.samples_pending += pending_samples_.size();
  status.events_pending += pending_events_.size();
  status.tasks_pending += pending_tasks_.size();
  return status;
}

void Recorder::FailStoreWritesAfterForTest(int n) { store_.FailWritesAfterForTest(n); }
void Recorder::ClearStoreWriteFailuresForTest() { store_.ClearWriteFailuresForTest(); }

void Recorder::Run() {
  try {
    bool stopping = false;
    while (!stopping) {
      // Sleep until the interval is up or someone asks, then take the pending buffers:
      // two swaps, so Submit never waits for more than that.
      std::uint64_t serving = 0;
      std::vector<SampleRecord> new_samples;
      std::vector<EventRecord> new_events;
      std::vector<Task> new_tasks;
      {
        detail::MutexLock lock(mutex_);
        const auto deadline = std::chrono::steady_clock::now() + options_.commit_interval;
        while (!stop_ && flush_requested_ == flush_done_) {
          if (wake_.wait_until(mutex_, deadline) == std::cv_status::timeout) break;
        }
        serving = flush_requested_;
        stopping = stop_;
        new_samples.swap(pending_samples_);
        new_events.swap(pending_events_);
        new_tasks.swap(pending_tasks_);
      }
      for (Task& task : new_tasks) held_tasks_.push_back({std::move(task), 0});
      // Appending to what an earlier failure kept may copy a large buffer: done here,
      // outside the lock, so Submit does not wait for it.
      MoveAppend(held_events_, new_events);
      if (held_samples_begin_ == held_samples_.size()) {
        held_samples_.clear();
        held_samples_begin_ = 0;
      }
      MoveAppend(held_samples_, new_samples);

      const std::string error = CommitHeld();
      // Before Flush returns, so a caller of Flush sees the callback's effects.
      if (!error.empty() && options_.on_error) options_.on_error(error);
      {
        detail::MutexLock lock(mutex_);
        flush_done_ = serving;
      }
      flushed_.notify_all();
    }
  } catch (const std::exception& e) {
    StopAfterFailure(std::string("recorder thread stopped: ") + e.what());
  } catch (...) {
    StopAfterFailure("recorder thread stopped: unknown exception");
  }
}

void Recorder::StopAfterFailure(const std::string& message) {
  {
    detail::MutexLock lock(mutex_);
    thread_failed_ = true;
    status_.last_error = message;
  }
  flushed_.notify_all();
  // The thread's last word: report once, and never let the callback end the process.
  try {
    if (options_.on_error) options_.on_error(message);
  } catch (...) {
  }
}

std::string Recorder::CommitHeld() {
  const std::size_t held_samples = held_samples_.size() - held_samples_begin_;
  if (held_tasks_.empty() && held_events_.empty() && held_samples == 0) return {};

  // Tasks first, in order; a failing one holds back everything after it (what follows
  // may need it: a sample needs its session row), until it is dropped.
  std::string error;
  std::size_t tasks_done = 0, tasks_dropped = 0;
  std::size_t next_task = 0;
  for (; next_task < held_tasks_.size(); ++next_task) {
    HeldTask& held = held_tasks_[next_task];
    const auto done = held.task(store_);
    if (done) {
      ++tasks_done;
      continue;
    }
    if (++held.failures < kMaxTaskAttempts) {
      error = done.error().message;
      break;
    }
    ++tasks_dropped;
    error = done.error().message + " (dropped after " + std::to_string(kMaxTaskAttempts) + " attempts)";
  }
  held_tasks_.erase(held_tasks_.begin(), held_tasks_.begin() + static_cast<std::ptrdiff_t>(next_task));
  const bool blocked = !held_tasks_.empty();

  // Events next, each kind in its own transaction (see RecorderStatus).
  std::size_t events_written = 0;
  std::size_t samples_written = 0;
  if (!blocked && !held_events_.empty()) {
    if (auto written = store_.AppendEvents(held_events_); written) {
      events_written = held_events_.size();
      held_events_.clear();
    } else {
      error = written.error().message;
    }
  }
  if (!blocked && held_samples > 0) {
    const auto batch = std::span<const SampleRecord>(held_samples_).subspan(held_samples_begin_);
    if (auto written = store_.AppendSamples(batch); written) {
      samples_written = held_samples;
      held_samples_.clear();
      held_samples_begin_ = 0;
    } else if (error.empty()) {
      error = written.error().message;
    }
  }

  // While failing, keep at most max_pending samples, dropping the oldest: advance the
  // start, and erase the dropped prefix only once it is half the buffer.
  std::size_t dropped = 0;
  if (!error.empty()) {
    const std::size_t kept = held_samples_.size() - held_samples_begin_;
    if (kept > options_.max_pending) {
      dropped = kept - options_.max_pending;
      held_samples_begin_ += dropped;
    }
    if (held_samples_begin_ > held_samples_.size() / 2) {
      held_samples_.erase(held_samples_.begin(),
                          held_samples_.begin() + static_cast<std::ptrdiff_t>(held_samples_begin_));
      held_samples_begin_ = 0;
    }
  }

  detail::MutexLock lock(mutex_);
  status_.events_written += events_written;
  status_.samples_written += samples_written;
  status_.samples_dropped += dropped;
  status_.tasks_done += tasks_done;
  status_.tasks_dropped += tasks_dropped;
  status_.tasks_pending = held_tasks_.size();
  status_.samples_pending = held_samples_.size() - held_samples_begin_;
  status_.events_pending = held_events_.size();
  if (error.empty()) {
    ++status_.commits;
    status_.last_error.clear();
  } else {
    ++status_.failed_commits;
    status_.last_error = error;
  }
  return error;
}

}  // namespace sortie::db
