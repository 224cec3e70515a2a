#include "panels/debugger_panel.hpp"

#include <imgui.h>

#include <algorithm>
#include <fstream>

namespace cdp::client {

namespace {

constexpr ImU32 kChosenRow = IM_COL32(200, 60, 60, 70);
constexpr ImU32 kFoundRow = IM_COL32(60, 140, 220, 90);
constexpr ImU32 kDiffers = IM_COL32(255, 200, 80, 255);
constexpr ImU32 kError = IM_COL32(255, 110, 110, 255);
constexpr const char* kMethods[] = {"", "cdp", "distance", "cdp-watch"};  // "": the room's
enum Tab { kExplore, kWhatIf, kBreakpoints, kCase };

std::string pose_text(const Pose& p) {
  return std::to_string(p.cell.row) + "," + std::to_string(p.cell.col) + " " +
         std::string(heading_name(p.heading));
}

// The cheapest C_pi at a node and the strategy it is under (the branches still going).
std::pair<double, int> cheapest(const SubtreeNode& n) {
  double best = 0;
  int at = -1;
  for (std::size_t i = 0; i < n.strategies.size(); ++i) {
    const SubtreeBranch& b = n.strategies[i];
    if (!b.ended && (at < 0 || b.cost < best)) {
      best = b.cost;
      at = static_cast<int>(i);
    }
  }
  return {best, at};
}

void coloured(ImU32 colour, const std::string& text) {
  ImGui::PushStyleColor(ImGuiCol_Text, ImGui::ColorConvertU32ToFloat4(colour));
  ImGui::TextWrapped("%s", text.c_str());
  ImGui::PopStyleColor();
}

bool begin_tab(const char* name, int tab, int& select) {
  const ImGuiTabItemFlags flags = select == tab ? ImGuiTabItemFlags_SetSelected : 0;
  const bool open = ImGui::BeginTabItem(name, nullptr, flags);
  if (select == tab) select = -1;
  return open;
}

void input(const char* label, std::string& text) {
  char buffer[32] = {};
  text.copy(buffer, sizeof buffer - 1);
  ImGui::SetNextItemWidth(70);
  if (ImGui::InputText(label, buffer, sizeof buffer)) text = buffer;
}

}  // namespace

void DebuggerPanel::draw(Frame& frame, const PanelPlace& place) {
  place_next_window(place);
  if (!ImGui::Begin("Planner debugger")) {
    ImGui::End();
    return;
  }
  const Snapshot& s = frame.snapshot;
  const std::vector<int> steps = decision_steps(s);
  if (steps.empty()) {
    ImGui::TextWrapped("No decision yet: the seeker plans only while it sees the hider.");
    ImGui::End();
    return;
  }
  choose_decision(frame);
  draw_timeline(frame, steps);
  static const DebuggerState kNone;
  const DebuggerState& d = s.debugger ? *s.debugger : kNone;
  if (d.error) coloured(kError, *d.error);
  if (ImGui::BeginTabBar("debugger")) {
    if (begin_tab("Explore", kExplore, select_tab_)) {
      draw_explorer(frame, d);
      ImGui::EndTabItem();
    }
    if (begin_tab("What if", kWhatIf, select_tab_)) {
      draw_what_if(frame, d);
      ImGui::EndTabItem();
    }
    if (begin_tab("Breakpoints", kBreakpoints, select_tab_)) {
      draw_breakpoints(frame, d);
      ImGui::EndTabItem();
    }
    if (begin_tab("Case", kCase, select_tab_)) {
      draw_case(frame, d);
      ImGui::EndTabItem();
    }
    ImGui::EndTabBar();
  }
  ImGui::End();
}

// Following the game: the latest decision, asked about once it is made.
void DebuggerPanel::choose_decision(Frame& frame) {
  const auto latest = latest_decision(frame.snapshot);
  if (follow_ && latest && *latest != step_) ask_decision(frame, *latest);
  if (started_ || step_ < 0) return;
  started_ = true;
  const DebuggerState none;
  if (open_at_start) {
    search_ = path_text(*open_at_start);
    open(frame, none, *open_at_start);
  }
  if (what_if_at_start) {
    form_.method = *what_if_at_start;
    WhatIfAsk ask;
    ask.method = *what_if_at_start;
    asked_what_if_ = ask;
    frame.requests.push_back(questions_.what_if(step_, ask.method, {}));
    select_tab_ = kWhatIf;
  }
}

void DebuggerPanel::ask_decision(Frame& frame, int step) {
  step_ = step;
  expanded_ = {{}};
  asked_.clear();
  selected_.clear();
  asked_what_if_.reset();
  frame.requests.push_back(questions_.decision(step));
  asked_.insert({});
  frame.requests.push_back(questions_.open(step, {}));
}

void DebuggerPanel::draw_timeline(Frame& frame, const std::vector<int>& steps) {
  const auto at = std::find(steps.begin(), steps.end(), step_);
  int index =
      at == steps.end() ? static_cast<int>(steps.size()) - 1 : static_cast<int>(at - steps.begin());
  ImGui::Text("decision %d of %zu", index + 1, steps.size());
  ImGui::SameLine();
  ImGui::SetNextItemWidth(std::max(120.0f, ImGui::GetContentRegionAvail().x - 230));
  if (ImGui::SliderInt("##decision", &index, 0, static_cast<int>(steps.size()) - 1, "")) {
    follow_ = false;
    ask_decision(frame, steps[static_cast<std::size_t>(index)]);
  }
  ImGui::SameLine();
  ImGui::Text("step %d", step_);
  ImGui::SameLine();
  if (ImGui::Checkbox("latest", &follow_) && follow_) step_ = -1;  // asked again next frame
}

void DebuggerPanel::open(Frame& frame, const DebuggerState& d, const std::vector<Action>& path) {
  for (auto& q : reveal_path(questions_, d.tree, step_, path, asked_))
    frame.requests.push_back(std::move(q));
  std::vector<Action> prefix;
  expanded_.insert(prefix);
  for (const Action a : path) {
    prefix.push_back(a);
    expanded_.insert(prefix);
  }
  selected_ = path;
}

void DebuggerPanel::draw_search(Frame& frame, const DebuggerState& d) {
  char buffer[96] = {};
  search_.copy(buffer, sizeof buffer - 1);
  ImGui::SetNextItemWidth(220);
  const bool enter = ImGui::InputTextWithHint("##search", "a node: N, NW, W", buffer, sizeof buffer,
                                              ImGuiInputTextFlags_EnterReturnsTrue);
  search_ = buffer;
  ImGui::SameLine();
  if (ImGui::Button("Find") || enter) {
    const auto path = parse_action_path(search_);
    if (const auto* error = std::get_if<std::string>(&path)) {
      search_error_ = *error;
    } else {
      search_error_.clear();
      open(frame, d, std::get<std::vector<Action>>(path));
    }
  }
  ImGui::SameLine();
  if (ImGui::Button("Chosen path")) open(frame, d, d.tree.chosen_path());
  if (!search_error_.empty()) coloured(kError, search_error_);
}

void DebuggerPanel::draw_explorer(Frame& frame, const DebuggerState& d) {
  draw_search(frame, d);
  const ExploredTree& t = d.tree;
  if (t.step != step_ || !t.node({})) {
    ImGui::TextUnformatted("asking ...");
    return;
  }
  ImGui::Text("horizon %d, %zu nodes opened; the last answer: %zu nodes, %ld states, %.1f ms%s",
              t.horizon, t.nodes.size(), t.sent, t.expanded, t.ms,
              t.truncated ? ", truncated" : "");
  const int n = static_cast<int>(frame.snapshot.strategies.size());
  const float detail_h = ImGui::GetTextLineHeightWithSpacing() * static_cast<float>(n + 3);
  const ImGuiTableFlags flags = ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerV |
                                ImGuiTableFlags_ScrollY | ImGuiTableFlags_SizingFixedFit;
  const float h = std::max(80.0f, ImGui::GetContentRegionAvail().y - detail_h);
  if (ImGui::BeginTable("explored", 5, flags, ImVec2(0, h))) {
    ImGui::TableSetupScrollFreeze(0, 1);
    for (const char* c : {"node", "seeker", "least C_pi", "under", "caught"})
      ImGui::TableSetupColumn(c);
    ImGui::TableHeadersRow();
    draw_rows(frame, d, {}, n);
    ImGui::EndTable();
  }
  if (const SubtreeNode* sel = t.node(selected_)) draw_node(frame.snapshot, *sel);
}

// One node's row, then its children's while it is expanded, in action order.
void DebuggerPanel::draw_rows(Frame& frame, const DebuggerState& d, const std::vector<Action>& path,
                              int strategies) {
  const SubtreeNode* node = d.tree.node(path);
  if (!node) return;
  const bool is_expanded = expanded_.contains(path);
  ImGui::TableNextRow();
  if (node->chosen) ImGui::TableSetBgColor(ImGuiTableBgTarget_RowBg1, kChosenRow);
  if (path == selected_ && !path.empty())
    ImGui::TableSetBgColor(ImGuiTableBgTarget_RowBg1, kFoundRow);
  ImGui::TableNextColumn();
  ImGui::PushID(path_text(path).c_str());
  const float indent = static_cast<float>(path.size()) * 14.0f + 1.0f;
  ImGui::Indent(indent);
  if (node->children > 0) {
    if (ImGui::ArrowButton("toggle", is_expanded ? ImGuiDir_Down : ImGuiDir_Right)) {
      if (is_expanded) {
        expanded_.erase(path);
      } else {
        open(frame, d, path);
      }
    }
    ImGui::SameLine();
  } else {
    ImGui::Dummy(ImVec2(ImGui::GetFrameHeight(), 0));
    ImGui::SameLine();
  }
  const std::string label = path.empty() ? "root" : std::string(action_name(node->action));
  if (ImGui::Selectable(label.c_str(), path == selected_)) selected_ = path;
  ImGui::Unindent(indent);
  ImGui::PopID();
  ImGui::TableNextColumn();
  ImGui::TextUnformatted(pose_text(node->seeker).c_str());
  const auto [cost, under] = cheapest(*node);
  ImGui::TableNextColumn();
  if (under >= 0) ImGui::Text("%.3f", cost);
  ImGui::TableNextColumn();
  if (under >= 0)
    ImGui::TextUnformatted(frame.snapshot.strategies[static_cast<std::size_t>(under)].c_str());
  ImGui::TableNextColumn();
  int caught = 0;
  for (const SubtreeBranch& b : node->strategies) caught += b.caught ? 1 : 0;
  if (caught > 0) ImGui::Text("%d of %d", caught, strategies);
  if (!is_expanded) return;
  if (!d.tree.opened(path)) {
    ImGui::TableNextRow();
    ImGui::TableNextColumn();
    ImGui::Indent(indent + 14.0f);
    ImGui::TextDisabled("asking ...");
    ImGui::Unindent(indent + 14.0f);
    return;
  }
  for (const SubtreeNode* child : d.tree.children(path))
    draw_rows(frame, d, child->path, strategies);
}

// The selected node under every strategy: the hider's predicted pose, the best branch through
// the node (its cost and parts) and that branch's next action.
void DebuggerPanel::draw_node(const Snapshot& s, const SubtreeNode& n) {
  ImGui::Text("node %s: seeker %s%s", path_text(n.path).c_str(), pose_text(n.seeker).c_str(),
              n.chosen ? ", on the chosen branch" : "");
  const ImGuiTableFlags flags =
      ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerV | ImGuiTableFlags_SizingFixedFit;
  if (!ImGui::BeginTable("node", 8, flags)) return;
  for (const char* c : {"strategy", "hider", "C_pi", "value", "cdp", "task", "end", "next"})
    ImGui::TableSetupColumn(c);
  ImGui::TableHeadersRow();
  for (std::size_t i = 0; i < n.strategies.size() && i < s.strategies.size(); ++i) {
    const SubtreeBranch& b = n.strategies[i];
    ImGui::TableNextRow();
    ImGui::TableNextColumn();
    ImGui::PushStyleColor(ImGuiCol_Text,
                          ImGui::ColorConvertU32ToFloat4(strategy_colour(static_cast<int>(i))));
    ImGui::TextUnformatted(s.strategies[i].c_str());
    ImGui::PopStyleColor();
    ImGui::TableNextColumn();
    if (b.ended) {
      ImGui::TextDisabled("ended above (caught)");
      continue;
    }
    ImGui::Text("%s%s", pose_text(b.hider).c_str(), b.caught ? " caught" : "");
    ImGui::TableNextColumn();
    ImGui::Text("%.3f", b.cost);
    ImGui::TableNextColumn();
    ImGui::Text("%.2f", b.best.value);
    ImGui::TableNextColumn();
    ImGui::Text("%d", b.best.cdp_distance);
    ImGui::TableNextColumn();
    ImGui::Text("%d", b.best.task);
    ImGui::TableNextColumn();
    ImGui::Text("%d%s", b.best.end_depth, b.best.caught ? " caught" : "");
    ImGui::TableNextColumn();
    ImGui::TextUnformatted(b.next ? std::string(action_name(*b.next)).c_str() : "-");
  }
  ImGui::EndTable();
}

namespace {

// One side of the what-if: the first action it chose, the strategy and the cost.
void choice_box(const char* title, Action a, const std::string& strategy, double cost) {
  ImGui::BeginGroup();
  ImGui::TextUnformatted(title);
  ImGui::Text("  %s", std::string(action_name(a)).c_str());
  ImGui::Text("  for %s, cost %.3f", strategy.c_str(), cost);
  ImGui::EndGroup();
}

// The server's comparison: each first action under both settings, the parts that differ from
// the other side's marked.
void compare_table(const WhatIfReply& w) {
  const char* parts[] = {"cdp_distance", "task", "cone_steps", "end_depth", "value"};
  const ImGuiTableFlags flags =
      ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerV | ImGuiTableFlags_SizingFixedFit;
  if (!ImGui::BeginTable("compare", 4 + 5, flags)) return;
  for (const char* c : {"action", "scored by", "strategy", "C_pi"}) ImGui::TableSetupColumn(c);
  for (const char* c : {"cdp", "task", "cone", "end", "value"}) ImGui::TableSetupColumn(c);
  ImGui::TableHeadersRow();
  for (const session::WhatIfRow& r : w.compare) {
    const auto differ = parts_that_differ(r.room.parts, r.what_if.parts);
    for (const auto* side : {&r.room, &r.what_if}) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(std::string(action_name(r.action)).c_str());
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(side == &r.room ? "the room" : "the what-if");
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(side->strategy.c_str());
      ImGui::TableNextColumn();
      ImGui::Text("%.3f", side->cost);
      for (const char* part : parts) {
        ImGui::TableNextColumn();
        const bool marked = std::find(differ.begin(), differ.end(), part) != differ.end();
        if (marked) ImGui::PushStyleColor(ImGuiCol_Text, ImGui::ColorConvertU32ToFloat4(kDiffers));
        ImGui::TextUnformatted(part_value_text(part, side->parts).c_str());
        if (marked) ImGui::PopStyleColor();
      }
    }
  }
  ImGui::EndTable();
}

}  // namespace

void DebuggerPanel::draw_what_if(Frame& frame, const DebuggerState& d) {
  ImGui::SetNextItemWidth(118);
  if (ImGui::BeginCombo("method", form_.method.empty() ? "the room's" : form_.method.c_str())) {
    for (const char* m : kMethods)
      if (ImGui::Selectable(*m ? m : "the room's", form_.method == m)) form_.method = m;
    ImGui::EndCombo();
  }
  ImGui::SameLine(0, 24);
  input("horizon", form_.horizon);
  input("lambda_cdp", form_.lambda_cdp);
  ImGui::SameLine(0, 24);
  input("lambda_task", form_.lambda_task);
  input("cone_penalty", form_.cone_penalty);
  ImGui::SameLine(0, 24);
  input("lambda_watch", form_.lambda_watch);
  input("intercept_belief", form_.intercept_belief);
  ImGui::SameLine(0, 24);
  ImGui::TextDisabled("(empty: the room's)");
  std::optional<WhatIfAsk> ask;
  if (ImGui::Button("Plan it so")) {
    const auto read = read_what_if(form_);
    if (const auto* error = std::get_if<std::string>(&read)) {
      what_if_error_ = *error;
    } else {
      what_if_error_.clear();
      ask = std::get<WhatIfAsk>(read);
    }
  }
  ImGui::SameLine();
  if (ImGui::Button("Baseline 2 here")) ask = WhatIfAsk{"distance", {}};
  if (ask) {
    asked_what_if_ = ask;
    frame.requests.push_back(questions_.what_if(step_, ask->method, ask->seeker));
  }
  if (!what_if_error_.empty()) coloured(kError, what_if_error_);
  if (!d.what_if || d.what_if->step != step_ || !asked_what_if_) return;
  const WhatIfReply& w = *d.what_if;
  const std::string label = what_if_label(*asked_what_if_, frame.snapshot.method.value_or(""));
  const auto room_row = std::find_if(w.compare.begin(), w.compare.end(),
                                     [&](const auto& r) { return r.action != w.plan.action; });
  const auto& own = room_row != w.compare.end() ? *room_row : w.compare.front();
  ImGui::Separator();
  choice_box("the room's seeker", own.action, own.room.strategy, own.room.cost);
  ImGui::SameLine(0, 40);
  choice_box(label.c_str(), w.plan.action, w.plan.strategy, w.plan.cost);
  coloured(kDiffers, what_if_sentence(w, label));
  compare_table(w);
}

void DebuggerPanel::draw_breakpoints(Frame& frame, const DebuggerState& d) {
  if (!frame.live) {
    ImGui::TextWrapped("Breakpoints pause a live room; a replay has none.");
    return;
  }
  using session::BreakWhen;
  const BreakWhen whens[] = {BreakWhen::CdpChangedAction, BreakWhen::EntropyBelow,
                             BreakWhen::SeesHiderOnCdp, BreakWhen::OverBudget,
                             BreakWhen::CatchMissed};
  const char* labels[] = {"the CDP term changed the action", "the belief's entropy below (nats)",
                          "the seeker sees the hider on a CDP", "a decision over (ms)",
                          "a predicted catch missed"};
  for (int i = 0; i < 5; ++i) {
    ImGui::Checkbox(labels[i], &break_on_[i]);
    if (i == 1 || i == 3) {
      ImGui::SameLine();
      ImGui::SetNextItemWidth(80);
      ImGui::InputFloat(i == 1 ? "##nats" : "##ms", i == 1 ? &entropy_nats_ : &budget_ms_);
    }
  }
  if (ImGui::Button("Set")) {
    session::Breakpoints b;
    for (int i = 0; i < 5; ++i) {
      if (!break_on_[i]) continue;
      b.set.push_back({whens[i], i == 1 ? entropy_nats_ : (i == 3 ? budget_ms_ : 0.0)});
    }
    frame.requests.push_back(b);
  }
  ImGui::SameLine();
  ImGui::Text("the room's: %zu set", d.breakpoints ? d.breakpoints->set.size() : 0);
  for (auto it = d.breaks.rbegin(); it != d.breaks.rend(); ++it)
    coloured(kDiffers, "break at step " + std::to_string(it->step) + ": " + it->message);
}

void DebuggerPanel::draw_case(Frame& frame, const DebuggerState& d) {
  ImGui::TextWrapped(
      "The decision as a file: the map, the rules, the seeker's settings, the poses and the "
      "belief. cdp-sim plan --case FILE plans it again and prints its tree.");
  if (ImGui::Button("Save this decision"))
    frame.requests.push_back(questions_.decision_case(step_));
  if (d.last_case && d.last_case->id != case_written_id_) {
    case_written_id_ = d.last_case->id;
    const std::string file = case_file_name(frame.snapshot.room, d.last_case->step);
    std::ofstream out(file);
    out << d.last_case->decision_case.dump(1) << "\n";
    case_written_ = out ? "wrote " + file + "; replay it: cdp-sim plan --case " + file
                        : "cannot write " + file + " in the current folder";
  }
  if (!case_written_.empty()) ImGui::TextWrapped("%s", case_written_.c_str());
}

}  // namespace cdp::client
