#include "cdp/io/render.hpp"

#include <array>
#include <cmath>
#include <functional>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace cdp {

namespace {

// Distinct, print-friendly colours for objects (BGR), from the Tableau 10 palette.
constexpr std::array<std::array<int, 3>, 10> kPalette{{{180, 119, 31},
                                                       {14, 127, 255},
                                                       {44, 160, 44},
                                                       {40, 39, 214},
                                                       {189, 103, 148},
                                                       {75, 86, 140},
                                                       {194, 119, 227},
                                                       {127, 127, 127},
                                                       {34, 189, 188},
                                                       {207, 190, 23}}};

cv::Scalar palette(std::size_t i) {
  const auto& c = kPalette[i % kPalette.size()];
  return {static_cast<double>(c[0]), static_cast<double>(c[1]), static_cast<double>(c[2])};
}

cv::Scalar mix(const cv::Scalar& a, const cv::Scalar& b, double t) { return a * (1 - t) + b * t; }

char spot_label(std::size_t k) {
  return k < 10 ? static_cast<char>('0' + k) : static_cast<char>('a' + (k - 10));
}

const cv::Scalar kFloor(250, 250, 250), kWall(60, 60, 60), kGridLine(225, 225, 225);
const cv::Scalar kHider(200, 120, 30), kSeeker(40, 150, 40), kSpot(30, 30, 200);

}  // namespace

cv::Mat render_map(const World& world, const RenderOptions& o) {
  const Map& map = world.map();
  const Grid& g = map.grid;
  const int px = std::max(4, o.cell_pixels);
  const int legend_rows = o.label_spots ? static_cast<int>(map.hiding_spots.size()) : 0;
  const int line_h = std::max(14, px * 3 / 4);
  const auto spot_text = [&](std::size_t k) {
    const auto& s = map.hiding_spots[k];
    return std::string(1, spot_label(k)) + "  " + s.name + "  [" + std::to_string(s.cell.row) +
           ", " + std::to_string(s.cell.col) + "]" + (s.object.empty() ? "" : "  at " + s.object);
  };
  int width = std::max(g.cols() * px, 320);
  for (std::size_t k = 0; k < static_cast<std::size_t>(legend_rows); ++k) {
    int base = 0;
    width = std::max(
        width,
        12 +
            cv::getTextSize(spot_text(k), cv::FONT_HERSHEY_SIMPLEX, line_h / 30.0, 1, &base).width);
  }
  const int height = g.rows() * px + (legend_rows > 0 ? legend_rows * line_h + 10 : 0);
  cv::Mat img(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  const auto rect = [&](Cell c) { return cv::Rect(c.col * px, c.row * px, px, px); };
  const auto centre = [&](Cell c) { return cv::Point(c.col * px + px / 2, c.row * px + px / 2); };

  const auto& objects = g.object_names();
  for (int i = 0; i < g.size(); ++i) {
    const Cell c = g.cell(i);
    cv::Scalar colour = kFloor;
    if (g.kind(c) == CellKind::Wall) {
      colour = kWall;
    } else if (auto name = g.object_at(c)) {
      const auto k = static_cast<std::size_t>(std::find(objects.begin(), objects.end(), *name) -
                                              objects.begin());
      colour = o.object_colours ? palette(k) : cv::Scalar(130, 130, 130);
    } else if (!world.playable(c)) {
      colour = cv::Scalar(200, 200, 200);  // free but cut off from play
    }
    cv::rectangle(img, rect(c), colour, cv::FILLED);
  }

  if (o.show_spawn) {
    for (const Cell& c : map.hider_spawn)
      cv::rectangle(img, rect(c), mix(kFloor, kHider, 0.18), cv::FILLED);
    for (const Cell& c : map.seeker_spawn)
      cv::rectangle(img, rect(c), mix(kFloor, kSeeker, 0.18), cv::FILLED);
  }

  if (o.agents) {
    const auto shade = [&](const Pose& viewer, const cv::Scalar& colour) {
      const NodeSet seen = world.visibility().visible(world.node_of(viewer.cell), viewer.heading);
      for (int n = 0; n < world.node_count(); ++n) {
        if (!seen.contains(n)) continue;
        cv::Mat roi = img(rect(world.cell_of(n)));
        cv::Mat tint(roi.size(), roi.type(), colour);
        cv::addWeighted(roi, 0.7, tint, 0.3, 0, roi);
      }
    };
    shade(o.agents->seeker, kSeeker);
    shade(o.agents->hider, kHider);
  }

  for (int r = 0; r <= g.rows(); ++r)
    cv::line(img, {0, r * px}, {g.cols() * px, r * px}, kGridLine, 1);
  for (int c = 0; c <= g.cols(); ++c)
    cv::line(img, {c * px, 0}, {c * px, g.rows() * px}, kGridLine, 1);

  // Object names once each, at the first cell of the object.
  const double font = px / 40.0;
  for (std::size_t k = 0; k < objects.size(); ++k) {
    const auto cells = g.object_cells(objects[k]);
    if (cells.empty()) continue;
    cv::putText(img, objects[k], {cells.front().col * px + 2, cells.front().row * px + px - 4},
                cv::FONT_HERSHEY_SIMPLEX, font * 0.8, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  }

  for (std::size_t k = 0; k < map.hiding_spots.size(); ++k) {
    const Cell c = map.hiding_spots[k].cell;
    cv::circle(img, centre(c), px * 2 / 5, kSpot, cv::FILLED, cv::LINE_AA);
    if (o.label_spots) {
      const std::string label(1, spot_label(k));
      int base = 0;
      const auto size = cv::getTextSize(label, cv::FONT_HERSHEY_SIMPLEX, font, 1, &base);
      cv::putText(img, label, centre(c) + cv::Point(-size.width / 2, size.height / 2),
                  cv::FONT_HERSHEY_SIMPLEX, font, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
    }
  }

  if (o.agents) {
    const auto agent = [&](const Pose& p, const cv::Scalar& colour) {
      const cv::Point ctr = centre(p.cell);
      cv::circle(img, ctr, px * 2 / 5, colour, cv::FILLED, cv::LINE_AA);
      const double a = heading_degrees(p.heading) * M_PI / 180.0;
      const cv::Point tip = ctr + cv::Point(static_cast<int>(std::lround(std::cos(a) * px * 0.7)),
                                            static_cast<int>(std::lround(-std::sin(a) * px * 0.7)));
      cv::arrowedLine(img, ctr, tip, cv::Scalar(0, 0, 0), std::max(1, px / 12), cv::LINE_AA, 0,
                      0.4);
    };
    agent(o.agents->seeker, kSeeker);
    agent(o.agents->hider, kHider);
  }

  if (legend_rows > 0) {
    int y = g.rows() * px + line_h;
    for (std::size_t k = 0; k < map.hiding_spots.size(); ++k, y += line_h) {
      cv::putText(img, spot_text(k), {6, y}, cv::FONT_HERSHEY_SIMPLEX, line_h / 30.0,
                  cv::Scalar(20, 20, 20), 1, cv::LINE_AA);
    }
  }
  return img;
}

cv::Mat render_cdp_heatmap(const World& world, const CdpMap& cdp, const RenderOptions& options) {
  RenderOptions o = options;
  o.show_spawn = false;
  o.object_colours = false;  // the heat colours alone carry colour
  o.agents.reset();
  cv::Mat img = render_map(world, o);
  const int px = std::max(4, o.cell_pixels);
  const int n = static_cast<int>(world.map().hiding_spots.size());
  const int top = std::max(2, std::min(n, kActionCount));  // the most distinct actions possible
  // One colour per divergence value, from OpenCV's jet map.
  cv::Mat ramp(1, top + 1, CV_8UC1);
  for (int v = 0; v <= top; ++v)
    ramp.at<unsigned char>(0, v) = static_cast<unsigned char>(255 * std::max(0, v - 1) / (top - 1));
  cv::Mat colours;
  cv::applyColorMap(ramp, colours, cv::COLORMAP_JET);
  const auto colour_of = [&](int v) {
    const cv::Vec3b c = colours.at<cv::Vec3b>(0, std::min(v, top));
    return cv::Scalar(c[0], c[1], c[2]);
  };
  for (int node = 0; node < world.node_count(); ++node) {
    const Cell c = world.cell_of(node);
    const cv::Rect r(c.col * px, c.row * px, px, px);
    cv::rectangle(img, r, colour_of(cdp.divergence(node)), cv::FILLED);
    if (cdp.critical(node)) cv::rectangle(img, r, cv::Scalar(0, 0, 0), std::max(1, px / 10));
  }
  // The spots again on top, as small rings.
  for (std::size_t k = 0; k < world.map().hiding_spots.size(); ++k) {
    const Cell c = world.map().hiding_spots[k].cell;
    const cv::Point ctr(c.col * px + px / 2, c.row * px + px / 2);
    cv::circle(img, ctr, px / 3, cv::Scalar(255, 255, 255), std::max(1, px / 8), cv::LINE_AA);
    cv::putText(img, std::string(1, spot_label(k)), ctr + cv::Point(-px / 6, px / 6),
                cv::FONT_HERSHEY_SIMPLEX, px / 48.0, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  }
  // Colour key under the picture.
  const int key_h = px + 24;
  const int key_w = 116 + top * (px + 16) + 200;
  cv::Mat out(img.rows + key_h, std::max(img.cols, key_w), CV_8UC3, cv::Scalar(255, 255, 255));
  img.copyTo(out(cv::Rect(0, 0, img.cols, img.rows)));
  int x = 6;
  const int y = img.rows + 6;
  cv::putText(out, "strategy_div:", {x, y + px - 6}, cv::FONT_HERSHEY_SIMPLEX, 0.45,
              cv::Scalar(20, 20, 20), 1, cv::LINE_AA);
  x += 110;
  for (int v = 1; v <= top; ++v, x += px + 16) {
    cv::rectangle(out, cv::Rect(x, y, px, px), colour_of(v), cv::FILLED);
    if (v >= cdp.theta())
      cv::rectangle(out, cv::Rect(x, y, px, px), cv::Scalar(0, 0, 0), std::max(1, px / 10));
    cv::putText(out, std::to_string(v), {x + px + 2, y + px - 6}, cv::FONT_HERSHEY_SIMPLEX, 0.4,
                cv::Scalar(20, 20, 20), 1, cv::LINE_AA);
  }
  cv::putText(out, "outlined: CDP (>= " + std::to_string(cdp.theta()) + ")", {x + 8, y + px - 6},
              cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(20, 20, 20), 1, cv::LINE_AA);
  return out;
}

void write_png(const cv::Mat& image, const std::filesystem::path& file) {
  // OpenCV picks the format by the extension; insist on the one we promise.
  if (file.extension() != ".png")
    throw std::runtime_error("cannot write " + file.string() + ": the file name must end in .png");
  bool ok = false;
  try {
    ok = cv::imwrite(file.string(), image);
  } catch (const cv::Exception& e) {
    throw std::runtime_error("cannot write " + file.string() + ": " + e.what());
  }
  if (!ok) throw std::runtime_error("cannot write " + file.string());
}

std::string ascii_frame(const World& world, const MatchState& state) {
  const Map& map = world.map();
  const Grid& g = map.grid;
  std::vector<std::string> rows(static_cast<std::size_t>(g.rows()),
                                std::string(static_cast<std::size_t>(g.cols()), '.'));
  const auto at = [&](Cell c) -> char& {
    return rows[static_cast<std::size_t>(c.row)][static_cast<std::size_t>(c.col)];
  };
  const auto& objects = g.object_names();
  for (int i = 0; i < g.size(); ++i) {
    const Cell c = g.cell(i);
    if (g.kind(c) == CellKind::Wall) {
      at(c) = '#';
    } else if (auto name = g.object_at(c)) {
      const auto k = static_cast<std::size_t>(std::find(objects.begin(), objects.end(), *name) -
                                              objects.begin());
      at(c) = k < map.object_symbols.size() ? map.object_symbols[k] : 'o';
    } else if (!world.playable(c)) {
      at(c) = ' ';
    }
  }
  const NodeSet seen =
      world.visibility().visible(world.node_of(state.seeker.cell), state.seeker.heading);
  for (int n = 0; n < world.node_count(); ++n) {
    if (seen.contains(n)) at(world.cell_of(n)) = ':';
  }
  for (std::size_t k = 0; k < map.hiding_spots.size(); ++k)
    at(map.hiding_spots[k].cell) = spot_label(k);
  at(state.seeker.cell) = 'S';
  at(state.hider.cell) = state.hider.cell == state.seeker.cell ? 'X' : 'H';
  std::string out;
  for (const auto& r : rows) {
    out += r;
    out += '\n';
  }
  return out;
}

}  // namespace cdp
