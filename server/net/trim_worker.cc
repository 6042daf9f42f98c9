#include "server/net/trim_worker.h"

#include <exception>

#include <spdlog/spdlog.h>

namespace sortie::server {

TrimWorker::TrimWorker(std::function<void(Inbound)> deliver) : deliver_(std::move(deliver)) {
  thread_ = std::thread([this] { Run(); });
}

TrimWorker::~TrimWorker() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
    jobs_.clear();
  }
  wake_.notify_all();
  thread_.join();
}

void TrimWorker::Post(Job job) {
  {
    std::lock_guard lock(mutex_);
    jobs_.push_back(std::move(job));
  }
  wake_.notify_one();
}

std::size_t TrimWorker::Pending() const {
  std::lock_guard lock(mutex_);
  return jobs_.size() + running_;
}

void TrimWorker::Run() {
  for (;;) {
    Job job;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [this] { return stopping_ || !jobs_.empty(); });
      if (stopping_) return;
      job = std::move(jobs_.front());
      jobs_.pop_front();
      ++running_;
    }
    // The thread's one catch-all: a trim that throws (it should not: trims report
    // failures as errors) is logged and dropped, and the worker carries on.
    try {
      deliver_(job());
    } catch (const std::exception& e) {
      spdlog::error("trim worker: a job failed: {}", e.what());
    }
    std::lock_guard lock(mutex_);
    --running_;
  }
}

}  // namespace sortie::server
