#pragma once
// The session log's writer: one thread that owns the server's writes to the log and commits them
// in groups (group commit). Rooms queue their writes (a session's start, a step, its end) from
// any thread; the writer takes everything queued, writes it in one SessionLog::Batch, commits
// once (one fsync for all of it) and only then calls each write's `done`. Writes queued while a
// commit is under way go into the next one, so the more rooms step at once, the more steps share
// a commit: the disk's fsyncs a second no longer bound the steps a second.
//
// The room's guarantee stays: a room broadcasts a step only from its write's `done`, that is,
// once the step is committed, so every step anyone was shown is in the log.
//
// Writes are done in the order they were queued, so one room's start, steps and end reach the log
// in order. `done` runs on the writer's thread: it should only post the room's next move to the
// room's strand.

#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "cdp/session/session_log.hpp"

namespace cdp::server {

class LogWriter {
 public:
  // One write: what it does in the batch (it may throw: that write fails, the others stand),
  // and what to do once the batch is committed, with "" or the reason the write failed (its own
  // error, or the commit's, which fails every write of the batch).
  using Write = std::function<void(session::SessionLog::Batch&)>;
  using Done = std::function<void(const std::string& error)>;

  // Starts the writer's thread. At most `max_batch` writes go into one commit.
  explicit LogWriter(std::shared_ptr<session::SessionLog> log, std::size_t max_batch = 4096);
  // stop().
  ~LogWriter();
  LogWriter(const LogWriter&) = delete;
  LogWriter& operator=(const LogWriter&) = delete;

  // Any thread. After stop(), the write is done at once on the calling thread, in a batch of its
  // own (at shutdown, the rooms' last ends are still logged).
  void submit(Write write, Done done = {});
  // Writes what is queued, then stops the thread; safe to call twice.
  void stop();

  // {"commits", "writes", "writes_per_commit", "max_batch", "commit_p50_ms", "commit_max_ms"} since
  // the start: for GET /api/stats.
  nlohmann::json stats() const;

 private:
  struct Job {
    Write write;
    Done done;
  };
  void run();
  void write_batch(std::vector<Job>& jobs);
  void record_commit(std::size_t writes, double ms);

  std::shared_ptr<session::SessionLog> log_;
  const std::size_t max_batch_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::vector<Job> queue_;
  bool stopping_ = false;
  bool stopped_ = false;
  std::thread thread_;

  // Commit figures, under mutex_.
  std::int64_t commits_ = 0;
  std::int64_t writes_ = 0;
  std::size_t largest_batch_ = 0;
  std::vector<double> commit_ms_;  // the latest 4096, a ring
  std::size_t next_commit_ = 0;
};

}  // namespace cdp::server
