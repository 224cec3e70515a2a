#include "logic/first_person.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace cdp::client {

namespace {

double radians(double degrees) { return degrees * std::numbers::pi / 180.0; }

bool blocks(char s) { return s != '.' && s != ' '; }

double half_angle(const FieldOfView& fov) {
  return radians(std::min(fov.angle_degrees, 179.0)) / 2;  // a screen shows < 180 degrees
}

}  // namespace

double column_offset(int i, int columns, const FieldOfView& fov) {
  const double x = 1.0 - (2.0 * i + 1.0) / columns;  // the image plane, left edge +1
  return std::atan(x * std::tan(half_angle(fov)));
}

std::vector<RayHit> cast_view(const SymbolAt& symbol_at, const Pose& hider, const FieldOfView& fov,
                              int columns) {
  std::vector<RayHit> out;
  if (columns <= 0) return out;
  out.reserve(static_cast<std::size_t>(columns));
  const double heading = radians(heading_degrees(hider.heading));
  const double ox = hider.cell.col + 0.5;
  const double oy = hider.cell.row + 0.5;
  for (int i = 0; i < columns; ++i) {
    const double offset = column_offset(i, columns, fov);
    const double a = heading + offset;
    const double dx = std::cos(a);
    const double dy = -std::sin(a);  // rows grow downwards
    // Digital differential analysis: step from cell border to cell border.
    int cx = hider.cell.col, cy = hider.cell.row;
    const int sx = dx > 0 ? 1 : -1, sy = dy > 0 ? 1 : -1;
    const double tdx = std::abs(dx) < 1e-12 ? 1e30 : std::abs(1 / dx);
    const double tdy = std::abs(dy) < 1e-12 ? 1e30 : std::abs(1 / dy);
    double tx = (dx > 0 ? (cx + 1 - ox) : (ox - cx)) * tdx;
    double ty = (dy > 0 ? (cy + 1 - oy) : (oy - cy)) * tdy;
    RayHit hit;
    for (;;) {
      bool vertical = false;
      double t = 0;
      if (tx < ty) {
        t = tx;
        tx += tdx;
        cx += sx;
        vertical = true;
      } else {
        t = ty;
        ty += tdy;
        cy += sy;
      }
      if (t > fov.range_cells) break;
      const char s = symbol_at({cy, cx});
      if (blocks(s)) {
        hit.hit = true;
        hit.distance = std::max(1e-3, t * std::cos(offset));
        hit.symbol = s;
        hit.vertical_face = vertical;
        hit.cell = {cy, cx};
        // A face running north-south is crossed at a y, one running east-west at an x.
        const double at = vertical ? oy + dy * t : ox + dx * t;
        hit.along = at - std::floor(at);
        break;
      }
    }
    if (!hit.hit) hit.distance = fov.range_cells * std::cos(offset);
    out.push_back(hit);
  }
  return out;
}

std::optional<SpritePlace> place_sprite(const Pose& hider, const Cell& target,
                                        const FieldOfView& fov) {
  const double dx = target.col - hider.cell.col;
  const double dy = -(target.row - hider.cell.row);
  const double dist = std::hypot(dx, dy);
  if (dist < 1e-9) return std::nullopt;
  double rel = std::atan2(dy, dx) - radians(heading_degrees(hider.heading));
  while (rel > std::numbers::pi) rel -= 2 * std::numbers::pi;
  while (rel < -std::numbers::pi) rel += 2 * std::numbers::pi;
  const double half = half_angle(fov);
  if (std::abs(rel) > half + 1e-9 || dist > fov.range_cells + 1e-9) return std::nullopt;
  // The flat image plane, as the columns are laid out (column_offset): x = 0.5 at the centre.
  return SpritePlace{0.5 - std::tan(rel) / (2 * std::tan(half)), dist * std::cos(rel)};
}

std::vector<ObjectRun> object_runs(const std::vector<RayHit>& hits) {
  std::vector<ObjectRun> runs;
  for (int i = 0; i < static_cast<int>(hits.size()); ++i) {
    const RayHit& h = hits[static_cast<std::size_t>(i)];
    if (!h.hit || h.symbol == '#') continue;
    if (!runs.empty() && runs.back().last == i - 1 && runs.back().symbol == h.symbol) {
      runs.back().last = i;
      runs.back().nearest = std::min(runs.back().nearest, h.distance);
    } else {
      runs.push_back({i, i, h.symbol, h.distance});
    }
  }
  return runs;
}

std::vector<RayHit> cast_walls(const SymbolAt& symbol_at, const Pose& hider, const FieldOfView& fov,
                               int columns) {
  const SymbolAt walls_only = [&](Cell c) {
    const char s = symbol_at(c);
    return s == '#' || s == ' ' ? s : '.';
  };
  return cast_view(walls_only, hider, fov, columns);
}

std::vector<SpriteRun> sprite_runs(const std::vector<RayHit>& hits,
                                   const std::vector<RayHit>& walls, double distance, int first,
                                   int last) {
  std::vector<SpriteRun> runs;
  first = std::max(first, 0);
  last = std::min(last, static_cast<int>(hits.size()) - 1);
  for (int i = first; i <= last; ++i) {
    const RayHit& h = hits[static_cast<std::size_t>(i)];
    const RayHit* w =
        static_cast<std::size_t>(i) < walls.size() ? &walls[static_cast<std::size_t>(i)] : nullptr;
    std::optional<double> object;
    if (h.hit && h.distance <= distance) {
      if (h.symbol == '#' || (w && w->hit && w->distance <= distance)) continue;  // hidden
      object = h.distance;
    }
    // Columns behind one object see it at depths that differ a little: one run, clipped at its
    // nearest (the highest top), rather than a run and a redraw of the sprite per column.
    SpriteRun* last_run = runs.empty() || runs.back().last != i - 1 ? nullptr : &runs.back();
    const bool same = last_run && last_run->object_in_front.has_value() == object.has_value() &&
                      (!object || std::abs(*last_run->object_in_front - *object) < 0.25);
    if (same) {
      last_run->last = i;
      if (object) last_run->object_in_front = std::min(*last_run->object_in_front, *object);
    } else {
      runs.push_back({i, i, object});
    }
  }
  return runs;
}

Camera camera(const Pose& viewer, const FieldOfView& fov) {
  const double a = radians(heading_degrees(viewer.heading));
  return {viewer.cell.col + 0.5, viewer.cell.row + 0.5, std::cos(a), -std::sin(a),
          std::tan(half_angle(fov))};
}

std::vector<std::pair<double, double>> clip_in_front(
    const std::vector<std::pair<double, double>>& polygon, const Camera& cam, double near) {
  // One plane of Sutherland-Hodgman: keep what is at depth >= near.
  std::vector<std::pair<double, double>> out;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const auto [ax, ay] = polygon[i];
    const auto [bx, by] = polygon[(i + 1) % polygon.size()];
    const double da = cam.depth(ax, ay), db = cam.depth(bx, by);
    if (da >= near) out.emplace_back(da, cam.left(ax, ay));
    if ((da >= near) != (db >= near)) {
      const double u = (near - da) / (db - da);
      const double x = ax + (bx - ax) * u, y = ay + (by - ay) * u;
      out.emplace_back(near, cam.left(x, y));
    }
  }
  return out;
}

bool view_blocked(const std::vector<RayHit>& hits) {
  return !hits.empty() && std::all_of(hits.begin(), hits.end(), [](const RayHit& h) {
    return h.hit && h.distance < kBlockedDepth;
  });
}

SideLook look_along(const SymbolAt& symbol_at, const Cell& from, Heading h, int max_cells) {
  const Offset d = heading_offset(h);
  SideLook look;
  for (int k = 1; k <= max_cells; ++k) {
    const char s = symbol_at({from.row + k * d.drow, from.col + k * d.dcol});
    if (s != '.') {
      look.then = s;
      return look;
    }
    ++look.open;
  }
  return look;
}

SideLooks side_looks(const SymbolAt& symbol_at, const Pose& viewer, const FieldOfView& fov) {
  const int reach = static_cast<int>(std::floor(fov.range_cells));
  auto turned = [&](int steps) {  // steps of 45 degrees counter-clockwise
    return static_cast<Heading>(
        ((static_cast<int>(viewer.heading) + steps) % kHeadingCount + kHeadingCount) %
        kHeadingCount);
  };
  return {look_along(symbol_at, viewer.cell, turned(2), reach),
          look_along(symbol_at, viewer.cell, turned(-2), reach)};
}

std::string side_text(const SideLook& look, const std::function<std::string(char)>& name_of) {
  auto what = [&](char s) {
    if (s == '#') return std::string("wall");
    if (s == ' ') return std::string("not seen yet");
    return name_of(s);
  };
  if (look.open == 0) return what(look.then);
  const std::string open = "open for " + std::to_string(look.open);
  if (look.then == '.') return open + "+ cells";
  return open + (look.open == 1 ? " cell" : " cells") + ", then " +
         (look.then == '#' || look.then == ' ' ? "" : "the ") + what(look.then);
}

}  // namespace cdp::client
