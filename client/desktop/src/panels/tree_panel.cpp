#include "panels/tree_panel.hpp"

#include <imgui.h>

#include <string>

#include "logic/tree_layout.hpp"
#include "logic/watch_view.hpp"

namespace cdp::client {

namespace {

std::string pose_text(const Pose& p) {
  return std::to_string(p.cell.row) + "," + std::to_string(p.cell.col) + " " +
         std::string(heading_name(p.heading));
}

std::string actions_text(const std::vector<Action>& actions) {
  std::string t;
  for (Action a : actions) t += (t.empty() ? "" : " ") + std::string(action_name(a));
  return t.empty() ? "-" : t;
}

// cdp-watch's columns, after the Eq. 2 parts, only for a plan with watch data.
constexpr int kWatchPartColumns = 3;
constexpr int kObservationColumns = 2;
constexpr ImU32 kWatchedColour = IM_COL32(95, 224, 200, 255);

void setup_watch_part_columns() {
  for (const char* h : {"watch", "entropy", "intercept"}) ImGui::TableSetupColumn(h);
}

void watch_part_cells(const CostParts& p) {
  ImGui::TableNextColumn();
  ImGui::Text("%d", p.watch_steps);
  ImGui::TableNextColumn();
  ImGui::TextUnformatted(milli_nats_text(p.entropy).c_str());
  ImGui::TableNextColumn();
  ImGui::TextUnformatted(p.intercept ? "intercept" : "");
}

void setup_observation_columns() {
  for (const char* h : {"observed", "H after"}) ImGui::TableSetupColumn(h);
}

// The node's predicted observation under the chosen strategy: seen by the seeker, unseen.
void observation_cells(const PlanNodeView& n) {
  ImGui::TableNextColumn();
  if (n.watched) {
    ImGui::PushStyleColor(ImGuiCol_Text, ImGui::ColorConvertU32ToFloat4(kWatchedColour));
    ImGui::TextUnformatted("watched");
    ImGui::PopStyleColor();
  }
  ImGui::TableNextColumn();
  ImGui::TextUnformatted(nats_text(n.entropy_after).c_str());
}

}  // namespace

void TreePanel::draw(Frame& frame, const PanelPlace& place) {
  const Snapshot& s = frame.snapshot;
  place_next_window(place);
  if (!ImGui::Begin("RHP tree")) {
    ImGui::End();
    return;
  }
  if (!s.plan) {
    ImGui::TextWrapped(
        "No plan yet: the seeker plans (RHP) only while it sees the hider; meanwhile it plays "
        "its stored queue or explores. Mode now: %s.",
        s.inspect ? s.inspect->mode.c_str() : "-");
    ImGui::End();
    return;
  }
  const PlanView& p = *s.plan;
  const TreeLayout layout(p);
  if (shown_plan_step != s.plan_step) {  // a new plan: start from its chosen path
    expanded = layout.default_expanded();
    selected = layout.chosen_path().empty() ? 0 : layout.chosen_path().back();
    shown_plan_step = s.plan_step;
  }
  const bool stale = s.inspect && s.plan_step != s.inspect->step;
  ImGui::Text("plan of step %d%s: %s for strategy %s, cost %.3f, %lld expanded", s.plan_step,
              stale ? " (the latest; this step did not plan)" : "",
              std::string(action_name(p.action)).c_str(), p.strategy.c_str(), p.cost, p.expanded);
  ImGui::Text("queue: %s", actions_text(p.queue).c_str());
  if (ImGui::SmallButton("chosen path only")) expanded = layout.default_expanded();
  ImGui::SameLine();
  if (ImGui::SmallButton("expand all")) {
    expanded.clear();
    for (int i = 0; i < layout.size(); ++i) expanded.insert(i);
  }
  ImGui::SameLine();
  if (ImGui::SmallButton("collapse all")) expanded.clear();
  const bool watch = shows_watch(p, s.method);

  if (ImGui::CollapsingHeader("C_pi per strategy", ImGuiTreeNodeFlags_DefaultOpen) &&
      ImGui::BeginTable(
          "strategies", 7 + (watch ? kWatchPartColumns : 0),
          ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerV | ImGuiTableFlags_SizingFixedFit)) {
    for (const char* h : {"strategy", "C_pi", "value", "cdp dist", "task", "end depth"})
      ImGui::TableSetupColumn(h);
    if (watch) setup_watch_part_columns();
    ImGui::TableSetupColumn("best branch");
    ImGui::TableHeadersRow();
    for (std::size_t i = 0; i < p.strategies.size(); ++i) {
      const auto& st = p.strategies[i];
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::PushStyleColor(ImGuiCol_Text,
                            ImGui::ColorConvertU32ToFloat4(strategy_colour(static_cast<int>(i))));
      ImGui::Text("%s%s", st.strategy.c_str(), st.strategy == p.strategy ? " *" : "");
      ImGui::PopStyleColor();
      ImGui::TableNextColumn();
      ImGui::Text("%.3f", st.cost);
      ImGui::TableNextColumn();
      ImGui::Text("%.2f", st.parts.value);
      ImGui::TableNextColumn();
      ImGui::Text("%d", st.parts.cdp_distance);
      ImGui::TableNextColumn();
      ImGui::Text("%d", st.parts.task);
      ImGui::TableNextColumn();
      ImGui::Text("%d%s", st.parts.end_depth, st.parts.caught ? " caught" : "");
      if (watch) watch_part_cells(st.parts);
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(actions_text(st.actions).c_str());
    }
    ImGui::EndTable();
  }

  const int n = static_cast<int>(s.strategies.size());
  const int columns = 7 + (watch ? kWatchPartColumns + kObservationColumns : 0) + n;
  const ImGuiTableFlags flags = ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerV |
                                ImGuiTableFlags_ScrollY | ImGuiTableFlags_ScrollX |
                                ImGuiTableFlags_SizingFixedFit;
  if (ImGui::BeginTable("tree", columns, flags, ImVec2(0, ImGui::GetContentRegionAvail().y))) {
    ImGui::TableSetupScrollFreeze(1, 1);
    for (const char* h : {"node", "seeker", "cost", "value", "cdp", "task", "cone"})
      ImGui::TableSetupColumn(h);
    if (watch) {
      setup_watch_part_columns();
      setup_observation_columns();
    }
    for (int i = 0; i < n; ++i)
      ImGui::TableSetupColumn(("hider | " + s.strategies[static_cast<std::size_t>(i)]).c_str());
    ImGui::TableHeadersRow();
    for (const TreeRow& row : layout.rows(expanded)) {
      const PlanNodeView& node = p.tree[static_cast<std::size_t>(row.node)];
      ImGui::TableNextRow();
      if (row.chosen) ImGui::TableSetBgColor(ImGuiTableBgTarget_RowBg1, IM_COL32(200, 60, 60, 70));
      ImGui::TableNextColumn();
      ImGui::PushID(row.node);
      ImGui::Indent(static_cast<float>(row.depth) * 14.0f);
      if (row.has_children) {
        if (ImGui::ArrowButton("toggle", row.expanded ? ImGuiDir_Down : ImGuiDir_Right)) {
          if (row.expanded)
            expanded.erase(row.node);
          else
            expanded.insert(row.node);
        }
        ImGui::SameLine();
      } else {
        ImGui::Dummy(ImVec2(ImGui::GetFrameHeight(), 0));
        ImGui::SameLine();
      }
      const std::string label = row.node == 0 ? std::string("root")
                                              : "d" + std::to_string(node.depth) + " " +
                                                    std::string(action_name(node.action));
      if (ImGui::Selectable(label.c_str(), selected == row.node)) selected = row.node;
      ImGui::Unindent(static_cast<float>(row.depth) * 14.0f);
      ImGui::PopID();
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(pose_text(node.seeker).c_str());
      ImGui::TableNextColumn();
      ImGui::Text("%.3f", node.cost);
      ImGui::TableNextColumn();
      ImGui::Text("%.2f", node.parts.value);
      ImGui::TableNextColumn();
      ImGui::Text("%d", node.parts.cdp_distance);
      ImGui::TableNextColumn();
      ImGui::Text("%d%s", node.parts.task, node.parts.caught ? " caught" : "");
      ImGui::TableNextColumn();
      ImGui::Text("%d", node.parts.cone_steps);
      if (watch) {
        watch_part_cells(node.parts);
        observation_cells(node);
      }
      for (int i = 0; i < n; ++i) {
        ImGui::TableNextColumn();
        if (static_cast<std::size_t>(i) < node.hider.size()) {
          // The predicted move: from the parent's predicted pose to this one.
          const Pose& now = node.hider[static_cast<std::size_t>(i)];
          std::string text = pose_text(now);
          if (node.parent >= 0) {
            const Pose& before =
                p.tree[static_cast<std::size_t>(node.parent)].hider[static_cast<std::size_t>(i)];
            const int dr = now.cell.row - before.cell.row, dc = now.cell.col - before.cell.col;
            std::string move = "stay";
            for (Action a : kAllActions) {
              if (!is_move(a)) continue;
              const Offset o = heading_offset(action_heading(a));
              if (o.drow == dr && o.dcol == dc) move = std::string(action_name(a));
            }
            text = move + " -> " + text;
          }
          ImGui::TextUnformatted(text.c_str());
        }
      }
    }
    ImGui::EndTable();
  }
  ImGui::End();
}

}  // namespace cdp::client
