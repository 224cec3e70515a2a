#include "app/app.hpp"

#include <GL/gl.h>
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include <chrono>
#include <filesystem>
#include <iostream>
#include <thread>

#include "app/screenshot.hpp"
#include "panels/belief_panel.hpp"
#include "panels/controls_panel.hpp"
#include "panels/debugger_panel.hpp"
#include "panels/first_person_panel.hpp"
#include "panels/map_panel.hpp"
#include "panels/replay_panel.hpp"
#include "panels/timings_panel.hpp"
#include "panels/tree_panel.hpp"

namespace cdp::client {

namespace {

void glfw_error(int code, const char* text) {
  std::cerr << "cdp-client: GLFW error " << code << ": " << text << "\n";
}

// The fonts of assets/ (style.json's "fonts"), the web client's too; imgui's own where a file
// cannot be read, said once. The first font loaded is imgui's default.
UiFonts load_fonts(const std::filesystem::path& assets) {
  ImGuiIO& io = ImGui::GetIO();
  // Latin-1, the dashes and quotes, and the arrows the cues use.
  static const ImWchar ranges[] = {0x0020, 0x00FF, 0x2010, 0x2027, 0x2190, 0x2193, 0};
  auto load = [&](const std::string& file, float px) -> ImFont* {
    const std::filesystem::path path = assets / file;
    ImFont* font = std::filesystem::exists(path)
                       ? io.Fonts->AddFontFromFileTTF(path.string().c_str(), px, nullptr, ranges)
                       : nullptr;
    if (!font) std::cerr << "cdp-client: cannot read the font " << path << "; using imgui's\n";
    return font;
  };
  UiFonts fonts;
  fonts.text = load(style().text_font, 15.0f);
  if (!fonts.text) io.Fonts->AddFontDefault();
  fonts.bold = load(style().bold_font, 19.0f);
  return fonts;
}

// The panels of one window, and where they sit at first (in shares of the window's size).
struct Panels {
  MapPanel map;
  BeliefPanel belief;
  TreePanel tree;
  DebuggerPanel debugger;
  TimingsPanel timings;
  ControlsPanel controls;
  ReplayPanel replay;
  FirstPersonPanel first_person;

  void draw_inspector(Frame& f, float w, float h, const Replay* r, double dt, bool& replay_moved) {
    const float left = std::min(w * 0.4f, h * 0.78f);
    const float top = h * 0.36f;
    const float bottom_h = r ? h * 0.34f : h * 0.22f;
    map.draw(f, {0, 0, left, h - bottom_h});
    belief.draw(f, {left, 0, (w - left) * 0.5f, top});
    timings.draw(f, {left + (w - left) * 0.5f, 0, (w - left) * 0.5f, top});
    // The plan's bounded tree beside the debugger, which opens any node of the literal one.
    const float tree_w = (w - left) * 0.42f;
    tree.draw(f, {left, top, tree_w, h - top});
    debugger.draw(f, {left + tree_w, top, w - left - tree_w, h - top});
    if (r) {
      replay_moved = replay.draw(*r, dt, {0, h - bottom_h, left, bottom_h * 0.45f});
      controls.draw(f, {0, h - bottom_h * 0.55f, left, bottom_h * 0.55f});
    } else {
      controls.draw(f, {0, h - bottom_h, left, bottom_h});
    }
  }

  void draw_hider(Frame& f, GLFWwindow* window, float w, float h, const Replay* r, double dt,
                  bool& replay_moved) {
    const float right = std::min(w * 0.34f, h * 0.62f);
    first_person.draw(f, window, {0, 0, w - right, h});
    map.draw(f, {w - right, 0, right, h * 0.62f});
    if (r) {
      replay_moved = replay.draw(*r, dt, {w - right, h * 0.62f, right, h * 0.2f});
      controls.draw(f, {w - right, h * 0.82f, right, h * 0.18f});
    } else {
      controls.draw(f, {w - right, h * 0.62f, right, h * 0.38f});
    }
  }
};

// What the planner debugger shows, in words, for the line a screenshot prints.
std::string debugger_shows(const DebuggerState& d) {
  std::string s = "; the debugger: decision of step " + std::to_string(d.tree.step) + ", " +
                  std::to_string(d.tree.nodes.size()) + " nodes opened";
  std::size_t deepest = 0;
  std::vector<Action> at;
  for (const auto& [path, node] : d.tree.nodes) {
    if (path.size() > deepest) {
      deepest = path.size();
      at = path;
    }
  }
  if (deepest > 0) s += ", the deepest " + path_text(at);
  if (d.what_if) s += "; what if: " + what_if_sentence(*d.what_if, method_label(d.what_if->method));
  if (d.error) s += "; " + *d.error;
  return s;
}

// In a replay the debugger's questions are the replay's to answer (with the room's code), and
// nothing else the panels ask goes anywhere.
void answer_in_replay(const Replay& replay, std::vector<Request>& requests, Snapshot& snapshot) {
  for (const Request& r : requests) {
    const auto* q = std::get_if<session::Question>(&r);
    if (!q) continue;
    const auto answer = session::parse_server_message(replay.answer(*q));
    if (answer)
      apply_message(snapshot, answer.value());
    else
      note_error(snapshot, answer.error().message);
  }
  requests.clear();
}

}  // namespace

int run_app(const AppOptions& options, Connection* connection, const Replay* replay) {
  glfwSetErrorCallback(glfw_error);
  if (!glfwInit()) {
    std::cerr << "cdp-client: cannot start GLFW (is there a display? set DISPLAY, or run under "
                 "xvfb-run)\n";
    return 1;
  }
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 0);
  if (options.screenshot) glfwWindowHint(GLFW_RESIZABLE, GLFW_FALSE);
  GLFWwindow* window =
      glfwCreateWindow(options.width, options.height, "cdp-client", nullptr, nullptr);
  if (!window) {
    std::cerr << "cdp-client: cannot open a " << options.width << " x " << options.height
              << " window with OpenGL 3.0\n";
    glfwTerminate();
    return 1;
  }
  glfwMakeContextCurrent(window);
  glfwSwapInterval(1);

  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;  // the layout is the program's: a screenshot always looks the same
  io.FontGlobalScale = 1.0f;
  set_ui_fonts(load_fonts(options.assets_dir));
  ImGui::StyleColorsDark();
  ImGuiStyle& style = ImGui::GetStyle();
  style.WindowRounding = 3;
  style.FrameRounding = 2;
  ImGui_ImplGlfw_InitForOpenGL(window, true);
  ImGui_ImplOpenGL3_Init("#version 130");

  Panels panels;
  panels.debugger.open_at_start = options.open_node;
  panels.debugger.what_if_at_start = options.what_if_method;
  std::vector<Request> requests;
  Snapshot replay_snapshot;
  if (replay) {
    panels.replay.frame = Replay::clamp_frame(options.replay_frame, replay->frame_count());
    replay_snapshot = replay->snapshot(panels.replay.frame, options.replay_role);
  }
  bool welcomed = false;
  int frame_index = 0;
  int code = 0;
  auto last = std::chrono::steady_clock::now();
  std::string title;
  while (!glfwWindowShouldClose(window)) {
    const auto frame_start = std::chrono::steady_clock::now();
    const double dt = std::chrono::duration<double>(frame_start - last).count();
    last = frame_start;
    glfwPollEvents();

    // The sync point: hand over last frame's requests, take this frame's snapshot.
    const Snapshot snapshot = connection ? connection->sync(requests) : replay_snapshot;
    welcomed = welcomed || snapshot.map.has_value();
    const std::string want = "cdp-client: " + (replay ? replay->title() : snapshot.connection);
    if (want != title) {
      title = want;
      glfwSetWindowTitle(window, title.c_str());
    }

    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    int fb_w = 0, fb_h = 0;
    glfwGetFramebufferSize(window, &fb_w, &fb_h);
    Frame frame{snapshot, requests, connection != nullptr};
    const float w = io.DisplaySize.x, h = io.DisplaySize.y;
    bool replay_moved = false;
    // A spectator is sent exactly what the hider is, and sees it as the hider does.
    if (snapshot.role == Role::Hider || snapshot.role == Role::Spectator)
      panels.draw_hider(frame, window, w, h, replay, dt, replay_moved);
    else
      panels.draw_inspector(frame, w, h, replay, dt, replay_moved);
    if (replay) answer_in_replay(*replay, requests, replay_snapshot);
    if (replay_moved) {
      auto debugger = replay_snapshot.debugger;
      replay_snapshot = replay->snapshot(panels.replay.frame, options.replay_role);
      replay_snapshot.debugger = std::move(debugger);
    }

    ImGui::Render();
    glViewport(0, 0, fb_w, fb_h);
    glClearColor(0.1f, 0.1f, 0.12f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());

    ++frame_index;
    if (options.screenshot && frame_index >= options.frames) {
      try {
        write_screenshot(*options.screenshot, fb_w, fb_h);
        // What the picture shows, in words, for the bug report or the test that asked for it.
        std::string shows = "step " + std::to_string(snapshot.step()) + ", status " +
                            (snapshot.status.empty() ? "-" : snapshot.status);
        if (snapshot.state)
          shows += snapshot.state->seeker ? ", the seeker in view" : ", the seeker not in view";
        if (snapshot.state && snapshot.target_spot() == snapshot.state->hider.cell)
          shows += ", the hider at its hiding spot";
        if (snapshot.end) shows += ", the game over: " + snapshot.end->outcome;
        if (snapshot.plan) shows += ", the plan of step " + std::to_string(snapshot.plan_step);
        if (snapshot.debugger) shows += debugger_shows(*snapshot.debugger);
        std::cout << "cdp-client: wrote " << options.screenshot->string() << " (" << fb_w << " x "
                  << fb_h << ", frame " << frame_index << "): " << shows << "\n";
      } catch (const std::exception& e) {
        std::cerr << "cdp-client: " << e.what() << "\n";
        code = 1;
      }
      if (connection && !welcomed) {
        std::cerr << "cdp-client: no welcome from the server in " << frame_index
                  << " frames: " << snapshot.connection << "\n";
        code = 1;
      }
      break;
    }
    glfwSwapBuffers(window);
    if (options.screenshot) {
      // Off screen (Xvfb) the swap may not wait for a vertical blank; hold to about 60 frames a
      // second so that N frames span the same time everywhere.
      std::this_thread::sleep_until(frame_start + std::chrono::microseconds(16667));
    }
  }

  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  glfwDestroyWindow(window);
  glfwTerminate();
  return code;
}

}  // namespace cdp::client
