#include "panels/map_panel.hpp"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <string>

#include "logic/heatmap.hpp"
#include "logic/plan_marks.hpp"

namespace cdp::client {

namespace {

struct Grid2Screen {
  ImVec2 origin;
  float cell = 10;
  ImVec2 centre(const Cell& c) const {
    return {origin.x + (static_cast<float>(c.col) + 0.5f) * cell,
            origin.y + (static_cast<float>(c.row) + 0.5f) * cell};
  }
  ImVec2 corner(int row, int col) const {
    return {origin.x + static_cast<float>(col) * cell, origin.y + static_cast<float>(row) * cell};
  }
};

ImVec2 heading_vector(Heading h) {
  const double a = heading_degrees(h) * std::numbers::pi / 180.0;
  return {static_cast<float>(std::cos(a)), static_cast<float>(-std::sin(a))};
}

void draw_cone(ImDrawList* dl, const Grid2Screen& g, const Pose& p, const FieldOfView& fov,
               ImU32 colour) {
  const double a = heading_degrees(p.heading) * std::numbers::pi / 180.0;
  const double half = std::min(fov.angle_degrees, 360.0) * std::numbers::pi / 360.0;
  const ImVec2 c = g.centre(p.cell);
  const float r = static_cast<float>(fov.range_cells) * g.cell;
  // Screen angles run clockwise (y down): the engine's counter-clockwise angle a is -a here.
  dl->PathLineTo(c);
  dl->PathArcTo(c, r, static_cast<float>(-a - half), static_cast<float>(-a + half), 32);
  dl->PathFillConvex(colour);
}

// An agent as a disc with its heading, its name above or below it (label_sides: never over the
// other's). `scale` < 1 draws it smaller, on top of the other at a catch.
void draw_agent(ImDrawList* dl, const Grid2Screen& g, const Pose& p, const Rgba& colour,
                const std::string& label, bool below, float scale = 1.0f) {
  const ImVec2 c = g.centre(p.cell);
  const float r = std::max(3.0f, g.cell * 0.42f * scale);
  dl->AddCircleFilled(c, r, packed(colour), 20);
  dl->AddCircle(c, r, IM_COL32(20, 20, 20, 255), 20, 1.5f);
  const ImVec2 v = heading_vector(p.heading);
  dl->AddLine(c, ImVec2(c.x + v.x * r * 1.6f, c.y + v.y * r * 1.6f), IM_COL32(20, 20, 20, 255),
              2.5f);
  const ImVec2 ts = ImGui::CalcTextSize(label.c_str());
  const float y = below ? c.y + g.cell * 0.5f + 1 : c.y - g.cell * 0.5f - ts.y - 1;
  dl->AddRectFilled(ImVec2(c.x - ts.x / 2 - 2, y), ImVec2(c.x + ts.x / 2 + 2, y + ts.y),
                    IM_COL32(0, 0, 0, 160), 3);
  dl->AddText(ImVec2(c.x - ts.x / 2, y), IM_COL32(255, 255, 255, 255), label.c_str());
}

// Both agents, the hider last and smaller when they share a cell (a catch), so both show.
void draw_agents(ImDrawList* dl, const Grid2Screen& g, const Pose& hider,
                 const std::optional<Pose>& seeker, Role role) {
  const Style& st = style();
  // The hider's own map says "you" and "robot"; a spectator watches "the hider".
  const bool inspector = role == Role::Inspector;
  const std::string hider_name = role == Role::Hider ? st.hider.name : "hider";
  const std::string seeker_name = inspector ? "seeker" : st.seeker.name;
  if (!seeker) return draw_agent(dl, g, hider, st.hider.colour, hider_name, false);
  const LabelSides sides = label_sides(hider.cell, seeker->cell);
  draw_agent(dl, g, *seeker, st.seeker.colour, seeker_name, sides.seeker_below);
  draw_agent(dl, g, hider, st.hider.colour, hider_name, sides.hider_below,
             hider.cell == seeker->cell ? 0.6f : 1.0f);
}

// One icon per object, where the cells are big enough to read it.
void draw_icons(ImDrawList* dl, const Grid2Screen& g, const Snapshot& s) {
  const MapLayout& map = *s.map;
  if (g.cell < 10) return;
  std::map<char, ObjectStyle> styles;
  for (const IconPlace& p :
       icon_places(map.rows, map.cols, [&](Cell c) { return s.symbol_at(c); })) {
    auto [it, fresh] = styles.try_emplace(p.symbol);
    if (fresh) it->second = symbol_style(style(), &map, p.symbol);
    draw_shapes(dl, it->second.icon, g.corner(p.cell.row, p.cell.col), ImVec2(g.cell, g.cell),
                style().icon_ink);
  }
}

// The legend's entries: each kind of object on the map, then the agents and the spot to reach.
struct LegendEntry {
  std::string name;
  Rgba colour;
  Drawing icon;
};
std::vector<LegendEntry> legend_entries(const Snapshot& s, bool inspector) {
  std::vector<LegendEntry> out;
  for (const auto& [symbol, meaning] : s.map->legend) {
    if (symbol == '.' || symbol == '#') continue;
    ObjectStyle o = symbol_style(style(), &*s.map, symbol);
    out.push_back({o.name, o.colour, std::move(o.icon)});
  }
  out.push_back({s.role == Role::Hider ? style().hider.name : "hider", style().hider.colour, {}});
  out.push_back({inspector ? "seeker" : style().seeker.name, style().seeker.colour, {}});
  if (s.your_strategy) out.push_back({"your spot: " + *s.your_strategy, style().target_spot, {}});
  return out;
}

float entry_width(const LegendEntry& e) {
  return ImGui::GetTextLineHeight() + 4 + ImGui::CalcTextSize(e.name.c_str()).x + 14;
}

// How many lines the legend takes in `width`, to keep room for it under the map.
int legend_lines(const Snapshot& s, float width) {
  int lines = 1;
  float x = ImGui::CalcTextSize("On the map: ").x;
  for (const LegendEntry& e : legend_entries(s, s.role == Role::Inspector)) {
    x += entry_width(e);
    if (x > width) lines += 1, x = entry_width(e);
  }
  return lines;
}

// The legend under the map: each kind of object on it with its colour and icon, then the marks.
void draw_legend(const Snapshot& s, bool inspector) {
  const float box = ImGui::GetTextLineHeight();
  const float right = ImGui::GetCursorScreenPos().x + ImGui::GetContentRegionAvail().x;
  ImGui::TextUnformatted(inspector ? "Key:" : "On the map:");
  for (const LegendEntry& e : legend_entries(s, inspector)) {
    if (ImGui::GetItemRectMax().x + entry_width(e) < right) ImGui::SameLine();
    const ImVec2 at = ImGui::GetCursorScreenPos();
    ImDrawList* dl = ImGui::GetWindowDrawList();
    dl->AddRectFilled(at, ImVec2(at.x + box, at.y + box), packed(e.colour), 2);
    draw_shapes(dl, e.icon, at, ImVec2(box, box), style().icon_ink);
    ImGui::Dummy(ImVec2(box, box));
    ImGui::SameLine(0, 4);
    ImGui::TextUnformatted(e.name.c_str());
  }
}

}  // namespace

void MapPanel::draw(Frame& frame, const PanelPlace& place) {
  const Snapshot& s = frame.snapshot;
  place_next_window(place);
  if (!ImGui::Begin("Map")) {
    ImGui::End();
    return;
  }
  if (!s.map) {
    ImGui::TextWrapped("No map yet: %s", s.connection.c_str());
    ImGui::End();
    return;
  }
  const MapLayout& map = *s.map;
  const bool inspector = s.role == Role::Inspector;
  if (inspector) {
    ImGui::Checkbox("CDP heatmap", &show_heatmap);
    ImGui::SameLine();
    ImGui::Checkbox("plan", &show_plan);
    ImGui::SameLine();
  }
  ImGui::Checkbox("cones", &show_cones);
  ImGui::SameLine();
  ImGui::TextDisabled("%s, %d x %d", map.name.c_str(), map.rows, map.cols);

  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const float legend_h =
      ImGui::GetTextLineHeightWithSpacing() * static_cast<float>(legend_lines(s, avail.x) + 2);
  const float cell =
      std::max(2.0f, std::floor(std::min(avail.x / static_cast<float>(map.cols),
                                         (avail.y - legend_h) / static_cast<float>(map.rows))));
  Grid2Screen g{ImGui::GetCursorScreenPos(), cell};
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 size(cell * static_cast<float>(map.cols), cell * static_cast<float>(map.rows));
  ImGui::InvisibleButton("map-canvas", size);
  const bool hovered = ImGui::IsItemHovered();

  // The layout (or, for a hider without it, what it has seen).
  for (int r = 0; r < map.rows; ++r) {
    for (int c = 0; c < map.cols; ++c) {
      dl->AddRectFilled(g.corner(r, c), g.corner(r + 1, c + 1),
                        symbol_colour(&map, s.symbol_at({r, c})));
    }
  }
  // The hider's cone as the server sent it (hider, spectator): the cells it sees.
  if (s.state && show_cones) {
    for (const Cell& v : s.state->view)
      dl->AddRectFilled(g.corner(v.row, v.col), g.corner(v.row + 1, v.col + 1),
                        packed(style().hider.colour, 1.0f, 70));
  }
  // The heatmap.
  if (inspector && show_heatmap && s.cdp) {
    int top = 1;
    for (const auto& [c, d] : s.cdp->divergence) top = std::max(top, d);
    for (const auto& [c, d] : s.cdp->divergence) {
      const Rgba col = heat_colour(d, top, s.cdp->theta);
      if (col.a)
        dl->AddRectFilled(g.corner(c.row, c.col), g.corner(c.row + 1, c.col + 1), pack(col));
    }
    for (const Cell& c : s.cdp->critical)
      dl->AddRect(g.corner(c.row, c.col), g.corner(c.row + 1, c.col + 1), IM_COL32(120, 0, 0, 255),
                  0, 0, 1.5f);
  }
  // Grid lines, light, only when the cells are big enough to tell apart.
  if (cell >= 8) {
    for (int r = 0; r <= map.rows; ++r)
      dl->AddLine(g.corner(r, 0), g.corner(r, map.cols), IM_COL32(0, 0, 0, 30));
    for (int c = 0; c <= map.cols; ++c)
      dl->AddLine(g.corner(0, c), g.corner(map.rows, c), IM_COL32(0, 0, 0, 30));
  }
  draw_icons(dl, g, s);
  // Hiding spots, numbered as the strategies are.
  for (std::size_t i = 0; i < map.hiding_spots.size(); ++i) {
    const ImVec2 c = g.centre(map.hiding_spots[i].cell);
    const bool asked = (s.hider_strategy && *s.hider_strategy == map.hiding_spots[i].name) ||
                       (s.your_strategy && *s.your_strategy == map.hiding_spots[i].name);
    const ImVec2 a = g.corner(map.hiding_spots[i].cell.row, map.hiding_spots[i].cell.col);
    if (asked)  // the spot to reach stands out: its cell filled, outlined, named (the hider's)
      dl->AddRectFilled(a, ImVec2(a.x + cell, a.y + cell), packed(style().target_spot, 1.0f, 200));
    dl->AddCircleFilled(c, cell * 0.3f, packed(asked ? style().target_spot : style().hiding_spot),
                        12);
    dl->AddCircle(c, cell * 0.3f, IM_COL32(20, 20, 20, 200), 12, 1.0f);
    const std::string n = std::to_string(i);
    const ImVec2 ts = ImGui::CalcTextSize(n.c_str());
    dl->AddText(ImVec2(c.x - ts.x / 2, c.y - ts.y / 2), IM_COL32(0, 0, 0, 255), n.c_str());
  }

  const FieldOfView& fov = map.field_of_view;
  if (inspector && s.inspect) {
    const InspectMessage& in = *s.inspect;
    if (show_cones) {
      draw_cone(dl, g, in.hider, fov, packed(style().hider.colour, 1.0f, 60));
      draw_cone(dl, g, in.seeker, fov, packed(style().seeker.colour, 1.0f, 60));
    }
    if (show_plan && s.plan && !s.plan->tree.empty()) {
      const PlanView& p = *s.plan;
      int chosen = 0;
      for (std::size_t i = 0; i < s.strategies.size(); ++i)
        if (s.strategies[i] == p.strategy) chosen = static_cast<int>(i);
      // The chosen path through the tree: the seeker's planned poses and the hider's predicted
      // ones under the plan's strategy.
      std::vector<ImVec2> seeker_path, hider_path;
      int node = 0;
      for (;;) {
        const auto& n = p.tree[static_cast<std::size_t>(node)];
        seeker_path.push_back(g.centre(n.seeker.cell));
        if (static_cast<std::size_t>(chosen) < n.hider.size())
          hider_path.push_back(g.centre(n.hider[static_cast<std::size_t>(chosen)].cell));
        int next = -1;
        for (std::size_t i = 0; i < p.tree.size(); ++i)
          if (p.tree[i].parent == node && p.tree[i].chosen) next = static_cast<int>(i);
        if (next < 0) break;
        node = next;
      }
      const bool stale = s.plan_step != in.step;
      const int alpha = stale ? 110 : 255;
      dl->AddPolyline(seeker_path.data(), static_cast<int>(seeker_path.size()),
                      packed(style().seeker.colour, 0.8f, alpha), 0, 3.0f);
      dl->AddPolyline(hider_path.data(), static_cast<int>(hider_path.size()),
                      packed(style().hider.colour, 0.8f, alpha), 0, 3.0f);
      for (const ImVec2& v : seeker_path)
        dl->AddCircleFilled(v, cell * 0.15f, packed(style().seeker.colour, 0.8f, alpha));
      for (const ImVec2& v : hider_path)
        dl->AddCircleFilled(v, cell * 0.15f, packed(style().hider.colour, 0.8f, alpha));
      for (const Cell& c : p.critical_in_radius)
        dl->AddCircle(g.centre(c), cell * 0.45f, IM_COL32(255, 255, 255, alpha), 16, 2.0f);
    }
    draw_agents(dl, g, in.hider, in.seeker, s.role);
  } else if (s.state) {
    draw_agents(dl, g, s.state->hider, s.state->seeker, s.role);
  }

  if (hovered) {
    const ImVec2 m = ImGui::GetMousePos();
    const Cell c{static_cast<int>((m.y - g.origin.y) / cell),
                 static_cast<int>((m.x - g.origin.x) / cell)};
    if (s.on_map(c)) {
      ImGui::BeginTooltip();
      ImGui::Text("[%d, %d] '%c'", c.row, c.col, s.symbol_at(c));
      for (const auto& [legend_symbol, meaning] : map.legend)
        if (legend_symbol == s.symbol_at(c)) ImGui::Text("%s", meaning.c_str());
      if (s.cdp) {
        for (const auto& [dc, d] : s.cdp->divergence)
          if (dc == c)
            ImGui::Text("strategy divergence %d%s", d, d >= s.cdp->theta ? " (a CDP)" : "");
      }
      for (std::size_t i = 0; i < map.hiding_spots.size(); ++i)
        if (map.hiding_spots[i].cell == c)
          ImGui::Text("spot %zu: %s", i, map.hiding_spots[i].name.c_str());
      ImGui::EndTooltip();
    }
  }
  draw_legend(s, inspector);
  ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
  ImGui::TextWrapped("%s", inspector ? "numbers: the hiding spots (green: the one asked); heat: "
                                       "strategy divergence, CDPs outlined; lines: planned "
                                       "seeker, predicted hider"
                                     : "the robot shows only when you see it; tinted: your cone");
  ImGui::PopStyleColor();
  ImGui::End();
}

}  // namespace cdp::client
