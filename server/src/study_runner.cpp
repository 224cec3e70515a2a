#include "study_runner.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <sstream>

#include "percent_decode.hpp"
#include "room.hpp"
#include "server_state.hpp"

namespace cdp::server {

namespace {

using json = nlohmann::json;
using session::StudyParticipant;

std::string now() { return iso_time(std::chrono::system_clock::now()); }

StudyAnswer bad(std::string message) {
  return {400, error_message(ErrorCode::BadRequest, std::move(message))};
}

// A participant's ID as a recruiting site hands it out: 1 to 128 printable characters.
bool valid_participant(const std::string& pid) {
  return !pid.empty() && pid.size() <= 128 && std::none_of(pid.begin(), pid.end(), [](char c) {
    return static_cast<unsigned char>(c) < 0x20 || c == 0x7f;
  });
}

}  // namespace

StudyRunner::StudyRunner(session::StudyPlan plan, ServerState& state,
                         const std::filesystem::path& db)
    : plan_(std::move(plan)), state_(state), log_(db) {}

int StudyRunner::practice_count() const { return plan_.practice ? plan_.practice->trials : 0; }
int StudyRunner::trial_count() const {
  return static_cast<int>(plan_.conditions.size()) * plan_.trials_per_condition;
}

std::string StudyRunner::stage_for_trial(int trial, bool check_passed) const {
  if (trial < practice_count()) return "practice";
  if (trial < practice_count() + trial_count())
    return !plan_.comprehension.empty() && !check_passed ? "check" : "trial";
  return plan_.questionnaire.empty() ? "debrief" : "questionnaire";
}

bool StudyRunner::trial_done(const std::string& pid, int trial) const {
  // The room ends its game before the end is in the log (the end message goes out after it is):
  // a page that asks meanwhile must not be offered the trial again.
  if (const auto it = rooms_.find(pid); it != rooms_.end()) {
    const auto room = state_.find_room(it->second);
    const auto outcome = room ? room->summary().outcome : std::nullopt;
    if (room && room->setup().trial == trial && (outcome == "caught" || outcome == "escaped"))
      return true;
  }
  for (const auto& s : log_.trial_sessions(plan_.name, pid, trial))
    if (s.outcome == "caught" || s.outcome == "escaped") return true;
  return false;
}

std::string StudyRunner::live_room(const std::string& pid) const {
  const auto it = rooms_.find(pid);
  if (it == rooms_.end()) return "";
  const auto room = state_.find_room(it->second);
  return room && room->summary().status != "ended" ? it->second : "";
}

void StudyRunner::event(const std::string& pid, const std::string& kind, const json& detail) {
  log_.add_event(plan_.name, pid, kind, detail.dump(), now());
}

void StudyRunner::set_stage(StudyParticipant& p, const std::string& stage, int trial) {
  if (p.stage != stage || p.trial != trial)
    event(p.participant, "stage", {{"from", p.stage}, {"to", stage}, {"trial", trial}});
  p.stage = stage;
  p.trial = trial;
  log_.set_progress(plan_.name, p.participant, stage, trial, now());
}

StudyParticipant StudyRunner::current(const std::string& pid) {
  const auto assign = [&](int number, const std::vector<std::vector<std::string>>& earlier_names) {
    // The earlier orders as condition indices (a name the plan no longer has is left out).
    std::vector<std::vector<int>> earlier;
    for (const auto& names : earlier_names) {
      std::vector<int> o;
      for (const auto& n : names)
        for (std::size_t c = 0; c < plan_.conditions.size(); ++c)
          if (plan_.conditions[c].name == n) o.push_back(static_cast<int>(c));
      earlier.push_back(std::move(o));
    }
    const auto order = session::condition_order(plan_, number, earlier);
    const auto strategies_of = [this](const std::string& m) { return state_.map_strategies(m); };
    std::vector<std::string> names;
    for (int c : order) names.push_back(plan_.conditions[static_cast<std::size_t>(c)].name);
    std::vector<session::StudyTrial> trials;
    for (const auto& t : session::plan_trials(plan_, strategies_of, pid, number, order)) {
      session::StudyTrial row;
      row.trial = t.number;
      row.practice = t.practice;
      row.condition = t.condition;
      row.method = t.room.method;
      row.map = t.room.map;
      row.strategy = t.room.strategy;
      row.seed = t.room.seed.value_or(0);
      row.room_request = to_json(t.room).dump();
      row.strategies = state_.map_strategies(t.room.map).value_or(std::vector<std::string>{});
      trials.push_back(std::move(row));
    }
    return std::pair{names, trials};
  };
  auto p = log_.register_participant(plan_.name, pid, "consent", now(), assign);
  return advance(std::move(p));
}

StudyParticipant StudyRunner::advance(StudyParticipant p) {
  if (p.stage != "practice" && p.stage != "trial") return p;
  int trial = p.trial;
  while (trial < practice_count() + trial_count() && trial_done(p.participant, trial)) ++trial;
  if (trial != p.trial) {
    rooms_.erase(p.participant);
    // Past the practice the check comes next (not yet passed); past a study trial it was.
    set_stage(p, stage_for_trial(trial, p.stage == "trial"), trial);
  }
  return p;
}

json StudyRunner::progress_json(const StudyParticipant& p) const {
  json j = {{"participant", p.participant}, {"stage", p.stage}};
  const auto texts = [&](const std::string& title, const std::string& body) {
    j["texts"] = {{"title", title}, {"body", body}};
  };
  if (p.stage == "consent") texts(plan_.title, plan_.consent);
  if (p.stage == "instructions") {
    texts("Instructions", plan_.instructions);
    // Back here from a check they did not pass (a check answered and not passed is the only way
    // back once past the practice): the page says so again after a reload.
    if (log_.responses(plan_.name, p.participant, "check") > 0) j["check"] = {{"passed", false}};
  }
  if (p.stage == "debrief") texts("Thank you", plan_.debrief);
  if (p.stage == "practice" || p.stage == "trial") {
    const bool practice = p.stage == "practice";
    const int number = practice ? p.trial + 1 : p.trial - practice_count() + 1;
    const std::string room = live_room(p.participant);
    j["trial"] = {{"number", number},
                  {"of", practice ? practice_count() : trial_count()},
                  {"practice", practice},
                  {"room", room.empty() ? json(nullptr) : json(room)},
                  {"status", room.empty() ? "ready" : "playing"}};
    texts(practice ? "Practice" : plan_.title, "");
  }
  if (p.stage == "check") {
    json questions = json::array();
    for (const auto& q : plan_.comprehension)
      questions.push_back({{"question", q.question}, {"choices", q.choices}});
    j["check"] = {{"questions", questions}, {"passed", nullptr}};
    texts("A few questions", "");
  }
  if (p.stage == "questionnaire") {
    json items = json::array();
    for (const auto& item : plan_.questionnaire) {
      json i = {{"id", item.id},
                {"kind", session::item_kind_name(item.kind)},
                {"text", item.text},
                {"required", item.required}};
      if (item.kind == session::ItemKind::Likert) {
        i["scale"] = item.scale;
        i["labels"] = item.labels;
      }
      if (item.kind == session::ItemKind::Choice) i["choices"] = item.choices;
      items.push_back(i);
    }
    j["questionnaire"] = items;
    texts("Questionnaire", "");
  }
  if (p.stage == "done") {
    j["completion"] = {{"code", plan_.completion_code},
                       {"redirect", plan_.redirect.empty() ? json(nullptr) : json(plan_.redirect)}};
    texts("Done", "");
  }
  if (p.stage == "declined") texts(plan_.title, "");
  return j;
}

StudyAnswer StudyRunner::handle(std::string_view method, std::string_view path,
                                std::string_view query, std::string_view body, bool operator_) {
  std::lock_guard lock(mutex_);
  try {
    if (path == "/api/study") {
      if (method != "GET") return bad("use GET");
      return {200,
              {{"name", plan_.name},
               {"title", plan_.title},
               {"participant_param", plan_.participant_param}}};
    }
    // The operator's: the dashboard's status, its downloads, and aborting a trial.
    const bool operators = path == "/api/study/status" || path == "/api/study/export" ||
                           (path.size() > 6 && path.substr(path.size() - 6) == "/abort");
    if (operators && !operator_)
      return {401, error_message(ErrorCode::Unauthorized,
                                 "this needs the operator token: send the header "
                                 "\"Authorization: Bearer TOKEN\"")};
    if (path == "/api/study/status") {
      if (method != "GET") return bad("use GET");
      return status();
    }
    if (path == "/api/study/export") {
      if (method != "GET") return bad("use GET");
      return export_table(query);
    }
    constexpr std::string_view kPrefix = "/api/study/participants/";
    if (path.substr(0, kPrefix.size()) != kPrefix)
      return {404, error_message(ErrorCode::NotFound, "no such endpoint: " + std::string(path))};
    std::string rest(path.substr(kPrefix.size()));
    const auto slash = rest.rfind('/');
    std::string pid_sent = rest, action;
    static const std::vector<std::string> kActions{
        "consent", "instructions", "check", "trial", "questionnaire", "debrief", "abort"};
    if (slash != std::string::npos &&
        std::find(kActions.begin(), kActions.end(), rest.substr(slash + 1)) != kActions.end()) {
      pid_sent = rest.substr(0, slash);
      action = rest.substr(slash + 1);
    }
    const auto decoded = percent_decode(pid_sent);
    if (!decoded) return bad("the address has a bad percent escape");
    const std::string& pid = *decoded;
    if (!valid_participant(pid))
      return bad("the participant ID must be 1 to 128 printable characters");
    if (action.empty()) {
      if (method != "GET") return bad("use GET");
      return progress(pid);
    }
    if (method != "POST") return bad("use POST");
    if (action == "abort") return abort_trial(pid);
    const json parsed = body.empty() ? json::object() : json::parse(body, nullptr, false);
    if (!parsed.is_object()) return bad("the body must be a JSON object");
    return act(pid, action, parsed);
  } catch (const std::exception& e) {
    // The log could not be written or read: the participant is told, the server goes on.
    spdlog::error("study {}: {}", plan_.name, e.what());
    return {500, error_message(ErrorCode::Internal, std::string("the study's data: ") + e.what())};
  }
}

StudyAnswer StudyRunner::progress(const std::string& pid) {
  return {200, progress_json(current(pid))};
}

StudyAnswer StudyRunner::act(const std::string& pid, const std::string& action, const json& body) {
  StudyParticipant p = current(pid);
  // Each action belongs to one stage; a repeated one (a double click, a resent request) is
  // refused without changing anything.
  const std::map<std::string, std::vector<std::string>> kStages{
      {"consent", {"consent"}},
      {"instructions", {"instructions"}},
      {"check", {"check"}},
      {"trial", {"practice", "trial"}},
      {"questionnaire", {"questionnaire"}},
      {"debrief", {"debrief"}}};
  const auto& stages = kStages.at(action);
  if (std::find(stages.begin(), stages.end(), p.stage) == stages.end())
    return bad("wrong stage: the participant is at \"" + p.stage + "\", not at " + action);
  if (action == "consent") {
    const auto agree = body.find("agree");
    if (agree == body.end() || !agree->is_boolean())
      return bad("field \"agree\" must be true or false");
    log_.add_response(plan_.name, pid, "consent", "agree", agree->dump(), now());
    set_stage(p, agree->get<bool>() ? "instructions" : "declined", p.trial);
  } else if (action == "instructions") {
    set_stage(p, stage_for_trial(p.trial, false), p.trial);
  } else if (action == "check") {
    return check(std::move(p), body);
  } else if (action == "trial") {
    return start_trial(std::move(p));
  } else if (action == "questionnaire") {
    return questionnaire(std::move(p), body);
  } else if (action == "debrief") {
    set_stage(p, "done", p.trial);
  }
  return {200, progress_json(p)};
}

StudyAnswer StudyRunner::check(StudyParticipant p, const json& body) {
  const auto answers = body.find("answers");
  if (answers == body.end() || !answers->is_array() ||
      answers->size() != plan_.comprehension.size())
    return bad("field \"answers\" must be a list of " + std::to_string(plan_.comprehension.size()) +
               " choice numbers");
  bool passed = true;
  for (std::size_t i = 0; i < plan_.comprehension.size(); ++i) {
    const auto& a = (*answers)[i];
    if (!a.is_number_integer()) return bad("answers[" + std::to_string(i) + "] must be an integer");
    passed = passed && a.get<int>() == plan_.comprehension[i].answer;
  }
  log_.add_response(plan_.name, p.participant, "check", "answers", answers->dump(), now());
  event(p.participant, "check", {{"passed", passed}});
  set_stage(p, passed ? "trial" : "instructions", p.trial);
  json j = progress_json(p);
  j["check"] = {{"passed", passed}};
  return {200, j};
}

StudyAnswer StudyRunner::questionnaire(StudyParticipant p, const json& body) {
  const auto answers = body.find("answers");
  if (answers == body.end() || !answers->is_object())
    return bad("field \"answers\" must be an object of item ids to answers");
  for (const auto& [key, value] : answers->items()) {
    const std::string id = key;  // a structured binding is not a lambda's to capture in C++20
    const auto it = std::find_if(plan_.questionnaire.begin(), plan_.questionnaire.end(),
                                 [&](const auto& item) { return item.id == id; });
    if (it == plan_.questionnaire.end()) return bad("no questionnaire item \"" + id + "\"");
    const bool ok =
        it->kind == session::ItemKind::Likert
            ? value.is_number_integer() && value.get<int>() >= 1 && value.get<int>() <= it->scale
        : it->kind == session::ItemKind::Choice
            ? value.is_string() && std::find(it->choices.begin(), it->choices.end(),
                                             value.get<std::string>()) != it->choices.end()
            : value.is_string() && value.get<std::string>().size() <= 10'000;
    if (!ok) return bad("item \"" + id + "\": not an answer of its kind");
  }
  for (const auto& item : plan_.questionnaire)
    if (item.required && !answers->contains(item.id))
      return bad("item \"" + item.id + "\" is required");
  for (const auto& [id, value] : answers->items())
    log_.add_response(plan_.name, p.participant, "questionnaire", id, value.dump(), now());
  set_stage(p, "debrief", p.trial);
  return {200, progress_json(p)};
}

StudyAnswer StudyRunner::start_trial(StudyParticipant p) {
  if (!live_room(p.participant).empty()) return {200, progress_json(p)};
  const auto trials = log_.trials(plan_.name, p.participant);
  const auto it =
      std::find_if(trials.begin(), trials.end(), [&](const auto& t) { return t.trial == p.trial; });
  if (it == trials.end()) return bad("the participant has no trial " + std::to_string(p.trial));
  const auto request = parse_room_request(it->room_request);
  if (!request) return bad("the trial's room: " + request.error().message);
  const auto room = state_.create_room(request.value(), plan_.name, p.trial);
  if (!room) {
    const int status = room.error().code == ErrorCode::ServerBusy ? 503 : 400;
    return {status, error_message(room.error())};
  }
  rooms_[p.participant] = room.value()->code();
  const auto attempts = log_.trial_sessions(plan_.name, p.participant, p.trial).size();
  event(p.participant, "trial_started",
        {{"trial", p.trial}, {"room", room.value()->code()}, {"attempt", attempts + 1}});
  return {200, progress_json(p)};
}

StudyAnswer StudyRunner::abort_trial(const std::string& pid) {
  if (!log_.participant(plan_.name, pid))
    return {404, error_message(ErrorCode::NotFound, "no participant \"" + pid + "\" in the study")};
  const std::string code = live_room(pid);
  if (code.empty()) return bad("the participant has no game running");
  // The game ends as abandoned: the trial is not done, and the participant's Ready plays it
  // again in a new room (a new attempt).
  state_.find_room(code)->abandon();
  rooms_.erase(pid);
  event(pid, "trial_aborted", {{"room", code}, {"by", "operator"}});
  return {200, progress_json(current(pid))};
}

StudyAnswer StudyRunner::export_table(std::string_view query) {
  std::map<std::string, std::string> args{{"table", "trials"}, {"format", "csv"}};
  for (std::size_t at = 0; at < query.size();) {
    const auto end = std::min(query.find('&', at), query.size());
    const auto item = query.substr(at, end - at);
    const auto eq = item.find('=');
    if (eq != std::string_view::npos) args[std::string(item.substr(0, eq))] = item.substr(eq + 1);
    at = end + 1;
  }
  const std::string table = args["table"], format = args["format"];
  if (table != "trials" && table != "steps" && table != "events" && table != "answers")
    return bad("table must be trials, steps, events or answers, not \"" + table + "\"");
  if (format != "csv" && format != "jsonl")
    return bad("format must be csv or jsonl, not \"" + format + "\"");
  std::ostringstream out;
  if (table == "trials") log_.export_trials(out, plan_.name, format);
  if (table == "steps") log_.export_steps(out, plan_.name, format);
  if (table == "events") log_.export_events(out, plan_.name, format);
  if (table == "answers") log_.export_answers(out, plan_.name, format);
  StudyAnswer a;
  a.text = out.str();
  a.content_type = format == "csv" ? "text/csv; charset=utf-8" : "application/x-ndjson";
  a.filename = plan_.name + "-" + table + "." + format;
  return a;
}

StudyAnswer StudyRunner::status() {
  json participants = json::array();
  std::map<std::string, json> counts;
  for (const auto& c : plan_.conditions) counts[c.name] = {{"first", 0}, {"trials_done", 0}};
  for (auto p : log_.participants(plan_.name)) {
    p = advance(std::move(p));
    const auto trials = log_.trials(plan_.name, p.participant);
    std::string condition;
    int done = 0;
    for (const auto& t : trials) {
      if (t.trial == p.trial) condition = t.condition;
      if (t.trial < p.trial && !t.practice) {
        ++done;
        if (counts.contains(t.condition))
          counts[t.condition]["trials_done"] = counts[t.condition]["trials_done"].get<int>() + 1;
      }
    }
    if (!p.condition_order.empty() && counts.contains(p.condition_order.front()))
      counts[p.condition_order.front()]["first"] =
          counts[p.condition_order.front()]["first"].get<int>() + 1;
    const std::string room = live_room(p.participant);
    json game = nullptr;
    if (const auto r = room.empty() ? nullptr : state_.find_room(room)) {
      const RoomSummary s = r->summary();
      game = {{"room", room},
              {"status", s.status},
              {"step", s.step},
              {"step_limit", s.step_limit},
              {"hider_connected", s.hider_connected},
              {"overruns", s.overruns},
              {"max_planning_ms", s.max_planning_ms}};
    }
    participants.push_back({{"participant", p.participant},
                            {"game", game},
                            {"number", p.number},
                            {"stage", p.stage},
                            {"trial", p.trial},
                            {"trials_done", done},
                            {"trials", trial_count()},
                            {"condition", condition},
                            {"condition_order", p.condition_order},
                            {"room", room.empty() ? json(nullptr) : json(room)},
                            {"updated_at", p.updated_at}});
  }
  return {200, {{"study", plan_.name}, {"participants", participants}, {"conditions", counts}}};
}

}  // namespace cdp::server
