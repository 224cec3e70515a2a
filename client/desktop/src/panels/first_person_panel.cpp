#include "panels/first_person_panel.hpp"

#include <GLFW/glfw3.h>
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "logic/hider_input.hpp"
#include "panels/first_person_scene.hpp"

namespace cdp::client {

namespace {

// A compass in the view's corner: the heading, with north up.
void draw_compass(ImDrawList* dl, const ImVec2& o, const ImVec2& size, Heading h) {
  const ImVec2 cc(o.x + size.x - 40, o.y + 40);
  dl->AddCircleFilled(cc, 28, IM_COL32(0, 0, 0, 140), 24);
  const double a = heading_degrees(h) * 3.14159265358979 / 180.0;
  dl->AddLine(cc,
              ImVec2(cc.x + 22 * static_cast<float>(std::cos(a)),
                     cc.y - 22 * static_cast<float>(std::sin(a))),
              packed(style().hider.colour), 3);
  dl->AddText(ImVec2(cc.x - 4, cc.y - 27), IM_COL32(255, 255, 255, 255), "N");
}

}  // namespace

bool FirstPersonPanel::send(Frame& frame, Action a) {
  const Snapshot& s = frame.snapshot;
  if (!frame.live || s.role != Role::Hider || !s.state || s.status != "running") return false;
  // In lock-step the game moves on as soon as the action arrives: a second one for the same
  // step would come out of turn.
  if (s.step_period_ms == 0 && s.action_sent_for_step == s.state->step) return false;
  // In a timed step the latest move counts: another one is sent, the same one again is not.
  if (last_sent_step == s.state->step && last_sent == a) return false;
  frame.requests.push_back(session::ActionInput{s.state->step, a, {}, {}});
  last_sent = a;
  last_sent_step = s.state->step;
  return true;
}

// The keys: a press sends its move at once, and a key held repeats as the web's page does
// (HeldMove). The move is fixed at the press.
void FirstPersonPanel::read_keys(Frame& frame) {
  const Snapshot& s = frame.snapshot;
  const Heading h = s.state->hider.heading;
  if (ImGui::IsKeyPressed(GLFW_KEY_TAB, false)) relative = !relative;
  struct Key {
    int key;   // GLFW's key code, imgui 1.86's key index with the GLFW backend
    int turn;  // relative: 0 forward, 2 left, -2 right, 4 back, ...; kMap: map directions only
    Action absolute;
  };
  constexpr int kMap = 100;
  static constexpr Key keys[] = {
      {GLFW_KEY_W, 0, Action::N},           {GLFW_KEY_UP, 0, Action::N},
      {GLFW_KEY_S, 4, Action::S},           {GLFW_KEY_DOWN, 4, Action::S},
      {GLFW_KEY_A, 2, Action::W},           {GLFW_KEY_LEFT, 2, Action::W},
      {GLFW_KEY_D, -2, Action::E},          {GLFW_KEY_RIGHT, -2, Action::E},
      {GLFW_KEY_Q, 1, Action::NW},          {GLFW_KEY_E, -1, Action::NE},
      {GLFW_KEY_Z, 3, Action::SW},          {GLFW_KEY_C, -3, Action::SE},
      {GLFW_KEY_KP_7, kMap, Action::NW},    {GLFW_KEY_KP_9, kMap, Action::NE},
      {GLFW_KEY_KP_1, kMap, Action::SW},    {GLFW_KEY_KP_3, kMap, Action::SE},
      {GLFW_KEY_KP_8, kMap, Action::N},     {GLFW_KEY_KP_2, kMap, Action::S},
      {GLFW_KEY_KP_4, kMap, Action::W},     {GLFW_KEY_KP_6, kMap, Action::E},
      {GLFW_KEY_SPACE, kMap, Action::Stay}, {GLFW_KEY_X, kMap, Action::Stay},
      {GLFW_KEY_KP_5, kMap, Action::Stay},
  };
  const double now = ImGui::GetTime() * 1000.0;
  for (const Key& k : keys) {
    if (ImGui::IsKeyReleased(k.key)) held_key.release(k.key);
    if (!ImGui::IsKeyPressed(k.key, false)) continue;
    const Action a = relative && k.turn != kMap ? relative_move(h, k.turn) : k.absolute;
    send(frame, held_key.press(k.key, a, now));
  }
  if (const auto repeat = held_key.due(now); repeat && send(frame, *repeat)) held_key.repeated(now);
}

void FirstPersonPanel::read_input(Frame& frame, GLFWwindow* window) {
  const Snapshot& s = frame.snapshot;
  if (!s.state) return;
  read_keys(frame);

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
  // A key let go while the panel was folded or between games must not go on repeating.
  if (held_key.holding() && !ImGui::IsKeyDown(held_key.source()))
    held_key.release(held_key.source());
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
    ImGui::TextColored(ImGui::ColorConvertU32ToFloat4(packed(style().target_spot)),
                       "   your task: reach the hiding spot %s", s.your_strategy->c_str());
  }

  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const float hud = ImGui::GetTextLineHeightWithSpacing() * 2;
  const ImVec2 size(avail.x, std::max(80.0f, avail.y - hud));
  const ImVec2 o = ImGui::GetCursorScreenPos();
  ImGui::InvisibleButton("view", size);
  draw_first_person_scene(s, o, size);
  ImDrawList* dl = ImGui::GetWindowDrawList();
  draw_compass(dl, o, size, st.hider.heading);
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
