#pragma once
// The game's rules, and the one authoritative step. Both sides move at once; the seeker catches
// the hider when both end a step on one cell or, under the project's rules, when they swap
// cells (they would have passed through each other). The game ends with a catch or at the step
// limit (100 in the paper). After each step each side observes the other's pose only when it is in
// its own field of view. Where the paper leaves a rule open, Rules (rules.hpp) decides; the catch
// is one of those.

#include <memory>
#include <optional>

#include "cdp/game/rules.hpp"
#include "cdp/util/rng.hpp"
#include "cdp/world/world.hpp"

namespace cdp {

inline constexpr int kPaperStepLimit = 100;

enum class Outcome { Running, Caught, Escaped };
std::string_view outcome_name(Outcome o);

struct MatchState {
  Pose hider;
  Pose seeker;
  int step = 0;  // steps played so far
  Outcome outcome = Outcome::Running;
};

// What the hider knows after a step: its own pose and, only when it sees the seeker, the
// seeker's pose.
struct HiderObservation {
  Pose self;
  std::optional<Pose> seeker;
  int step = 0;
};

// What the seeker knows: its own pose and, only when it sees the hider, the hider's pose.
struct SeekerObservation {
  Pose self;
  std::optional<Pose> hider;
  int step = 0;
};

// Where the two sides start. The game's own rule (the default, what the server plays): each
// on a cell of its spawn area. A study may draw from the whole playable area instead and keep
// the two a path distance apart, so that its episodes are not replicates of one scenario (the
// paper does not say how its study's episodes start). Either way the two cells are distinct
// and the two poses out of each other's view, so that no game is decided by its first frame.
struct StartRule {
  bool whole_map = false;  // every playable cell, not the spawn areas
  int min_distance = 0;    // the least shortest-path distance between the two cells, in steps
  // The hider faces the way its cone sees most floor (of equals, the first counter-clockwise
  // from its drawn heading), not the drawn heading. For a person, who otherwise often starts
  // facing a wall with nothing in view and no cue which way to turn; a departure from a random
  // heading that the paper does not specify either way. Off for the simulation study.
  bool hider_faces_open = false;
  friend bool operator==(const StartRule&, const StartRule&) = default;
};

// Start poses drawn by `start` with random headings (the headings drawn too). Throws
// std::invalid_argument naming the map and the rule when no pair of cells satisfies it.
std::pair<Pose, Pose> draw_start(const World& world, Rng& rng, const StartRule& start = {});

class Match {
 public:
  // Precondition: both poses on playable cells, distinct cells, step_limit > 0.
  Match(std::shared_ptr<const World> world, Pose hider, Pose seeker,
        int step_limit = kPaperStepLimit, const Rules& rules = {});

  // A match from draw_start's poses.
  static Match random_start(std::shared_ptr<const World> world, Rng& rng,
                            int step_limit = kPaperStepLimit, const Rules& rules = {},
                            const StartRule& start = {});

  // Plays one step. Throws std::invalid_argument when the game is over or an action is illegal
  // from its mover's cell; a caller with outside input checks is_legal first.
  void step(Action hider, Action seeker);

  bool over() const { return state_.outcome != Outcome::Running; }
  const MatchState& state() const { return state_; }
  int step_limit() const { return step_limit_; }
  const World& world() const { return *world_; }
  const std::shared_ptr<const World>& world_ptr() const { return world_; }
  const Rules& rules() const { return rules_; }

  bool hider_sees_seeker() const { return world_->sees(state_.hider, state_.seeker.cell); }
  bool seeker_sees_hider() const { return world_->sees(state_.seeker, state_.hider.cell); }
  HiderObservation hider_observation() const;
  SeekerObservation seeker_observation() const;

 private:
  std::shared_ptr<const World> world_;
  MatchState state_;
  int step_limit_;
  Rules rules_;
};

}  // namespace cdp
