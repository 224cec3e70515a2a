// The session log's writer (log_writer.hpp): every write queued is written, in the order queued,
// and its `done` hears of it only once it is committed; writes queued together share commits; a
// refused write fails alone; stop() writes what is queued; after it a write is done at once.

#include "log_writer.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <future>
#include <thread>

#include "test_server.hpp"

namespace cdp::server::test {
namespace {

using session::SessionInfo;
using session::SessionLog;
using session::StepRecord;

SessionInfo info(const std::string& room) {
  SessionInfo i;
  i.room = room;
  i.map = "small-dense-room";
  i.method = "cdp";
  i.hider_kind = "simulated";
  i.seed = 7;
  i.config_json = "{}";
  i.started_at = "2026-01-01T00:00:00.000Z";
  return i;
}

StepRecord step(int n) {
  StepRecord r;
  r.step = n;
  r.hider_action = "N";
  r.seeker_action = "S";
  r.belief = {0.5, 0.5};
  r.seeker_mode = "plan";
  return r;
}

class LogWriterTest : public ::testing::Test {
 protected:
  TempDir dir_;
  std::filesystem::path file_ = dir_.path() / "log.db";
  std::shared_ptr<SessionLog> log_ = std::make_shared<SessionLog>(file_);
};

// Each room's writes from its own thread, each step queued when the previous one is done, as a
// room does: every step is in the log, and each was readable by another connection when its
// `done` ran; the rooms' steps shared commits.
TEST_F(LogWriterTest, RoomsStepsAreAllCommittedBeforeTheyAreDoneAndShareCommits) {
  constexpr int kRooms = 16;
  constexpr int kSteps = 40;
  std::vector<std::int64_t> ids;
  for (int r = 0; r < kRooms; ++r)
    ids.push_back(log_->begin_session(info("R" + std::to_string(r))));
  LogWriter writer(log_);
  std::atomic<int> unseen{0};
  std::vector<std::thread> rooms;
  for (int r = 0; r < kRooms; ++r) {
    rooms.emplace_back([&, id = ids[static_cast<std::size_t>(r)]] {
      const SessionLog reader(file_);
      for (int n = 1; n <= kSteps; ++n) {
        std::promise<std::string> committed;
        writer.submit([id, n](SessionLog::Batch& b) { b.append_step(id, step(n)); },
                      [&](const std::string& error) { committed.set_value(error); });
        EXPECT_EQ(committed.get_future().get(), "");
        if (reader.steps(id).size() != static_cast<std::size_t>(n)) ++unseen;
      }
    });
  }
  for (auto& t : rooms) t.join();
  EXPECT_EQ(unseen.load(), 0);
  for (const auto id : ids) EXPECT_EQ(log_->steps(id).size(), static_cast<std::size_t>(kSteps));
  const auto stats = writer.stats();
  EXPECT_EQ(stats.at("writes"), kRooms * kSteps);
  // Sixteen rooms waiting on each other's fsyncs: far fewer commits than steps.
  EXPECT_LT(stats.at("commits").get<int>(), kRooms * kSteps);
  EXPECT_GT(stats.at("max_batch").get<int>(), 1);
}

// One room's writes go in the order queued, whatever the batches: its start, steps and end.
TEST_F(LogWriterTest, OneRoomsWritesKeepTheirOrder) {
  LogWriter writer(log_);
  auto id = std::make_shared<std::int64_t>(-1);
  writer.submit([id](SessionLog::Batch& b) { *id = b.begin_session(info("ORDER")); });
  for (int n = 1; n <= 50; ++n)
    writer.submit([id, n](SessionLog::Batch& b) { b.append_step(*id, step(n)); });
  writer.submit([id](SessionLog::Batch& b) {
    b.end_session(*id, "escaped", 50, "2026-01-01T00:00:10.000Z");
  });
  writer.stop();
  const auto sessions = log_->sessions();
  ASSERT_EQ(sessions.size(), 1u);
  EXPECT_EQ(sessions[0].outcome, "escaped");
  EXPECT_EQ(log_->steps(sessions[0].id).size(), 50u);
}

// A write the log refuses fails alone: its `done` has the reason; the others in its batch stand.
TEST_F(LogWriterTest, ARefusedWriteFailsAloneWithItsReason) {
  const auto id = log_->begin_session(info("DUP"));
  log_->append_step(id, step(1));
  std::vector<std::string> errors(3, "not called");
  {
    LogWriter writer(log_, 64);
    // Held up by a write that waits, so that the three below share the next batch.
    std::promise<void> go;
    auto gate = go.get_future().share();
    writer.submit([gate](SessionLog::Batch&) { gate.wait(); });
    writer.submit([id](SessionLog::Batch& b) { b.append_step(id, step(2)); },
                  [&](const std::string& e) { errors[0] = e; });
    writer.submit([id](SessionLog::Batch& b) { b.append_step(id, step(1)); },
                  [&](const std::string& e) { errors[1] = e; });
    writer.submit([id](SessionLog::Batch& b) { b.append_step(id, step(3)); },
                  [&](const std::string& e) { errors[2] = e; });
    go.set_value();
  }  // the writer stops, having written everything queued
  EXPECT_EQ(errors[0], "");
  EXPECT_NE(errors[1].find("already in the log"), std::string::npos) << errors[1];
  EXPECT_EQ(errors[2], "");
  EXPECT_EQ(log_->steps(id).size(), 3u);
}

// After stop(), at shutdown, a room's end is still written, at once on the caller's thread.
TEST_F(LogWriterTest, AfterStopAWriteIsDoneAtOnce) {
  const auto id = log_->begin_session(info("LATE"));
  LogWriter writer(log_);
  writer.stop();
  std::string error = "not called";
  writer.submit(
      [id](SessionLog::Batch& b) { b.end_session(id, "abandoned", 0, "2026-01-01T00:00:10.000Z"); },
      [&](const std::string& e) { error = e; });
  EXPECT_EQ(error, "");
  EXPECT_EQ(log_->sessions()[0].outcome, "abandoned");
}

}  // namespace
}  // namespace cdp::server::test
