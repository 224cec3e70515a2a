#include "panels/first_person_panel.hpp"

#include <GLFW/glfw3.h>
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "logic/first_person.hpp"
#include "logic/hider_input.hpp"

namespace cdp::client {

namespace {

ImU32 shade(ImU32 colour, float f) {
  ImVec4 c = ImGui::ColorConvertU32ToFloat4(colour);
  f = std::clamp(f, 0.0f, 1.0f);
  return ImGui::ColorConvertFloat4ToU32(ImVec4(c.x * f, c.y * f, c.z * f, 1.0f));
}

// Each object in view named over the columns that see it, as the web's view does: a participant
// is told to hide behind the desk, and must know which block is the desk.
void label_objects(ImDrawList* dl, const Snapshot& s, const std::vector<RayHit>& hits,
                   const ImVec2& o, const ImVec2& size, float col_w) {
  if (!s.map) return;
  for (const ObjectRun& run : object_runs(hits)) {
    const auto obj =
        std::find_if(s.map->objects.begin(), s.map->objects.end(),
                     [&](const MapLayout::Object& m) { return m.symbol == run.symbol; });
    if (obj == s.map->objects.end()) continue;
    const float width = static_cast<float>(run.last - run.first + 1) * col_w;
    const ImVec2 text = ImGui::CalcTextSize(obj->name.c_str());
    if (text.x > width + 24) continue;  // too narrow a sliver to name
    const float cx = o.x + (static_cast<float>(run.first) * col_w + width / 2);
    const float x = std::clamp(cx - text.x / 2, o.x + 2, o.x + size.x - text.x - 2);
    const float y = o.y + size.y / 2 - text.y / 2;
    dl->AddText(ImVec2(x + 1, y + 1), IM_COL32(0, 0, 0, 200), obj->name.c_str());
    dl->AddText(ImVec2(x, y), IM_COL32(255, 255, 255, 255), obj->name.c_str());
  }
}

}  // namespace

void FirstPersonPanel::send(Frame& frame, Action a) {
  const Snapshot& s = frame.snapshot;
  if (!frame.live || s.role != Role::Hider || !s.state || s.status != "running") return;
  // In lock-step the game moves on as soon as the action arrives: a second one for the same
  // step would come out of turn.
  if (s.step_period_ms == 0 && s.action_sent_for_step == s.state->step) return;
  frame.requests.push_back(session::ActionInput{s.state->step, a, {}, {}});
}

void FirstPersonPanel::read_input(Frame& frame, GLFWwindow* window) {
  const Snapshot& s = frame.snapshot;
  if (!s.state) return;
  const Heading h = s.state->hider.heading;
  if (ImGui::IsKeyPressed(GLFW_KEY_TAB, false)) relative = !relative;
  struct Key {
    int a, b;  // two keys for one move
    int turn;  // relative: 0 forward, 2 left, -2 right, 4 back, ...
    Action absolute;
  };
  static constexpr Key keys[] = {
      {GLFW_KEY_W, GLFW_KEY_UP, 0, Action::N},    {GLFW_KEY_S, GLFW_KEY_DOWN, 4, Action::S},
      {GLFW_KEY_A, GLFW_KEY_LEFT, 2, Action::W},  {GLFW_KEY_D, GLFW_KEY_RIGHT, -2, Action::E},
      {GLFW_KEY_Q, GLFW_KEY_KP_7, 1, Action::NW}, {GLFW_KEY_E, GLFW_KEY_KP_9, -1, Action::NE},
      {GLFW_KEY_Z, GLFW_KEY_KP_1, 3, Action::SW}, {GLFW_KEY_C, GLFW_KEY_KP_3, -3, Action::SE},
  };
  for (const Key& k : keys) {
    if (ImGui::IsKeyPressed(k.a, false) || ImGui::IsKeyPressed(k.b, false))
      send(frame, relative ? relative_move(h, k.turn) : k.absolute);
  }
  // The numeric keypad is always in map directions (8 north, 2 south, 5 stay).
  if (ImGui::IsKeyPressed(GLFW_KEY_KP_8, false)) send(frame, Action::N);
  if (ImGui::IsKeyPressed(GLFW_KEY_KP_2, false)) send(frame, Action::S);
  if (ImGui::IsKeyPressed(GLFW_KEY_KP_4, false)) send(frame, Action::W);
  if (ImGui::IsKeyPressed(GLFW_KEY_KP_6, false)) send(frame, Action::E);
  if (ImGui::IsKeyPressed(GLFW_KEY_SPACE, false) || ImGui::IsKeyPressed(GLFW_KEY_X, false) ||
      ImGui::IsKeyPressed(GLFW_KEY_KP_5, false))
    send(frame, Action::Stay);

  // The gamepad: the left stick or the d-pad in map directions (up is north), A to stay. A held
  // direction moves once per step.
  (void)window;
  for (int j = GLFW_JOYSTICK_1; j <= GLFW_JOYSTICK_LAST; ++j) {
    GLFWgamepadstate pad;
    if (!glfwJoystickIsGamepad(j) || !glfwGetGamepadState(j, &pad)) continue;
    auto down = [&](int b) { return pad.buttons[b] == GLFW_PRESS; };
    std::optional<Action> a =
        action_from_pad(down(GLFW_GAMEPAD_BUTTON_DPAD_UP), down(GLFW_GAMEPAD_BUTTON_DPAD_DOWN),
                        down(GLFW_GAMEPAD_BUTTON_DPAD_LEFT), down(GLFW_GAMEPAD_BUTTON_DPAD_RIGHT));
    if (!a)
      a = action_from_stick(pad.axes[GLFW_GAMEPAD_AXIS_LEFT_X], pad.axes[GLFW_GAMEPAD_AXIS_LEFT_Y]);
    if (!a && down(GLFW_GAMEPAD_BUTTON_A)) a = Action::Stay;
    if (a && (a != gamepad_held || gamepad_step != s.state->step)) {
      send(frame, *a);
      gamepad_step = s.state->step;
    }
    gamepad_held = a;
    break;  // the first gamepad plays
  }
}

void FirstPersonPanel::draw(Frame& frame, GLFWwindow* window, const PanelPlace& place) {
  const Snapshot& s = frame.snapshot;
  place_next_window(place);
  if (!ImGui::Begin("First-person view")) {
    ImGui::End();
    return;
  }
  if (!s.map || !s.state) {
    ImGui::TextWrapped("Waiting for the game to start: %s", s.connection.c_str());
    ImGui::End();
    return;
  }
  read_input(frame, window);
  const StateMessage& st = *s.state;
  const FieldOfView& fov = s.map->field_of_view;
  ImGui::Text("step %d / %d   facing %s   %s", st.step, st.step_limit,
              std::string(heading_name(st.hider.heading)).c_str(),
              st.seeker ? "THE ROBOT IS IN VIEW" : "the robot is not in view");
  if (s.your_strategy) {  // the task, as legible as the rest (the web's instruction line)
    ImGui::SameLine();
    ImGui::TextColored(ImVec4(1.0f, 0.85f, 0.4f, 1.0f), "   your task: reach the hiding spot %s",
                       s.your_strategy->c_str());
  }

  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const float hud = ImGui::GetTextLineHeightWithSpacing() * 2;
  const ImVec2 size(avail.x, std::max(80.0f, avail.y - hud));
  const ImVec2 o = ImGui::GetCursorScreenPos();
  ImGui::InvisibleButton("view", size);
  ImDrawList* dl = ImGui::GetWindowDrawList();
  dl->PushClipRect(o, ImVec2(o.x + size.x, o.y + size.y), true);
  const float mid = o.y + size.y / 2;
  // Ceiling and floor fade into the dark beyond the cone's range.
  dl->AddRectFilledMultiColor(o, ImVec2(o.x + size.x, mid), IM_COL32(70, 76, 92, 255),
                              IM_COL32(70, 76, 92, 255), IM_COL32(12, 12, 16, 255),
                              IM_COL32(12, 12, 16, 255));
  dl->AddRectFilledMultiColor(ImVec2(o.x, mid), ImVec2(o.x + size.x, o.y + size.y),
                              IM_COL32(12, 12, 12, 255), IM_COL32(12, 12, 12, 255),
                              IM_COL32(150, 140, 120, 255), IM_COL32(150, 140, 120, 255));
  const int columns = std::clamp(static_cast<int>(size.x / 2), 16, 1024);
  const auto hits = cast_view([&](Cell c) { return s.symbol_at(c); }, st.hider, fov, columns);
  const float col_w = size.x / static_cast<float>(columns);
  const float scale = size.y * 0.9f;
  for (int i = 0; i < columns; ++i) {
    const RayHit& h = hits[static_cast<std::size_t>(i)];
    if (!h.hit) continue;
    const float height = std::min(size.y * 4, scale / static_cast<float>(h.distance));
    const float f =
        (h.vertical_face ? 0.78f : 1.0f) * (1.0f / (1.0f + 0.18f * static_cast<float>(h.distance)));
    // Objects are lower than walls: a desk or a cabinet, not the room's height.
    const float top_share = h.symbol == '#' ? 0.5f : 0.1f;
    const float x0 = o.x + static_cast<float>(i) * col_w;
    dl->AddRectFilled(ImVec2(x0, mid - height * top_share),
                      ImVec2(x0 + col_w + 0.5f, mid + height * 0.5f),
                      shade(symbol_colour(h.symbol), f));
  }
  label_objects(dl, s, hits, o, size, col_w);
  if (st.seeker) {
    if (const auto place_on = place_sprite(st.hider, st.seeker->cell, fov)) {
      const float d = static_cast<float>(std::max(0.3, place_on->distance));
      const float height = std::min(size.y * 1.5f, scale * 0.85f / d);
      const float x = o.x + size.x * static_cast<float>(std::clamp(place_on->x, 0.0, 1.0));
      const float foot = mid + scale * 0.5f / d;
      const float w = height * 0.32f;
      // Drawn only in the columns where no wall or object is nearer than the seeker.
      const int first = static_cast<int>(std::floor((x - w - o.x) / col_w));
      const int last = static_cast<int>(std::floor((x + w - o.x) / col_w));
      const auto runs = sprite_runs(hits, place_on->distance, first, last);
      for (const auto& [a, b] : runs) {
        dl->PushClipRect(ImVec2(o.x + static_cast<float>(a) * col_w, o.y),
                         ImVec2(o.x + static_cast<float>(b + 1) * col_w, o.y + size.y), true);
        dl->AddRectFilled(ImVec2(x - w, foot - height * 0.8f), ImVec2(x + w, foot),
                          IM_COL32(200, 40, 40, 255), w * 0.4f);
        dl->AddCircleFilled(ImVec2(x, foot - height * 0.88f), w * 0.7f, IM_COL32(230, 80, 70, 255),
                            24);
        dl->PopClipRect();
      }
      // The participant's word for it, kept whole inside the view even at the cone's edge.
      if (!runs.empty()) {
        const float tw = ImGui::CalcTextSize("robot").x;
        const float tx = std::clamp(x - tw / 2, o.x + 2, o.x + size.x - tw - 2);
        const float ty =
            std::max(o.y + 2, foot - height * 0.88f - w * 0.7f - ImGui::GetTextLineHeight() - 2);
        dl->AddText(ImVec2(tx, ty), IM_COL32(255, 255, 255, 255), "robot");
      }
    }
  }
  // A compass: the heading, with north up.
  const ImVec2 cc(o.x + size.x - 40, o.y + 40);
  dl->AddCircleFilled(cc, 28, IM_COL32(0, 0, 0, 140), 24);
  const double a = heading_degrees(st.hider.heading) * 3.14159265358979 / 180.0;
  dl->AddLine(cc,
              ImVec2(cc.x + 22 * static_cast<float>(std::cos(a)),
                     cc.y - 22 * static_cast<float>(std::sin(a))),
              IM_COL32(120, 230, 120, 255), 3);
  dl->AddText(ImVec2(cc.x - 4, cc.y - 27), IM_COL32(255, 255, 255, 255), "N");
  dl->PopClipRect();
  char cone[96];
  std::snprintf(cone, sizeof cone, "cone %.0f degrees, %.0f cells", fov.angle_degrees,
                fov.range_cells);
  dl->AddText(ImVec2(o.x + 6, o.y + 4), IM_COL32(220, 220, 220, 255), cone);

  const bool waiting =
      s.step_period_ms == 0 && s.action_sent_for_step == st.step && s.status == "running";
  ImGui::Text(
      "%s keys: W/up forward, S back, A/D left/right, Q/E/Z/C diagonals, Space stay (Tab: %s)",
      relative ? "relative" : "map", relative ? "to map directions" : "to relative");
  ImGui::TextDisabled(
      "keypad 1-9 in map directions, 5 stay; gamepad: stick or d-pad (up is north), A stay.  %s",
      s.end     ? ("The game ended: " + s.end->outcome).c_str()
      : waiting ? "Sent; waiting for the step."
                : "");
  ImGui::End();
}

}  // namespace cdp::client
