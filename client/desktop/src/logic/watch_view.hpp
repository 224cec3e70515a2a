#pragma once
// The cdp-watch seeker's parts of a plan as the RHP tree panel shows them: the predicted
// observations and the belief's entropy. Shown only for a plan that has them, so that cdp and
// distance plans read as they always have.

#include <optional>
#include <string>

#include "cdp/session/protocol.hpp"

namespace cdp::client {

inline constexpr const char* kWatchMethod = "cdp-watch";

// The seeker's method is cdp-watch, or some strategy or node of the plan carries watch data (a
// replayed log names its method; a live page may not know it yet).
bool shows_watch(const session::PlanView& plan, const std::optional<std::string>& method);

// Nats with two decimals: "0.69".
std::string nats_text(double nats);
// The summed entropy, which the wire carries in milli-nats to keep the cost's parts integers, as
// nats: 1386 -> "1.39".
std::string milli_nats_text(int milli_nats);

}  // namespace cdp::client
