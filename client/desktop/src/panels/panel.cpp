#include "panels/panel.hpp"

#include <imgui.h>

#include <algorithm>

namespace cdp::client {

void place_next_window(const PanelPlace& p) {
  ImGui::SetNextWindowPos(ImVec2(p.x, p.y), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(p.w, p.h), ImGuiCond_FirstUseEver);
}

namespace {
UiFonts& fonts() {
  static UiFonts f;
  return f;
}
}  // namespace

void set_ui_fonts(UiFonts f) { fonts() = f; }
ImFont* bold_font() { return fonts().bold ? fonts().bold : ImGui::GetFont(); }

unsigned int packed(const Rgba& c, float shade, int alpha) {
  auto s = [&](std::uint8_t v) {
    return static_cast<int>(std::clamp(static_cast<float>(v) * shade, 0.0f, 255.0f));
  };
  return IM_COL32(s(c.r), s(c.g), s(c.b), alpha < 0 ? c.a : std::clamp(alpha, 0, 255));
}

unsigned int symbol_colour(const MapLayout* map, char symbol, float shade) {
  return packed(symbol_style(style(), map, symbol).colour, shade, 255);
}

unsigned int strategy_colour(int i, int alpha) { return packed(style().strategy(i), 1.0f, alpha); }

void draw_shapes(ImDrawList* dl, const Drawing& shapes, const ImVec2& corner, const ImVec2& size,
                 const Rgba& ink, bool facing) {
  auto at = [&](float x, float y) { return ImVec2(corner.x + x * size.x, corner.y + y * size.y); };
  const float unit = std::min(size.x, size.y);
  for (const Primitive& p : shapes) {
    if (p.facing && !facing) continue;
    const ImU32 c = packed(p.colour.value_or(ink));
    const float stroke = std::max(1.0f, p.width * unit);
    switch (p.shape) {
      case Primitive::Shape::Rect:
        if (p.fill)
          dl->AddRectFilled(at(p.x, p.y), at(p.x + p.w, p.y + p.h), c, p.r * unit);
        else
          dl->AddRect(at(p.x, p.y), at(p.x + p.w, p.y + p.h), c, p.r * unit, 0, stroke);
        break;
      case Primitive::Shape::Circle:
        if (p.fill)
          dl->AddCircleFilled(at(p.x, p.y), p.r * unit, c, 24);
        else
          dl->AddCircle(at(p.x, p.y), p.r * unit, c, 24, stroke);
        break;
      case Primitive::Shape::Line:
        dl->AddLine(at(p.x, p.y), at(p.x1, p.y1), c, stroke);
        break;
    }
  }
}

}  // namespace cdp::client
