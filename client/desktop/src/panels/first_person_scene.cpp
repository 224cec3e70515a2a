#include "panels/first_person_scene.hpp"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "logic/first_person.hpp"

namespace cdp::client {

namespace {

// Where the view is on screen and how the image plane maps onto it.
struct Screen {
  ImVec2 o, size;
  float mid = 0;    // the horizon: the eye is at half a wall's height
  float focal = 1;  // pixels per unit of left / depth, and of height / depth: one projection
  int columns = 0;
  float col_w = 1;
  Camera cam;
  std::vector<RayHit> hits;
  std::vector<RayHit> walls;  // each column's wall behind what it hit (cast_walls)

  float x_at(double screen_x) const { return o.x + size.x * static_cast<float>(screen_x); }
  ImVec2 floor_point(double depth, double left) const {
    return {x_at(cam.screen_x(depth, left)), mid + focal * 0.5f / static_cast<float>(depth)};
  }
  float wall_height(double depth) const { return focal / static_cast<float>(depth); }
  // The depth of what column x (screen pixels) hits; infinite where its ray ran out of range.
  double depth_at(float x) const {
    const int i = static_cast<int>(std::floor((x - o.x) / col_w));
    if (i < 0 || i >= columns) return 0;
    const RayHit& h = hits[static_cast<std::size_t>(i)];
    return h.hit ? h.distance : 1e30;
  }
};

Screen make_screen(const Snapshot& s, const ImVec2& o, const ImVec2& size) {
  Screen v;
  v.o = o;
  v.size = size;
  v.mid = o.y + size.y / 2;
  const FieldOfView& fov = s.map->field_of_view;
  v.cam = camera(s.state->hider, fov);
  // As the web's: the plane's half-width across the screen's, and the same scale upwards.
  v.focal = size.x / (2.0f * static_cast<float>(v.cam.half_tan));
  v.columns = std::clamp(static_cast<int>(size.x / 2), 16, 1024);
  v.col_w = size.x / static_cast<float>(v.columns);
  const SymbolAt at = [&](Cell c) { return s.symbol_at(c); };
  v.hits = cast_view(at, s.state->hider, fov, v.columns);
  v.walls = cast_walls(at, s.state->hider, fov, v.columns);
  return v;
}

std::string display_name(const Snapshot& s, char symbol) {
  return symbol_style(style(), &*s.map, symbol).name;
}

// Text with a dark backing, legible over any wall: `align` 0 left, 0.5 centred, 1 right of x.
void backed_text(ImDrawList* dl, ImFont* font, float px, ImVec2 at, float align, ImU32 colour,
                 const std::string& text) {
  const ImVec2 ts = font->CalcTextSizeA(px, 1e9f, 0, text.c_str());
  at.x -= ts.x * align;
  dl->AddRectFilled(ImVec2(at.x - 6, at.y - 3), ImVec2(at.x + ts.x + 6, at.y + ts.y + 3),
                    IM_COL32(0, 0, 0, 170), 4);
  dl->AddText(font, px, at, colour, text.c_str());
}

// The floor: each cell within the cone's range a tile, lit where the hider's cone reaches, dim
// where its sight is blocked, the spot to reach in its colour; dark beyond the range.
void draw_floor(ImDrawList* dl, const Snapshot& s, const Screen& v, std::optional<Cell> target) {
  const auto& fp = style().first_person;
  dl->AddRectFilledMultiColor(v.o, ImVec2(v.o.x + v.size.x, v.mid), packed(fp.ceiling),
                              packed(fp.ceiling), packed(fp.ceiling, 0.6f),
                              packed(fp.ceiling, 0.6f));
  dl->AddRectFilled(ImVec2(v.o.x, v.mid), ImVec2(v.o.x + v.size.x, v.o.y + v.size.y),
                    packed(fp.beyond_range));
  const MapLayout& map = *s.map;
  std::vector<char> lit(static_cast<std::size_t>(map.rows * map.cols), 0);
  for (const Cell& c : s.state->view)
    if (s.on_map(c)) lit[static_cast<std::size_t>(c.row * map.cols + c.col)] = 1;
  const double range = map.field_of_view.range_cells;
  const Cell eye = s.state->hider.cell;
  const int reach = static_cast<int>(std::ceil(range)) + 1;
  for (int r = eye.row - reach; r <= eye.row + reach; ++r) {
    for (int c = eye.col - reach; c <= eye.col + reach; ++c) {
      if (!s.on_map({r, c}) || s.symbol_at({r, c}) != '.') continue;
      const double dist = std::hypot(c - eye.col, r - eye.row);
      if (dist > range) continue;
      const auto poly =
          clip_in_front({{c, r}, {c + 1, r}, {c + 1, r + 1}, {c, r + 1}}, v.cam, 0.05);
      if (poly.size() < 3) continue;
      std::vector<ImVec2> pts;
      for (const auto& [depth, left] : poly) pts.push_back(v.floor_point(depth, left));
      const bool is_target = target && *target == Cell{r, c};
      const bool in_view = lit[static_cast<std::size_t>(r * map.cols + c)] != 0;
      const Rgba& colour = is_target ? style().target_spot : in_view ? fp.floor_lit : fp.floor_dim;
      const float k = static_cast<float>(1.0 - 0.55 * dist / range);
      dl->AddConvexPolyFilled(pts.data(), static_cast<int>(pts.size()), packed(colour, k));
      const double centre_depth = std::max(0.3, v.cam.depth(c + 0.5, r + 0.5));
      const float seam = std::clamp(
          static_cast<float>(fp.tile_seam.width) * v.focal / static_cast<float>(centre_depth), 1.0f,
          4.0f);
      dl->AddPolyline(pts.data(), static_cast<int>(pts.size()),
                      packed(colour, k * static_cast<float>(fp.tile_seam.shade)),
                      ImDrawFlags_Closed, seam);
    }
  }
}

// The screen rows a face at `depth` spans, from its top to the floor: a wall the whole height,
// an object first_person.object_height of it.
std::pair<float, float> face_span(const Screen& v, double depth, bool wall) {
  const float height = std::min(v.size.y * 4, v.wall_height(depth));
  const float share = wall ? 1.0f : static_cast<float>(style().first_person.object_height);
  const float bottom = v.mid + height * 0.5f;
  return {bottom - height * share, bottom};
}

// One column's face, shaded by its side and distance, darker on a cell's edge (the seams, so
// that a long wall's steps can be counted).
void draw_face(ImDrawList* dl, const Screen& v, int i, const RayHit& h, const Rgba& colour) {
  const auto& fp = style().first_person;
  const bool seam = std::min(h.along, 1 - h.along) < fp.wall_seam.width;
  const float f = static_cast<float>((h.vertical_face ? fp.side_face_shade : 1.0) *
                                     (seam ? fp.wall_seam.shade : 1.0)) /
                  (1.0f + 0.18f * static_cast<float>(h.distance));
  const auto [top, bottom] = face_span(v, h.distance, h.symbol == '#');
  const float x0 = v.o.x + static_cast<float>(i) * v.col_w;
  dl->AddRectFilled(ImVec2(x0, top), ImVec2(x0 + v.col_w + 0.5f, bottom), packed(colour, f, 255));
}

// Walls and objects a column at a time; over an object, the wall behind it.
void draw_walls(ImDrawList* dl, const Snapshot& s, const Screen& v) {
  std::map<char, Rgba> colours;  // one look-up per symbol, not per column
  auto colour = [&](char symbol) -> const Rgba& {
    auto [it, fresh] = colours.try_emplace(symbol);
    if (fresh) it->second = symbol_style(style(), &*s.map, symbol).colour;
    return it->second;
  };
  for (int i = 0; i < v.columns; ++i) {
    const RayHit& h = v.hits[static_cast<std::size_t>(i)];
    if (!h.hit) continue;
    const RayHit& behind = v.walls[static_cast<std::size_t>(i)];
    if (h.symbol != '#' && behind.hit && behind.symbol == '#')
      draw_face(dl, v, i, behind, colour('#'));
    draw_face(dl, v, i, h, colour(h.symbol));
  }
}

// Each object in view named over the columns that see it: a participant told to hide behind the
// desk must know which block is the desk.
void label_objects(ImDrawList* dl, const Snapshot& s, const Screen& v) {
  const float share = static_cast<float>(style().first_person.object_height);
  for (const ObjectRun& run : object_runs(v.hits)) {
    const std::string name = display_name(s, run.symbol);
    const float width = static_cast<float>(run.last - run.first + 1) * v.col_w;
    const ImVec2 text = ImGui::CalcTextSize(name.c_str());
    if (text.x > width + 24) continue;  // too narrow a sliver to name
    const float cx = v.o.x + (static_cast<float>(run.first) * v.col_w + width / 2);
    const float x = std::clamp(cx - text.x / 2, v.o.x + 2, v.o.x + v.size.x - text.x - 2);
    const float h = std::min(v.size.y * 4, v.wall_height(run.nearest));
    const float y = std::max(v.o.y + 2, v.mid + h * (0.5f - share / 2) - text.y / 2);
    dl->AddText(ImVec2(x + 1, y + 1), IM_COL32(0, 0, 0, 200), name.c_str());
    dl->AddText(ImVec2(x, y), IM_COL32(255, 255, 255, 255), name.c_str());
  }
}

// The spot to reach, named above its tile when the tile's centre is in view and not behind a
// nearer wall.
void label_target(ImDrawList* dl, const Snapshot& s, const Screen& v, std::optional<Cell> target) {
  if (!target || *target == s.state->hider.cell) return;
  const double depth = v.cam.depth(target->col + 0.5, target->row + 0.5);
  const double left = v.cam.left(target->col + 0.5, target->row + 0.5);
  if (depth < 0.3 || depth > s.map->field_of_view.range_cells) return;
  const double x = v.cam.screen_x(depth, left);
  if (x < 0 || x > 1 || v.depth_at(v.x_at(x)) < depth) return;
  const ImVec2 at = v.floor_point(depth, left);
  ImFont* bold = bold_font();
  backed_text(dl, bold, bold->FontSize, ImVec2(at.x, at.y - bold->FontSize - 10), 0.5f,
              packed(style().target_spot), "your spot: " + *s.your_strategy);
}

// Does the robot at `seeker` face the viewer at `viewer`?
bool faces(const Pose& seeker, const Cell& viewer) {
  const Offset d = heading_offset(seeker.heading);
  return d.drow * (viewer.row - seeker.cell.row) + d.dcol * (viewer.col - seeker.cell.col) > 0;
}

// The robot close up, standing in front of the hider: a catch, when the two share a cell.
void draw_robot_close(ImDrawList* dl, const Screen& v) {
  const float h = v.size.y * 0.92f;
  const ImVec2 corner(v.o.x + v.size.x / 2 - h / 2, v.o.y + v.size.y - h);
  draw_shapes(dl, style().robot.parts, corner, ImVec2(h, h), style().seeker.colour, true);
}

// The robot standing on its cell, hidden where a wall or an object is nearer. The server says
// whether it is in view (its cone test, on cell centres); the picture keeps it whole inside the
// view even when its cell's centre is at the cone's edge, rather than cut it off.
void draw_robot(ImDrawList* dl, const Snapshot& s, const Screen& v) {
  if (!s.state->seeker) return;
  const Pose& robot = *s.state->seeker;
  if (robot.cell == s.state->hider.cell) return draw_robot_close(dl, v);
  const double x = robot.cell.col + 0.5, y = robot.cell.row + 0.5;
  const double depth = std::max(0.3, v.cam.depth(x, y));
  const float box =
      std::min(v.size.y * 1.5f, static_cast<float>(style().robot.height) * v.wall_height(depth));
  const float bottom = v.mid + v.focal * 0.5f / static_cast<float>(depth);
  const float centre = v.x_at(std::clamp(v.cam.screen_x(depth, v.cam.left(x, y)), 0.0, 1.0));
  const float left = std::clamp(centre - box / 2, v.o.x, std::max(v.o.x, v.o.x + v.size.x - box));
  const int first = static_cast<int>(std::floor((left - v.o.x) / v.col_w));
  const int last = static_cast<int>(std::floor((left + box - v.o.x) / v.col_w));
  const auto runs = sprite_runs(v.hits, v.walls, depth, first, last);
  const bool facing = faces(robot, s.state->hider.cell);
  for (const SpriteRun& run : runs) {
    // Behind a nearer object, only what rises above the object's top shows.
    const float clip_bottom =
        run.object_in_front ? face_span(v, *run.object_in_front, false).first : v.o.y + v.size.y;
    dl->PushClipRect(ImVec2(v.o.x + static_cast<float>(run.first) * v.col_w, v.o.y),
                     ImVec2(v.o.x + static_cast<float>(run.last + 1) * v.col_w, clip_bottom), true);
    draw_shapes(dl, style().robot.parts, ImVec2(left, bottom - box), ImVec2(box, box),
                style().seeker.colour, facing);
    dl->PopClipRect();
  }
  if (runs.empty()) return;
  // The participant's word for it, kept whole inside the view.
  const char* name = style().seeker.name.c_str();
  const float tw = ImGui::CalcTextSize(name).x;
  const float tx = std::clamp(left + box / 2 - tw / 2, v.o.x + 2, v.o.x + v.size.x - tw - 2);
  const float ty = std::max(v.o.y + 2, bottom - box - ImGui::GetTextLineHeight() - 4);
  dl->AddText(ImVec2(tx, ty), IM_COL32(255, 255, 255, 255), name);
}

// Facing a wall, the view is one slab: say what lies to the left and the right.
void draw_side_hints(ImDrawList* dl, const Snapshot& s, const Screen& v) {
  if (!view_blocked(v.hits)) return;
  const SideLooks looks =
      side_looks([&](Cell c) { return s.symbol_at(c); }, s.state->hider, s.map->field_of_view);
  auto name_of = [&](char symbol) { return display_name(s, symbol); };
  ImFont* bold = bold_font();
  const float y = v.mid - bold->FontSize / 2;
  const ImU32 white = IM_COL32(255, 255, 255, 255);
  backed_text(dl, bold, bold->FontSize, ImVec2(v.o.x + 12, y), 0, white,
              "\u2190 left: " + side_text(looks.left, name_of));
  backed_text(dl, bold, bold->FontSize, ImVec2(v.o.x + v.size.x - 12, y), 1, white,
              "right: " + side_text(looks.right, name_of) + " \u2192");
}

// The end of the game over the view, and the spot reached while the game goes on.
void draw_end_or_spot(ImDrawList* dl, const Snapshot& s, const Screen& v,
                      std::optional<Cell> target) {
  ImFont* bold = bold_font();
  const float cx = v.o.x + v.size.x / 2;
  const bool self = s.role == Role::Hider;
  if (s.end) {
    const EndMessage& e = *s.end;
    const bool caught = e.outcome == "caught", escaped = e.outcome == "escaped";
    const std::string steps = std::to_string(e.step);
    const std::string title = caught    ? "Caught at step " + steps
                              : escaped ? "Escaped!"
                                        : "Game abandoned";
    const std::string who = self ? "You were" : "The hider was";
    const std::string text = caught    ? who + " caught by the robot after " + steps + " steps."
                             : escaped ? who + " not caught in " + steps + " steps."
                                       : "The hider left and did not come back in time.";
    const Rgba& colour = caught    ? style().caught
                         : escaped ? style().escaped
                                   : style().unknown.colour;
    const float big = bold->FontSize * 1.6f;
    const float top = v.o.y + v.size.y * 0.32f;
    dl->AddRectFilled(ImVec2(cx - 260, top - 18), ImVec2(cx + 260, top + big + 52),
                      IM_COL32(10, 12, 16, 220), 8);
    const ImVec2 ts = bold->CalcTextSizeA(big, 1e9f, 0, title.c_str());
    dl->AddText(bold, big, ImVec2(cx - ts.x / 2, top), packed(colour), title.c_str());
    const ImVec2 tt = ImGui::CalcTextSize(text.c_str());
    dl->AddText(ImVec2(cx - tt.x / 2, top + big + 14), IM_COL32(235, 235, 235, 255), text.c_str());
    return;
  }
  if (target && *target == s.state->hider.cell)
    backed_text(dl, bold, bold->FontSize, ImVec2(cx, v.o.y + 30), 0.5f, packed(style().target_spot),
                self ? "You are at your hiding spot: stay out of the robot's sight"
                     : "The hider is at its hiding spot");
}

void draw_cues(ImDrawList* dl, const Snapshot& s, const Screen& v, std::optional<Cell> target) {
  if (!s.end) draw_side_hints(dl, s, v);
  draw_end_or_spot(dl, s, v, target);
}

}  // namespace

void draw_first_person_scene(const Snapshot& s, const ImVec2& o, const ImVec2& size) {
  ImDrawList* dl = ImGui::GetWindowDrawList();
  dl->PushClipRect(o, ImVec2(o.x + size.x, o.y + size.y), true);
  const Screen v = make_screen(s, o, size);
  const std::optional<Cell> target = s.target_spot();
  draw_floor(dl, s, v, target);
  draw_walls(dl, s, v);
  label_objects(dl, s, v);
  label_target(dl, s, v, target);
  draw_robot(dl, s, v);
  draw_cues(dl, s, v, target);
  dl->PopClipRect();
}

}  // namespace cdp::client
