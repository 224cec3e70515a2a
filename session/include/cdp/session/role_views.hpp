#pragma once
// What each role is sent about the game, written once. The server's rooms send it live and the
// desktop client's replay rebuilds it from the session log, so both call these functions.
//
// The hider's view is the anti-cheat rule: the hider (and every spectator, who sees what the
// participant sees) gets its own pose, the playable cells of its cone, and the seeker's pose only
// while the engine says the hider sees it. The belief, the plan and the CDP map go to the
// inspector alone (InspectMessage, cdp_map_message).

#include <string>

#include "cdp/session/protocol.hpp"

namespace cdp {
class World;
}

namespace cdp::session {

// The hider's state after `step` steps. `seeker` is the true pose; it is sent only when
// World::sees(hider, seeker.cell) (the test Match::hider_sees_seeker makes). With `show_layout`
// false the hider has not been shown the map, and the message adds the wall and object cells of
// its cone that it has in line of sight, each with its map symbol: static layout, nothing of the
// seeker.
StateMessage hider_state(const World& world, const Pose& hider, const Pose& seeker, int step,
                         int step_limit, bool show_layout, std::string status);

}  // namespace cdp::session
