#include "panels/replay_panel.hpp"

#include <imgui.h>

namespace cdp::client {

bool ReplayPanel::draw(const Replay& replay, double dt, const PanelPlace& place) {
  const int before = frame;
  place_next_window(place);
  if (ImGui::Begin("Replay")) {
    ImGui::TextWrapped("%s", replay.title().c_str());
    const int last = replay.frame_count() - 1;
    if (ImGui::Button("|<")) frame = 0;
    ImGui::SameLine();
    if (ImGui::Button("<")) frame = Replay::clamp_frame(frame - 1, replay.frame_count());
    ImGui::SameLine();
    if (ImGui::Button(playing ? "Pause" : "Play")) {
      playing = !playing;
      if (playing && frame >= last) frame = 0;
    }
    ImGui::SameLine();
    if (ImGui::Button(">")) frame = Replay::clamp_frame(frame + 1, replay.frame_count());
    ImGui::SameLine();
    if (ImGui::Button(">|")) frame = last;
    ImGui::SameLine();
    ImGui::SetNextItemWidth(-1);
    ImGui::SliderInt("##step", &frame, 0, last, "step %d");
    ImGui::SetNextItemWidth(200);
    float sps = static_cast<float>(steps_per_second);
    if (ImGui::SliderFloat("steps per second", &sps, 0.5f, 30.0f, "%.1f")) steps_per_second = sps;
    if (playing) {
      carry += dt * steps_per_second;
      while (carry >= 1 && frame < last) {
        ++frame;
        carry -= 1;
      }
      if (frame >= last) playing = false;
    }
    frame = Replay::clamp_frame(frame, replay.frame_count());
    const ReplayStep& st = replay.step(frame);
    ImGui::Text("step %d: %s%s", st.inspect.step, st.inspect.mode.c_str(),
                st.plan ? " (plan replayed)" : "");
    if (replay.diverged_at()) {
      ImGui::PushStyleColor(ImGuiCol_Text, IM_COL32(255, 140, 80, 255));
      ImGui::TextWrapped(
          "The replay diverged from the log at %s; from there the log's values are shown, without "
          "plans.",
          replay.divergence().c_str());
      ImGui::PopStyleColor();
    } else {
      ImGui::TextDisabled("every step replayed as logged (poses, actions, modes, belief)");
    }
  }
  ImGui::End();
  return frame != before;
}

}  // namespace cdp::client
