#include "panels/panel.hpp"

#include <imgui.h>

#include <algorithm>
#include <array>

namespace cdp::client {

void place_next_window(const PanelPlace& p) {
  ImGui::SetNextWindowPos(ImVec2(p.x, p.y), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(p.w, p.h), ImGuiCond_FirstUseEver);
}

namespace {

ImU32 scaled(int r, int g, int b, float shade) {
  auto s = [&](int v) {
    return static_cast<int>(std::clamp(static_cast<float>(v) * shade, 0.0f, 255.0f));
  };
  return IM_COL32(s(r), s(g), s(b), 255);
}

}  // namespace

unsigned int symbol_colour(char symbol, float shade) {
  if (symbol == '#') return scaled(120, 124, 132, shade);
  if (symbol == '.') return scaled(226, 222, 210, shade);
  if (symbol == ' ') return scaled(60, 60, 64, shade);
  // Objects: a fixed muted hue per letter, so a bookshelf looks the same in every view and no
  // object is mistaken for the heatmap's colours.
  static constexpr std::array<std::array<int, 3>, 8> hues{{{139, 101, 72},
                                                           {105, 117, 96},
                                                           {122, 98, 118},
                                                           {150, 132, 96},
                                                           {96, 110, 128},
                                                           {128, 88, 80},
                                                           {92, 124, 122},
                                                           {118, 118, 92}}};
  const auto& h = hues[static_cast<std::size_t>(static_cast<unsigned char>(symbol)) % hues.size()];
  return scaled(h[0], h[1], h[2], shade);
}

unsigned int strategy_colour(int i, int alpha) {
  static constexpr std::array<std::array<int, 3>, 8> colours{{{31, 119, 180},
                                                              {255, 127, 14},
                                                              {44, 160, 44},
                                                              {214, 39, 40},
                                                              {148, 103, 189},
                                                              {140, 86, 75},
                                                              {227, 119, 194},
                                                              {23, 190, 207}}};
  const auto& c = colours[static_cast<std::size_t>(std::max(i, 0)) % colours.size()];
  return IM_COL32(c[0], c[1], c[2], alpha);
}

}  // namespace cdp::client
