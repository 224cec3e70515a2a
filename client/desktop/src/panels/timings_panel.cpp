#include "panels/timings_panel.hpp"

#include <imgui.h>

#include <algorithm>
#include <map>
#include <string>
#include <vector>

namespace cdp::client {

namespace {

ImU32 mode_colour(const std::string& mode) {
  if (mode == "plan") return IM_COL32(230, 120, 40, 255);
  if (mode == "queue") return IM_COL32(90, 160, 230, 255);
  if (mode == "explore") return IM_COL32(120, 200, 120, 255);
  return IM_COL32(170, 170, 170, 255);
}

}  // namespace

void TimingsPanel::draw(Frame& frame, const PanelPlace& place) {
  const Snapshot& s = frame.snapshot;
  place_next_window(place);
  if (!ImGui::Begin("Planner timings")) {
    ImGui::End();
    return;
  }
  double worst = 0;
  int planned = 0, overruns = 0;
  std::map<std::string, int> modes;
  std::vector<double> plan_ms;
  for (const StepHistory& h : s.history) {
    if (h.step == 0) continue;  // the start: nothing decided yet
    worst = std::max(worst, h.planning_ms);
    ++modes[h.mode];
    overruns += h.overrun ? 1 : 0;
    if (h.mode == "plan") {
      ++planned;
      plan_ms.push_back(h.planning_ms);
    }
  }
  std::sort(plan_ms.begin(), plan_ms.end());
  const double median = plan_ms.empty() ? 0 : plan_ms[plan_ms.size() / 2];
  if (s.inspect) {
    ImGui::Text("step %d: %.2f ms (%s)%s", s.inspect->step, s.inspect->planning_ms,
                s.inspect->mode.c_str(), s.inspect->overrun ? "  OVERRUN" : "");
  }
  ImGui::Text("plans: %d, median %.2f ms, worst step %.2f ms", planned, median, worst);
  ImGui::Text(
      "period %s, overruns %d",
      s.step_period_ms > 0 ? (std::to_string(s.step_period_ms) + " ms").c_str() : "lock-step",
      overruns);
  if (s.plan) ImGui::Text("latest plan: %lld search states expanded", s.plan->expanded);
  std::string mode_text;
  for (const auto& [m, count] : modes) mode_text += m + " " + std::to_string(count) + "  ";
  ImGui::TextDisabled("%s", mode_text.empty() ? "no steps yet" : mode_text.c_str());

  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const ImVec2 size(avail.x, std::max(40.0f, avail.y - 4));
  const ImVec2 o = ImGui::GetCursorScreenPos();
  ImGui::InvisibleButton("timings-chart", size);
  ImDrawList* dl = ImGui::GetWindowDrawList();
  dl->AddRectFilled(o, ImVec2(o.x + size.x, o.y + size.y), IM_COL32(30, 30, 36, 255));
  // The x axis grows with the game (at least 20 steps wide), so that a young game is not
  // squeezed into the left edge of a 100-step axis.
  const int limit = std::max(std::min(20, std::max(1, s.step_limit)),
                             s.history.empty() ? 1 : s.history.back().step);
  // Scaled to the worst step: the period (often 100 times longer) is drawn only when in range.
  const double top = worst * 1.15 + 1e-3;
  const float bar = std::max(1.0f, size.x / static_cast<float>(limit) - 1);
  for (const StepHistory& h : s.history) {
    if (h.step == 0) continue;
    const float x = o.x + size.x * static_cast<float>(h.step - 1) / static_cast<float>(limit);
    const float y = o.y + size.y * (1 - static_cast<float>(h.planning_ms / top));
    dl->AddRectFilled(ImVec2(x, y), ImVec2(x + bar, o.y + size.y),
                      h.overrun ? IM_COL32(255, 40, 40, 255) : mode_colour(h.mode));
  }
  if (s.step_period_ms > 0 && s.step_period_ms <= top) {
    const float y = o.y + size.y * (1 - static_cast<float>(s.step_period_ms / top));
    dl->AddLine(ImVec2(o.x, y), ImVec2(o.x + size.x, y), IM_COL32(255, 80, 80, 200), 1.0f);
  }
  char label[48];
  std::snprintf(label, sizeof label, "%.2f ms", top);
  dl->AddText(ImVec2(o.x + 4, o.y + 2), IM_COL32(200, 200, 200, 255), label);
  dl->AddText(ImVec2(o.x + 4, o.y + size.y - ImGui::GetTextLineHeight() - 2),
              IM_COL32(200, 200, 200, 255), "orange plan, blue queue, green explore");
  ImGui::End();
}

}  // namespace cdp::client
