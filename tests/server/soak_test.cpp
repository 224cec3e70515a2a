// A soak: many rooms played at once over loopback while hiders drop their connections and resume
// them, a flooder reconnects as fast as it is closed, and a spectator never reads. Afterwards the
// session log passes PRAGMA integrity_check and holds every step any client was sent, each game
// ended as caught or escaped (no resume was lost), and the server still answers.
//
// Bounded for the test suite (a few seconds of play); CDP_SOAK_SECONDS and CDP_SOAK_ROOMS make it
// longer and wider (scripts/soak).

#include <sqlite3.h>

#include <atomic>
#include <cstdlib>
#include <mutex>
#include <random>
#include <set>
#include <thread>

#include "cdp/session/session_log.hpp"
#include "test_server.hpp"

namespace cdp::server::test {
namespace {

int env_int(const char* name, int fallback) {
  const char* v = std::getenv(name);
  return v && *v ? std::atoi(v) : fallback;
}

// The steps each room's clients were sent, by room code.
class SeenSteps {
 public:
  void add(const std::string& room, int step) {
    std::lock_guard lock(mutex_);
    steps_[room].insert(step);
  }
  std::map<std::string, std::set<int>> all() const {
    std::lock_guard lock(mutex_);
    return steps_;
  }

 private:
  mutable std::mutex mutex_;
  std::map<std::string, std::set<int>> steps_;
};

struct HiderResult {
  std::string outcome;  // "" when the game did not end for this hider
  int resumes = 0;
  std::string error;
};

const char* const kActions[] = {"stay", "E", "NE", "N", "NW", "W", "SW", "S", "SE"};

// A person hider: a random action at every state, and now and then the connection dropped and,
// after a pause, resumed with the welcome's token.
HiderResult play_hider(unsigned short port, const std::string& room, std::uint64_t seed,
                       double drop_chance, SeenSteps& seen) {
  HiderResult result;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0, 1);
  int last_step = -1;
  try {
    auto client = std::make_unique<WsClient>(port);
    json welcome = client->hello("hider", room);
    if (welcome.value("type", "") != "welcome") throw std::runtime_error(welcome.dump());
    std::string resume = welcome.at("resume_token");
    for (int guard = 0; guard < 100'000; ++guard) {
      const json m = client->read(20s);
      const std::string type = m.value("type", "");
      if (type == "end") {
        result.outcome = m.value("outcome", "");
        return result;
      }
      if (type != "state") continue;
      const int step = m.at("step");
      last_step = step;
      seen.add(room, step);
      if (m.value("status", "") == "ended") continue;  // the end message follows
      if (unit(rng) < drop_chance) {
        client.reset();  // gone without a close frame, as a lost network goes
        std::this_thread::sleep_for(std::chrono::milliseconds(20 + rng() % 200));
        client = std::make_unique<WsClient>(port);
        client->send({{"type", "hello"},
                      {"version", kProtocolVersion},
                      {"role", "hider"},
                      {"room", room},
                      {"resume", resume}});
        // The welcome, or, when the game ended while this hider was away (it dropped on one of
        // the last states and came back after the end), the refusal that says so.
        json again;
        do {
          again = client->read(20s);
        } while (again.value("type", "") != "welcome" && again.value("type", "") != "error");
        if (again.value("type", "") == "error") {
          if (again.value("code", "") != "game_over") throw std::runtime_error(again.dump());
          result.outcome = "ended while away";
          return result;
        }
        resume = again.value("resume_token", resume);
        ++result.resumes;
        continue;
      }
      client->send({{"type", "action"}, {"step", step}, {"action", kActions[rng() % 9]}});
    }
    result.error = "no end";
  } catch (const std::exception& e) {
    result.error = e.what();
    result.error += " (the last step seen: " + std::to_string(last_step) + ", after " +
                    std::to_string(result.resumes) + " resumes)";
  }
  return result;
}

// A spectator that records every step it is sent, until the end.
void watch(unsigned short port, const std::string& room, SeenSteps& seen) {
  try {
    WsClient client(port);
    client.hello("spectator", room);
    for (;;) {
      const json m = client.read(20s);
      if (m.value("type", "") == "state") seen.add(room, m.at("step"));
      if (m.value("type", "") == "end") return;
    }
  } catch (const std::exception&) {
    // A spectator that misses the end misses nothing the log must hold.
  }
}

// Pings without reading, as fast as it can, on a fresh connection each time it is closed.
int flood(unsigned short port, const std::atomic<bool>& stop) {
  int connections = 0;
  while (!stop) {
    try {
      WsClient client(port);
      ++connections;
      for (int i = 0; i < 5000 && !stop; ++i) client.send({{"type", "ping"}});
    } catch (const std::exception&) {
      std::this_thread::sleep_for(5ms);  // closed, or its upgrade refused: again
    }
  }
  return connections;
}

std::string integrity_check(const fs::path& db) {
  sqlite3* handle = nullptr;
  if (sqlite3_open_v2(db.c_str(), &handle, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK)
    return "cannot open";
  std::string result;
  sqlite3_exec(
      handle, "PRAGMA integrity_check",
      [](void* out, int, char** values, char**) {
        *static_cast<std::string*>(out) += values[0] ? values[0] : "NULL";
        return 0;
      },
      &result, nullptr);
  sqlite3_close(handle);
  return result;
}

TEST(Soak, ManyRoomsDisconnectsAFlooderAndASlowReaderLoseNoStep) {
  const int person_rooms = env_int("CDP_SOAK_ROOMS", 6);
  const int simulated_rooms = std::max(1, person_rooms / 2);
  const int seconds = env_int("CDP_SOAK_SECONDS", 3);
  constexpr int kPeriodMs = 25;
  const int step_limit = std::max(20, seconds * 1000 / kPeriodMs);

  Limits limits;  // the connection's own message limits as shipped: they stop the flooder
  limits.per_address.max_connections = 100'000;  // every client is on 127.0.0.1
  limits.per_address.requests_per_second = 1e6;
  limits.per_address.burst = 1e6;
  limits.resume_window = 10s;
  TestServer server(limits);
  const unsigned short port = server.port();

  std::vector<std::string> persons, simulated;
  for (int i = 0; i < person_rooms; ++i)
    persons.push_back(create_room(port, {{"map", i % 2 ? "crossroad" : "small-dense-room"},
                                         {"step_period_ms", kPeriodMs},
                                         {"step_limit", step_limit},
                                         {"seed", 100 + i}})
                          .at("code"));
  for (int i = 0; i < simulated_rooms; ++i)
    simulated.push_back(create_room(port, {{"map", "crossroad"},
                                           {"hider", "simulated"},
                                           {"strategy", std::to_string(i % 3)},
                                           {"step_period_ms", kPeriodMs},
                                           {"step_limit", step_limit},
                                           {"seed", 200 + i}})
                            .at("code"));

  SeenSteps seen;
  std::atomic<bool> stop{false};
  WsClient slow_reader(port);  // joins, then never reads again
  slow_reader.hello("spectator", simulated.front());
  int flood_connections = 0;
  std::thread flooder([&] { flood_connections = flood(port, stop); });
  std::vector<std::thread> watchers;
  for (const auto& room : simulated) watchers.emplace_back([&, room] { watch(port, room, seen); });
  for (const auto& room : persons) watchers.emplace_back([&, room] { watch(port, room, seen); });
  std::vector<HiderResult> results(persons.size());
  std::vector<std::thread> hiders;
  for (std::size_t i = 0; i < persons.size(); ++i)
    hiders.emplace_back([&, i] { results[i] = play_hider(port, persons[i], i, 0.02, seen); });
  for (auto& t : hiders) t.join();
  for (auto& t : watchers) t.join();
  stop = true;
  flooder.join();

  int resumes = 0, away_at_end = 0;
  for (std::size_t i = 0; i < results.size(); ++i) {
    away_at_end += results[i].outcome == "ended while away" ? 1 : 0;
    EXPECT_EQ(results[i].error, "") << persons[i];
    EXPECT_TRUE(results[i].outcome == "caught" || results[i].outcome == "escaped" ||
                results[i].outcome == "ended while away")
        << persons[i] << ": " << results[i].outcome;
    resumes += results[i].resumes;
  }
  EXPECT_GT(flood_connections, 1);  // it was closed, and came back
  // The server still answers, the slow reader's room and all.
  EXPECT_EQ(http_request(port, http::verb::get, "/healthz").status, 200);
  server.server().stop();

  EXPECT_EQ(integrity_check(server.db()), "ok");
  SessionLog log(server.db());
  std::map<std::string, SessionLog::Session> by_room;
  for (const auto& s : log.sessions()) by_room[s.info.room] = s;
  int checked = 0;
  for (const auto& [room, steps] : seen.all()) {
    ASSERT_TRUE(by_room.contains(room)) << room;
    const auto& session = by_room.at(room);
    EXPECT_TRUE(session.outcome == "caught" || session.outcome == "escaped") << room;
    std::set<int> logged;
    for (const auto& r : log.steps(session.id)) logged.insert(r.step);
    EXPECT_EQ(static_cast<int>(logged.size()), session.steps) << room;
    for (int step : steps) {
      if (step == 0) continue;  // the start, before any step
      EXPECT_TRUE(logged.contains(step)) << room << " step " << step << " was sent, not logged";
      ++checked;
    }
  }
  EXPECT_EQ(by_room.size(), persons.size() + simulated.size());
  std::cout << "soak: " << persons.size() << " person rooms, " << simulated.size()
            << " simulated rooms, " << checked << " sent steps found in the log, " << resumes
            << " resumes, " << away_at_end << " hiders back after their game's end, "
            << flood_connections << " flooder connections\n";
}

}  // namespace
}  // namespace cdp::server::test
