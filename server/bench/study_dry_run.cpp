// cdp-study-dry-run: takes simulated participants through a running study, as a pilot of the
// whole pipeline before people do: each opens its link, consents, reads, passes the check (it
// reads the answers from the study file), plays every trial over the WebSocket as the study
// asks, answers the questionnaire and finishes. In each game it is the paper's simulated human:
// the behaviour tree of the strategy it is asked to follow (the hiding spot named in its
// welcome), fed what the hider is sent, nothing more.
//
//   cdp-server --study studies/example.yaml --db pilot.sqlite &
//   cdp-study-dry-run --url http://127.0.0.1:8080 --study studies/example.yaml --participants 12
//   cdp-server report --db pilot.sqlite --study cdp-vs-baselines-pilot --out pilot-report
//
// Its participants' IDs start with SIM- (--prefix), so that their rows are never taken for
// people's. The questionnaire gets seeded random answers of each item's kind. It prints one line
// per participant and exits non-zero when any did not reach the completion code.

#include <CLI/CLI.hpp>
#include <atomic>
#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "cdp/hider/strategy.hpp"
#include "cdp/inference/environment.hpp"
#include "cdp/io/map_file.hpp"
#include "cdp/session/study_plan.hpp"
#include "cdp/util/rng.hpp"

namespace {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
namespace fs = std::filesystem;
using nlohmann::json;
using tcp = net::ip::tcp;

struct Server {
  std::string host;
  std::string port;
};

Server parse_url(const std::string& url) {
  std::string rest = url.rfind("http://", 0) == 0 ? url.substr(7) : url;
  rest = rest.substr(0, rest.find('/'));
  const auto colon = rest.rfind(':');
  if (colon == std::string::npos) return {rest, "80"};
  return {rest.substr(0, colon), rest.substr(colon + 1)};
}

// One request on a fresh connection; the status and the body as JSON.
std::pair<int, json> request(const Server& s, http::verb verb, const std::string& target,
                             const json& body = nullptr) {
  net::io_context ioc;
  beast::tcp_stream stream(ioc);
  stream.connect(tcp::resolver(ioc).resolve(s.host, s.port));
  http::request<http::string_body> req{verb, target, 11};
  req.set(http::field::host, s.host);
  req.keep_alive(false);
  if (!body.is_null()) {
    req.set(http::field::content_type, "application/json");
    req.body() = body.dump();
  }
  req.prepare_payload();
  http::write(stream, req);
  beast::flat_buffer buffer;
  http::response<http::string_body> res;
  http::read(stream, buffer, res);
  return {static_cast<int>(res.result_int()), json::parse(res.body(), nullptr, false)};
}

cdp::Pose pose_of(const json& j) {
  cdp::Pose p;
  p.cell = {j.at("row").get<int>(), j.at("col").get<int>()};
  for (int i = 0; i < cdp::kHeadingCount; ++i)
    if (cdp::heading_name(static_cast<cdp::Heading>(i)) == j.at("heading").get<std::string>())
      p.heading = static_cast<cdp::Heading>(i);
  return p;
}

// The environments of the study's maps, built once and shared by the participants' threads.
class Environments {
 public:
  explicit Environments(fs::path dir) : dir_(std::move(dir)) {}
  std::shared_ptr<const cdp::Environment> get(const std::string& map) {
    std::lock_guard lock(mutex_);
    auto& env = envs_[map];
    if (!env) env = cdp::Environment::build(cdp::load_map_file(dir_ / (map + ".yaml")));
    return env;
  }

 private:
  fs::path dir_;
  std::mutex mutex_;
  std::map<std::string, std::shared_ptr<const cdp::Environment>> envs_;
};

// Plays a room's game to its end as the asked strategy's behaviour tree; the outcome.
// A move at most every `move_ms`: a person does not press faster, and the server refuses a
// connection that sends more than 20 messages a second.
std::string play(const Server& s, const std::string& room, Environments& envs, int move_ms) {
  net::io_context ioc;
  websocket::stream<beast::tcp_stream> ws(ioc);
  beast::get_lowest_layer(ws).connect(tcp::resolver(ioc).resolve(s.host, s.port));
  ws.handshake(s.host + ":" + s.port, "/ws");
  ws.text(true);
  ws.write(net::buffer(
      json{{"type", "hello"}, {"version", 1}, {"role", "hider"}, {"room", room}}.dump()));
  std::optional<cdp::SimulatedHider> hider;
  auto last_move = std::chrono::steady_clock::now();
  for (;;) {
    beast::flat_buffer buffer;
    ws.read(buffer);
    const json m = json::parse(beast::buffers_to_string(buffer.data()));
    const std::string type = m.value("type", "");
    if (type == "error") throw std::runtime_error("room " + room + ": " + m.dump());
    if (type == "end") return m.at("outcome");
    if (type == "welcome") {
      const auto env = envs.get(m.at("map").at("name"));
      const int k = cdp::find_strategy(*env->world, m.at("your_strategy").get<std::string>());
      hider.emplace(env->bank->strategy(k));
    }
    if (type == "state" && m.at("status") == "running" && hider) {
      cdp::HiderObservation obs;
      obs.self = pose_of(m.at("hider"));
      if (m.contains("seeker")) obs.seeker = pose_of(m.at("seeker"));
      obs.step = m.at("step");
      const std::string action(cdp::action_name(hider->act(obs)));
      std::this_thread::sleep_until(last_move + std::chrono::milliseconds(move_ms));
      last_move = std::chrono::steady_clock::now();
      ws.write(
          net::buffer(json{{"type", "action"}, {"step", obs.step}, {"action", action}}.dump()));
    }
  }
}

// A valid answer of each item's kind, drawn with the participant's generator.
json questionnaire_answers(const cdp::session::StudyPlan& plan, cdp::Rng& rng) {
  json answers = json::object();
  for (const auto& item : plan.questionnaire) {
    using cdp::session::ItemKind;
    if (item.kind == ItemKind::Likert) answers[item.id] = rng.uniform_int(1, item.scale);
    if (item.kind == ItemKind::Choice)
      answers[item.id] = item.choices[static_cast<std::size_t>(
          rng.uniform_int(0, static_cast<std::int64_t>(item.choices.size()) - 1))];
    if (item.kind == ItemKind::Text && item.required) answers[item.id] = "(simulated participant)";
  }
  return answers;
}

// Takes one participant from its link to the completion code; a line for the summary.
std::string run_participant(const Server& s, const cdp::session::StudyPlan& plan,
                            const std::string& pid, Environments& envs, std::uint64_t seed,
                            int move_ms) {
  const std::string base = "/api/study/participants/" + pid;
  cdp::Rng rng(seed);
  std::string games;
  for (int guard = 0; guard < 1000; ++guard) {
    const auto [status, p] = request(s, http::verb::get, base);
    if (status != 200) throw std::runtime_error(pid + ": " + p.dump());
    const std::string stage = p.at("stage");
    const auto post = [&](const std::string& action, const json& body) {
      const auto [code, answer] = request(s, http::verb::post, base + "/" + action, body);
      if (code != 200) throw std::runtime_error(pid + ": " + action + ": " + answer.dump());
      return answer;
    };
    if (stage == "done")
      return pid + ": done, " + games + "code " + p["completion"].value("code", "");
    if (stage == "declined") return pid + ": declined";
    if (stage == "consent") post("consent", {{"agree", true}});
    if (stage == "instructions") post("instructions", json::object());
    if (stage == "check") {
      json answers = json::array();
      for (const auto& q : plan.comprehension) answers.push_back(q.answer);
      post("check", {{"answers", answers}});
    }
    if (stage == "practice" || stage == "trial") {
      const json started = post("trial", json::object());
      const std::string outcome = play(s, started.at("trial").at("room"), envs, move_ms);
      games += std::string(stage == "practice" ? "practice " : "") + outcome + ", ";
    }
    if (stage == "questionnaire")
      post("questionnaire", {{"answers", questionnaire_answers(plan, rng)}});
    if (stage == "debrief") post("debrief", json::object());
  }
  throw std::runtime_error(pid + ": did not finish in 1000 requests");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"cdp-study-dry-run: simulated participants through a running study"};
  std::string url = "http://127.0.0.1:8080", study_file, maps = CDP_MAPS_DIR, prefix = "SIM-";
  int participants = 6, threads = 4, move_ms = 60;
  std::uint64_t seed = 1;
  app.add_option("--url", url, "The server")->capture_default_str();
  app.add_option("--study", study_file, "The study file the server runs")->required();
  app.add_option("--maps", maps, "The server's maps folder")->capture_default_str();
  app.add_option("--participants", participants, "How many")->capture_default_str();
  app.add_option("--prefix", prefix, "Their IDs' prefix")->capture_default_str();
  app.add_option("--threads", threads, "Participants at once")->capture_default_str();
  app.add_option("--seed", seed, "Of the questionnaire's answers")->capture_default_str();
  app.add_option("--move-ms", move_ms, "The least time between two moves")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    const auto plan = cdp::session::load_study_plan(study_file);
    const Server server = parse_url(url);
    Environments envs(maps);
    std::atomic<int> next{0}, failed{0};
    std::mutex print;
    std::vector<std::thread> pool;
    for (int t = 0; t < std::max(1, threads); ++t) {
      pool.emplace_back([&] {
        for (int i = next++; i < participants; i = next++) {
          char id[32];
          std::snprintf(id, sizeof id, "%03d", i + 1);
          std::string line;
          try {
            line = run_participant(server, plan, prefix + id, envs,
                                   seed + static_cast<std::uint64_t>(i), move_ms);
          } catch (const std::exception& e) {
            ++failed;
            line = std::string("FAILED ") + e.what();
          }
          std::lock_guard lock(print);
          std::cout << line << std::endl;
        }
      });
    }
    for (auto& t : pool) t.join();
    return failed == 0 ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "cdp-study-dry-run: " << e.what() << "\n";
    return 1;
  }
}
