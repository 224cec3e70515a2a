#pragma once
// The picture of the first-person view, as the web's (client/web/src/first_person.ts) draws it,
// in the style both share (assets/style.json): the floor's tiles lit where the hider's cone
// reaches, walls and objects (lower than walls) with their seams and names, the hiding spot to
// reach, the robot behind whatever is nearer, and the cues a participant needs: what lies left
// and right when facing a wall, the robot close up at a catch, and the game's end.

#include "panels/panel.hpp"

namespace cdp::client {

// Draws the scene into the screen rectangle at `origin` of `size` (the caller reserves it).
void draw_first_person_scene(const Snapshot& s, const ImVec2& origin, const ImVec2& size);

}  // namespace cdp::client
