#include "panels/belief_panel.hpp"

#include <imgui.h>

#include <algorithm>
#include <string>

namespace cdp::client {

void BeliefPanel::draw(Frame& frame, const PanelPlace& place) {
  const Snapshot& s = frame.snapshot;
  place_next_window(place);
  if (!ImGui::Begin("Belief")) {
    ImGui::End();
    return;
  }
  if (!s.inspect || s.inspect->belief.empty()) {
    ImGui::TextWrapped("No belief yet (the %s seeker keeps one once the session starts).",
                       s.method.value_or("?").c_str());
    ImGui::End();
    return;
  }
  const auto& belief = s.inspect->belief;
  float label_w = 0;
  for (const auto& [name, p] : belief)
    label_w = std::max(label_w, ImGui::CalcTextSize(name.c_str()).x);
  // The most likely strategy, labelled only when it is alone at the top: on a uniform belief (the
  // start, or a hider never seen) no strategy is "most likely".
  int best = 0;
  for (std::size_t i = 0; i < belief.size(); ++i)
    if (belief[i].second > belief[static_cast<std::size_t>(best)].second)
      best = static_cast<int>(i);
  bool alone = true;
  for (std::size_t i = 0; i < belief.size(); ++i)
    if (static_cast<int>(i) != best &&
        belief[i].second == belief[static_cast<std::size_t>(best)].second)
      alone = false;
  if (!alone) best = -1;
  for (std::size_t i = 0; i < belief.size(); ++i) {
    const auto& [name, p] = belief[i];
    const bool asked = s.hider_strategy && *s.hider_strategy == name;
    ImGui::PushStyleColor(ImGuiCol_Text,
                          ImGui::ColorConvertU32ToFloat4(strategy_colour(static_cast<int>(i))));
    ImGui::Text("%s%s", asked ? "> " : "  ", name.c_str());
    ImGui::PopStyleColor();
    ImGui::SameLine(label_w + 40);
    ImGui::PushStyleColor(ImGuiCol_PlotHistogram,
                          ImGui::ColorConvertU32ToFloat4(strategy_colour(static_cast<int>(i))));
    char text[32];
    std::snprintf(text, sizeof text, "%.3f%s", p,
                  static_cast<int>(i) == best ? " (most likely)" : "");
    ImGui::ProgressBar(static_cast<float>(p), ImVec2(-1, 0), text);
    ImGui::PopStyleColor();
  }
  if (s.hider_strategy) ImGui::TextDisabled("> the strategy asked of the hider");

  // The history: one line per strategy, step on x, probability on y.
  ImGui::Separator();
  ImGui::Text("history (%zu steps)", s.history.size());
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const ImVec2 size(avail.x, std::max(60.0f, avail.y - 4));
  const ImVec2 o = ImGui::GetCursorScreenPos();
  ImGui::InvisibleButton("belief-history", size);
  ImDrawList* dl = ImGui::GetWindowDrawList();
  dl->AddRectFilled(o, ImVec2(o.x + size.x, o.y + size.y), IM_COL32(30, 30, 36, 255));
  for (float q : {0.25f, 0.5f, 0.75f})
    dl->AddLine(ImVec2(o.x, o.y + size.y * (1 - q)), ImVec2(o.x + size.x, o.y + size.y * (1 - q)),
                IM_COL32(255, 255, 255, 30));
  // The x axis grows with the game (at least 20 steps wide), so that a young game is not
  // squeezed into the left edge of a 100-step axis.
  const int limit = std::max(std::min(20, std::max(1, s.step_limit)),
                             s.history.empty() ? 1 : s.history.back().step);
  auto at = [&](int step, double p) {
    return ImVec2(o.x + size.x * static_cast<float>(step) / static_cast<float>(limit),
                  o.y + size.y * (1 - static_cast<float>(std::clamp(p, 0.0, 1.0))));
  };
  for (std::size_t k = 0; k < belief.size(); ++k) {
    std::vector<ImVec2> line;
    for (const StepHistory& h : s.history)
      if (k < h.belief.size()) line.push_back(at(h.step, h.belief[k]));
    if (line.size() == 1) line.push_back(ImVec2(line[0].x + 2, line[0].y));
    dl->AddPolyline(line.data(), static_cast<int>(line.size()),
                    strategy_colour(static_cast<int>(k)), 0, 2.0f);
  }
  dl->AddText(ImVec2(o.x + 4, o.y + 2), IM_COL32(200, 200, 200, 255), "1");
  dl->AddText(ImVec2(o.x + 4, o.y + size.y - ImGui::GetTextLineHeight() - 2),
              IM_COL32(200, 200, 200, 255), "0");
  const std::string right = "step " + std::to_string(limit);
  dl->AddText(ImVec2(o.x + size.x - ImGui::CalcTextSize(right.c_str()).x - 4,
                     o.y + size.y - ImGui::GetTextLineHeight() - 2),
              IM_COL32(200, 200, 200, 255), right.c_str());
  if (ImGui::IsItemHovered() && !s.history.empty()) {
    const float fx = (ImGui::GetMousePos().x - o.x) / size.x;
    const int step = static_cast<int>(std::lround(fx * static_cast<float>(limit)));
    const StepHistory* nearest = &s.history.front();
    for (const StepHistory& h : s.history)
      if (std::abs(h.step - step) < std::abs(nearest->step - step)) nearest = &h;
    ImGui::BeginTooltip();
    ImGui::Text("step %d (%s)", nearest->step, nearest->mode.c_str());
    for (std::size_t k = 0; k < nearest->belief.size() && k < belief.size(); ++k)
      ImGui::Text("%s %.3f", belief[k].first.c_str(), nearest->belief[k]);
    ImGui::EndTooltip();
  }
  ImGui::End();
}

}  // namespace cdp::client
