#include "log_writer.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>

namespace cdp::server {

namespace {
constexpr std::size_t kCommitSamples = 4096;
}

LogWriter::LogWriter(std::shared_ptr<session::SessionLog> log, std::size_t max_batch)
    : log_(std::move(log)), max_batch_(std::max<std::size_t>(1, max_batch)) {
  thread_ = std::thread([this] { run(); });
}

LogWriter::~LogWriter() { stop(); }

void LogWriter::submit(Write write, Done done) {
  {
    std::lock_guard lock(mutex_);
    if (!stopped_) {
      queue_.push_back(Job{std::move(write), std::move(done)});
      if (queue_.size() == 1) wake_.notify_one();
      return;
    }
  }
  std::vector<Job> one;
  one.push_back(Job{std::move(write), std::move(done)});
  write_batch(one);
}

void LogWriter::stop() {
  {
    std::lock_guard lock(mutex_);
    if (stopping_) return;
    stopping_ = true;
  }
  wake_.notify_one();
  if (thread_.joinable()) thread_.join();
}

void LogWriter::run() {
  std::vector<Job> jobs;
  for (;;) {
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [this] { return !queue_.empty() || stopping_; });
      if (queue_.empty()) {  // stopping, and everything is written
        stopped_ = true;
        return;
      }
      const std::size_t n = std::min(queue_.size(), max_batch_);
      jobs.assign(std::make_move_iterator(queue_.begin()),
                  std::make_move_iterator(queue_.begin() + static_cast<std::ptrdiff_t>(n)));
      queue_.erase(queue_.begin(), queue_.begin() + static_cast<std::ptrdiff_t>(n));
    }
    write_batch(jobs);
    jobs.clear();
  }
}

// The batch's writes, then one commit; each `done` hears its write's error, or the commit's.
void LogWriter::write_batch(std::vector<Job>& jobs) {
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::string> errors(jobs.size());
  try {
    session::SessionLog::Batch batch(*log_);
    for (std::size_t i = 0; i < jobs.size(); ++i) {
      try {
        jobs[i].write(batch);
      } catch (const std::exception& e) {
        errors[i] = e.what();
      }
    }
    batch.commit();
  } catch (const std::exception& e) {
    spdlog::error("session log: a batch of {} writes failed: {}", jobs.size(), e.what());
    for (auto& error : errors) {
      if (error.empty()) error = e.what();
    }
  }
  record_commit(
      jobs.size(),
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    if (jobs[i].done) jobs[i].done(errors[i]);
  }
}

void LogWriter::record_commit(std::size_t writes, double ms) {
  std::lock_guard lock(mutex_);
  ++commits_;
  writes_ += static_cast<std::int64_t>(writes);
  largest_batch_ = std::max(largest_batch_, writes);
  if (commit_ms_.size() < kCommitSamples) {
    commit_ms_.push_back(ms);
  } else {
    commit_ms_[next_commit_] = ms;
    next_commit_ = (next_commit_ + 1) % kCommitSamples;
  }
}

nlohmann::json LogWriter::stats() const {
  std::lock_guard lock(mutex_);
  std::vector<double> ms = commit_ms_;
  std::sort(ms.begin(), ms.end());
  nlohmann::json j;
  j["commits"] = commits_;
  j["writes"] = writes_;
  j["writes_per_commit"] =
      commits_ > 0 ? static_cast<double>(writes_) / static_cast<double>(commits_) : 0.0;
  j["max_batch"] = largest_batch_;
  j["commit_p50_ms"] = ms.empty() ? 0.0 : ms[ms.size() / 2];
  j["commit_max_ms"] = ms.empty() ? 0.0 : ms.back();
  j["queued"] = queue_.size();
  return j;
}

}  // namespace cdp::server
