// Fuzzes the protocol's two parsers of client input: the WebSocket client messages
// (parse_client_message) and the body of POST /api/rooms (parse_room_request), each given the
// whole input. Neither may crash or throw, and what parses must come back the same when written
// out and parsed again: a client message through its to_json(), a room request through the body
// a client would send for it.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <variant>

#include "cdp/session/protocol.hpp"

namespace {

using cdp::session::ActionInput;
using cdp::session::ClientMessage;
using cdp::session::Control;
using cdp::session::Hello;
using cdp::session::Ping;
using cdp::session::RoomRequest;

[[noreturn]] void fail(const char* what, const std::string& detail) {
  std::fprintf(stderr, "protocol_fuzz: %s: %s\n", what, detail.c_str());
  std::abort();
}

nlohmann::json message_json(const ClientMessage& m) {
  if (const auto* h = std::get_if<Hello>(&m)) return cdp::session::to_json(*h);
  if (const auto* a = std::get_if<ActionInput>(&m)) return cdp::session::to_json(*a);
  if (const auto* c = std::get_if<Control>(&m)) return cdp::session::to_json(*c);
  return cdp::session::ping_message();
}

bool same(const ClientMessage& a, const ClientMessage& b) {
  if (a.index() != b.index()) return false;
  if (const auto* x = std::get_if<Hello>(&a)) {
    const auto& y = std::get<Hello>(b);
    return x->version == y.version && x->role == y.role && x->room == y.room &&
           x->token == y.token && x->resume == y.resume;
  }
  if (const auto* x = std::get_if<ActionInput>(&a)) {
    const auto& y = std::get<ActionInput>(b);
    return x->step == y.step && x->action == y.action;
  }
  if (const auto* x = std::get_if<Control>(&a)) return x->command == std::get<Control>(b).command;
  return true;  // Ping
}

// The body a client sends for `r`: every field it has, the absent ones left out.
nlohmann::json request_body(const RoomRequest& r) {
  nlohmann::json j = {{"map", r.map},
                      {"method", r.method},
                      {"hider", std::string(cdp::session::hider_kind_name(r.hider))},
                      {"strategy", r.strategy},
                      {"participant", r.participant},
                      {"show_map", r.show_map},
                      {"seeker", cdp::session::to_json(r.seeker)}};
  if (r.step_period_ms >= 0) j["step_period_ms"] = r.step_period_ms;
  if (r.step_limit >= 1) j["step_limit"] = r.step_limit;  // -1: absent, the map's
  if (r.seed) j["seed"] = *r.seed;
  return j;
}

bool same(const RoomRequest& a, const RoomRequest& b) {
  return a.map == b.map && a.method == b.method && a.hider == b.hider && a.strategy == b.strategy &&
         a.participant == b.participant && a.step_period_ms == b.step_period_ms &&
         a.step_limit == b.step_limit && a.seed == b.seed && a.show_map == b.show_map &&
         a.seeker == b.seeker;
}

void client_message(std::string_view text) {
  const auto parsed = cdp::session::parse_client_message(text);
  if (!parsed) {
    if (parsed.error().message.empty()) fail("an error without a message", std::string(text));
    return;
  }
  const std::string written = message_json(parsed.value()).dump();
  const auto again = cdp::session::parse_client_message(written);
  if (!again) fail("a client message written out does not parse", written);
  if (!same(parsed.value(), again.value()))
    fail("a client message changes when written out and parsed", written);
}

void room_request(std::string_view text) {
  const auto parsed = cdp::session::parse_room_request(text);
  if (!parsed) {
    if (parsed.error().message.empty()) fail("an error without a message", std::string(text));
    return;
  }
  const RoomRequest& r = parsed.value();
  // -1 when absent (the map's, which the server looks up), else in range.
  if (r.step_limit != -1 && (r.step_limit < 1 || r.step_limit > cdp::session::kMaxStepLimit))
    fail("step_limit out of range", std::to_string(r.step_limit));
  if (r.period_ms() < 0 || r.period_ms() > cdp::session::kMaxStepPeriodMs)
    fail("step period out of range", std::to_string(r.period_ms()));
  const std::string written = request_body(r).dump();
  const auto again = cdp::session::parse_room_request(written);
  if (!again)
    fail("a room request written out does not parse", written + ": " + again.error().message);
  if (!same(r, again.value())) fail("a room request changes when written out and parsed", written);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  client_message(text);
  room_request(text);
  return 0;
}
