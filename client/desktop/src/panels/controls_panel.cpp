#include "panels/controls_panel.hpp"

#include <imgui.h>

namespace cdp::client {

void ControlsPanel::draw(Frame& frame, const PanelPlace& place) {
  const Snapshot& s = frame.snapshot;
  place_next_window(place);
  if (!ImGui::Begin("Room")) {
    ImGui::End();
    return;
  }
  ImGui::TextWrapped("%s", s.connection.c_str());
  ImGui::Text("room %s  as %s", s.room.empty() ? "-" : s.room.c_str(),
              std::string(session::role_name(s.role)).c_str());
  if (s.method) {  // the inspector's: the hider is not told which seeker it plays
    ImGui::SameLine();
    ImGui::Text("  method %s", s.method->c_str());
  }
  ImGui::Text("status %s   step %d / %d", s.status.empty() ? "-" : s.status.c_str(), s.step(),
              s.step_limit);
  if (s.inspect && s.inspect->seeker_action) {
    ImGui::Text("last step: hider %s%s, seeker %s",
                std::string(action_name(*s.inspect->hider_action)).c_str(),
                s.inspect->hider_input ? " (sent)" : "",
                std::string(action_name(*s.inspect->seeker_action)).c_str());
    ImGui::Text("hider sees seeker: %s   seeker sees hider: %s",
                s.inspect->hider_sees_seeker ? "yes" : "no",
                s.inspect->seeker_sees_hider ? "yes" : "no");
  }
  if (s.end) {
    ImGui::PushStyleColor(ImGuiCol_Text, IM_COL32(255, 200, 80, 255));
    ImGui::Text("the game ended: %s after %d steps", s.end->outcome.c_str(), s.end->step);
    ImGui::PopStyleColor();
  }
  if (s.role == Role::Inspector && frame.live) {
    const bool ended = s.status == "ended";
    ImGui::BeginDisabled(ended || s.status == "paused");
    if (ImGui::Button("Pause"))
      frame.requests.push_back(session::Control{session::ControlCommand::Pause});
    ImGui::EndDisabled();
    ImGui::SameLine();
    ImGui::BeginDisabled(ended || s.status != "paused");
    if (ImGui::Button("Step"))
      frame.requests.push_back(session::Control{session::ControlCommand::Step});
    ImGui::SameLine();
    if (ImGui::Button("Resume"))
      frame.requests.push_back(session::Control{session::ControlCommand::Resume});
    ImGui::EndDisabled();
  }
  for (const std::string& e : s.errors) {
    ImGui::PushStyleColor(ImGuiCol_Text, IM_COL32(255, 110, 110, 255));
    ImGui::TextWrapped("%s", e.c_str());
    ImGui::PopStyleColor();
  }
  ImGui::End();
}

}  // namespace cdp::client
