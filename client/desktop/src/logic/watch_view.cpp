#include "logic/watch_view.hpp"

#include <cstdio>

namespace cdp::client {

namespace {

bool has_watch(const CostParts& p) { return p.watch_steps != 0 || p.entropy != 0 || p.intercept; }

bool has_watch(const session::PlanNodeView& n) {
  return n.watched || n.entropy_after != 0 || has_watch(n.parts);
}

}  // namespace

bool shows_watch(const session::PlanView& plan, const std::optional<std::string>& method) {
  if (method == kWatchMethod) return true;
  for (const auto& s : plan.strategies)
    if (has_watch(s.parts)) return true;
  for (const auto& n : plan.tree)
    if (has_watch(n)) return true;
  return false;
}

std::string nats_text(double nats) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2f", nats);
  return text;
}

std::string milli_nats_text(int milli_nats) { return nats_text(milli_nats / 1000.0); }

}  // namespace cdp::client
