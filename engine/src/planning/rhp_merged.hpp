#pragma once
// The merged search of Alg. 1 and Eq. 2 (RhpPlanner::search_merged; docs/method.md, "Two
// searches, one answer"). It solves the literal tree of search_tree as a dynamic programme over
// a DAG per depth, with the bank's precomputed action tables instead of the behaviour trees, and
// gives the same plan: the same best branches, integer cost parts, values and tie-breaks
// (tests/engine/rhp_planner_test.cpp). Not part of the library's interface.
//
// Why merging states is exact. The numbered arguments are referred to from the code.
//
// (1) Solving the DAG. A state is the depth, the seeker's cell, a heading code (2) and the
// hider's chain (3). The best branch below a state is found depth first: a state's children are
// solved before it, and a child met again (merged) is already solved, since a state's
// descendants lie deeper than it. A candidate branch is taken when strictly better than the best
// so far: a smaller value, or an equal value ending sooner, as better() in the tree, so that the
// first in action order wins among equals, as in the tree. What a state offers the one above is
// its best with the cone penalty of arriving there; a caught branch keeps its penalties in its
// parts, as in the tree.
//
// (2) The seeker's heading in a key. Its heading matters to the future only through the hider: a
// hider that sees the seeker remembers its pose, heading included, and evades out of that cone.
// A move sets a new heading, so an old heading can only reach a sighting through a chain of
// stays, along which the hider follows its chain (it sees nothing before it sees the seeker).
// When no pose of the chain at depths d+1 .. D-1 sees the seeker's cell, every heading of the
// seeker there has the same future, and the key drops it (code 8): whatever the seeker does, the
// hider follows the same chain until the seeker's first move, after which both seekers have the
// same pose.
//   When some pose of the chain sees the seeker's cell, let m be the first depth at which one
// does. A seeker staying there until m is seen at m, and the hider remembers its heading from
// then on; one that moves before m is never seen with its old heading. If m is D - 1, the
// hider's last decision, the heading counts only through that decision, the evasive step from
// the seeker's pose: two headings with the same evasive step there give the hider the same pose
// at D, and nothing after D is decided, so they have the same future. The key then holds that
// step (codes 9 .. 17) instead of the heading. Otherwise (m < D - 1) it holds the heading (codes
// 0 .. 7). Which of the three kinds of code a state gets depends on its cell and chain only, so
// states of one kind are never merged with states of another.
//
// (3) The hider's chains. Until it sees the seeker, the hider moves the same whatever the seeker
// does: from a hider state (pose, remembered seeker pose) at depth t, its poses at depths t .. D
// when it sees nothing are one sequence, its chain. Two hider states with the same chain have
// the same future under every seeker action sequence, by induction over the depth: at each depth
// both stand on the same pose, so both see the seeker or neither does; if both see it, both
// remember that same seeker pose and are the same state from then on; if neither does, both take
// the next pose of their common chain, and their chains from there are the rest of it. What a
// branch costs (catches, cone penalties, distances at the end) depends only on the poses, so
// both give every branch the same parts and value, and the same best branch with the same
// tie-breaking. The merged search therefore keys a state by its chain, not by the hider's
// memory: a remembered seeker pose counts only as far as it changes the hider's moves before the
// horizon. Chains are numbered per depth, exactly: a chain at depth t is its pose at t and the
// number of its rest at depth t + 1, and at depth D its pose alone, so two hider states get the
// same number exactly when their chains are the same sequence. Each chain keeps one hider state
// that has it (any does, by the above), the number of its rest, and the union of what the hider
// sees from its poses at depths t .. D - 1 (where the hider still decides), as bits over the
// seeker's reach (4): the only cells the search asks it about.
//
// (4) The seeker's reach, numbered locally. A move changes the row and the column by at most
// one, so the seeker's cells at depths 0 .. D - 1 (the states' depths) lie in the square of side
// 2D - 1 around its cell; a cell's local number is its place in that square, and a move adds a
// fixed offset to it. No search of the reach is needed, and a state's neighbours are the world's
// own table.
//
// (5) Sharing a search between strategies. The strategy enters the search only through its
// unseen actions, bank.unseen_action(i, node), and the search asks for them in one place alone,
// which notes every node it asks about (once). The evasion rule reads them too: under the
// paper's rule a hider at its spot (the one node where its unseen action is Stay) stays whatever
// it sees; the rule reads the strategy only through its unseen action at that node, noted as
// asked, so sharing stays exact. The search for strategy i is thus a deterministic function of
// the situation and of the strategy's unseen actions at the nodes it noted, each one's answer
// deciding what it asks next. So when strategy j takes the same unseen action as an already
// searched strategy r at every node r's search asked about, j's search would ask the same
// questions in the same order, get the same answers and end with the same best branches, parts
// and paths: they are copied from r's. Near the hider, strategies bound for different spots
// often move alike (they part at the Critical Decision Points), so this saves whole searches.
//
// (6) The leaves, scored together. The nine leaves below a state of depth D - 1 share the
// hider's next pose: its CDP distance, and whether it is near a CDP (for the cone penalty), are
// the same for all nine. They are taken as integer keys, task * 16 + action, or the action alone
// for a catch, the least key being the best leaf: with lambda2 > 0 a leaf's value, lambda1 * cdp
// + lambda2 * task, never decreases with its task (cdp is the same for all nine), and a catch
// (value 0) beats every other leaf (value >= lambda2 > 0, the task being at least 1 away from
// the hider); among equals the first in action order wins, as in the tree. Two tasks could only
// give the same value if rounding merged them, which is checked (else, and at the root, the
// leaves are compared by value one by one).
//   Where the seeker is gap >= 2 steps from the hider's pose at D, no leaf catches, and each
// move's distance to it is gap - 1, gap or gap + 1 (the distance table counts the same moves,
// which go both ways, so some move gains a step and none gains two): the least key is then that
// of the first move in action order that gains a step without drawing a cone penalty, when there
// is one, and the search for it stops there (most leaf states end after a few moves instead of
// nine).
//
// (7) The leaves' distances. A leaf reads the distance from the hider's pose at D to the seeker's
// cell at D - 1 and at D, which lie in the square of side 2D + 1 around the seeker's cell. On a
// map that keeps all pairs these are the table's; on a larger one each hider node at D gets a
// breadth-first search of its own that stops as soon as it has reached every cell of that
// square, so a decision costs what lies between the two, not the map's size.
//
// cdp-watch does not use this search: it scores the seeker's own view, so the seeker's heading
// always counts against (2), and its branches add a term per step; it has its own exact search
// (rhp_watch.cpp).

#include <array>
#include <cstdint>
#include <limits>
#include <vector>

#include "cdp/planning/rhp_planner.hpp"
#include "planner_context.hpp"

namespace cdp::detail {

class MergedSearch {
 public:
  // One decision's search. The bank, the config and the context must outlive it.
  MergedSearch(const PolicyBank& bank, const RhpConfig& config, const RhpPlanner::Context& ctx,
               const Pose& seeker, const Pose& hider);

  // Alg. 1, lines 10-22, for every strategy of the bank: the best branch under each first
  // action. Returns the number of states expanded.
  long run();
  // After run(): per strategy and first action, the best branch's parts and its actions.
  const std::vector<std::vector<CostParts>>& first_action_parts() const;
  const std::vector<std::vector<std::vector<Action>>>& first_action_paths() const;
  // The hider under a strategy along the seeker poses `seekers` (one fewer step than poses):
  // predict() step by step, on node numbers, as the search predicts it.
  void walk_hider(int strategy, const std::vector<Pose>& seekers, std::vector<Pose>& out);

  // Everything on node numbers: the same rules as predict() and the literal tree, without
  // converting cells in the inner loop.
  struct Hider {
    int node = -1;
    Heading heading = Heading::E;
    int estimate = -1;  // the remembered seeker pose as node * 8 + heading, or -1
  };
  static constexpr std::size_t kNoSlots = std::numeric_limits<std::size_t>::max();
  // A hider's chain at a depth t (3).
  struct Chain {
    Hider hider;
    int next;                      // the chain of depth t + 1 it continues in, -1 at depth D
    std::size_t sees;              // offset of the union's words in chain_bits
    std::size_t slots = kNoSlots;  // offset of the index of the states with this chain, when any
    int cdp = 0;                   // the CDP term of its pose at t (0 without one)
    bool near = false;             // whether that pose is near a CDP (for the cone penalty)
  };
  // The best branch below a state, packed: its value, and its integer parts in one word (task in
  // bits 0-31, CDP distance 32-47, cone steps 48-55, end depth 56-62, bit 63 a catch), so that
  // choosing the best of nine is a few conditional moves rather than branches.
  struct Best {
    double value = std::numeric_limits<double>::infinity();
    std::uint64_t info = std::uint64_t{0x7f} << 56;  // no branch yet: an end beyond every depth
  };
  static constexpr int kEnd = -2;  // no state below: a catch or a leaf
  // A state of the DAG (1).
  struct State {
    int local;        // the seeker's node, locally numbered (4)
    Heading heading;  // the seeker's heading
    Action best_action = Action::Stay;
    bool penalty = false;   // arriving here draws the cone penalty
    int chain = 0;          // the hider's chain at this depth
    int best_child = kEnd;  // the state below the best action, kEnd for a catch or a leaf
    Best in;                // the best branch below, with the penalty of arriving here
  };
  // Dense index of the states: each chain that states of the next depth have gets a block of
  // slots, one per seeker code (local node, heading code 0..17), each holding the state with that
  // seeker and that chain, valid when stamped with the current run. Blocks are handed out from
  // one pool per run, so nothing is cleared between runs.
  struct Slot {
    std::uint32_t stamp = 0;
    int state = -1;
  };
  // A strategy searched in full, with the range of asked_log its search asked about (5).
  struct Searched {
    int strategy;
    std::size_t begin, end;
  };
  // Every buffer the search reuses. One instance per thread: they keep their capacity across
  // decisions, so that a decision allocates only the plan it returns.
  struct Buffers {
    // The nodes whose unseen action the current strategy's search asked about (5).
    std::vector<std::uint32_t> asked_mark;  // node -> the run that noted it
    std::uint32_t asked_run = 0;
    std::vector<int> asked;
    std::vector<int> asked_log;  // the asked nodes of the searched strategies, one after another
    std::vector<Searched> searched;
    // The hider's chains (3), per depth.
    std::vector<std::vector<Chain>> chains;
    std::vector<StampedMap<int>> chain_of;     // hider code -> chain
    std::vector<StampedMap<int>> chain_named;  // (pose, next chain) -> chain
    std::vector<std::uint64_t> chain_bits;     // the chains' unions of sight
    std::vector<std::uint64_t> view;           // one pose's sight, as bits over the reach (4)
    // The seeker's reach (4): local number -> node, -1 where no playable cell.
    std::vector<int> box_node;
    // The leaves' distances (7): the seeker's nodes at depths D - 1 and D, marked per search,
    // and the rows of the hider's nodes at D, per node.
    std::vector<int> leaf_targets;
    std::vector<std::uint32_t> leaf_target_mark;
    std::uint32_t leaf_target_stamp = 0;
    StampedMap<int> leaf_row_of;
    std::vector<std::vector<std::uint16_t>> leaf_rows;
    std::size_t leaf_rows_used = 0;
    // The states, per depth, and their dense index.
    std::vector<std::vector<State>> layers;
    std::vector<Slot> slots;
    std::uint32_t stamp = 0;
    // The result: per strategy and first action, the best branch's parts and actions.
    std::vector<std::vector<CostParts>> first_parts;
    std::vector<std::vector<std::vector<Action>>> first_paths;
  };

 private:
  // What a state's actions read: its depth, the seeker's node and heading, and the hider.
  struct Here {
    int depth;
    int local;   // the seeker's node, locally numbered (4)
    int seeker;  // and in the world
    Heading heading;
    Hider hider;
    const Chain* chain;    // the hider's (chains of this depth do not grow while it is solved)
    bool sighted;          // the hider sees the seeker here
    const int* neighbors;  // the seeker's, by action (-1 where illegal)
    std::uint32_t legal;   // the seeker's legal moves, one bit per action
  };
  // The best of a state's actions so far.
  struct Choice {
    Best best;
    // Its child state in bits 0-31 (kEnd for a catch or a leaf), its action above.
    std::uint64_t move = static_cast<std::uint32_t>(kEnd);
  };
  // The hider's chain at depth d + 1 below a state of depth d, copied: the vectors it lives in
  // may grow while the state's children are solved.
  struct NextChain {
    int id;
    Hider hider;
    bool near;
    std::size_t sees;   // offset in chain_bits
    std::size_t slots;  // offset of its block of slots
  };
  // The hider's pose at D below a state of depth D - 1, and its CDP terms (6).
  struct LeafHider {
    Hider hider;
    int cdp;
    bool near;
    const std::uint16_t* to;  // the distances from its node, by node (7)
  };

  void reset_buffers();
  bool share_earlier_search(int strategy);  // (5)
  // Alg. 1, lines 10-22, for one strategy: the DAG below the root, and each first action's best
  // branch.
  void search_strategy(int strategy);
  void begin_strategy(int strategy);
  void follow_best_branches(int strategy);

  // The hider model: predict() on node numbers.
  Action unseen_action(int strategy, int node);
  Action evasive(int node, int seen) const;
  Hider respond(int strategy, const Hider& h, int seen);

  // The chains (3).
  int chain_at(int depth, const Hider& h);
  int new_chain(int depth, const Hider& state, int next);
  void see_reach(const Hider& state, std::vector<std::uint64_t>& bits) const;

  // Eq. 2's numerator for a branch: lambda1 * cdp + lambda2 * task, 0 for a catch.
  double eq2_value(bool caught, int cdp, int task) const {
    return caught ? 0.0 : lambda_cdp_ * cdp + lambda_task_ * task;
  }

  // The dynamic programme (1). `Leaf` tells whether d is D - 1, so that the leaf states, half of
  // all, are solved by a separate, non-recursive body that the compiler can inline; `Root`
  // whether d is 0, the one state that also keeps the best branch under each first action.
  template <bool Leaf, bool Root>
  void solve(int depth, int k);
  template <bool Root>
  void consider(Choice& choice, Action a, double value, std::uint64_t info, int child);
  void offer_up(State& out, bool penalty, Choice choice) const;

  // The leaves of a state of depth D - 1 (6).
  template <bool Root>
  void score_leaves(const Here& here, Choice& choice);
  LeafHider leaf_hider(const Here& here);
  int first_gaining_move(const Here& here, const LeafHider& leaf) const;
  int least_leaf_key(const Here& here, const LeafHider& leaf) const;
  template <bool Root>
  void score_leaves_by_value(const Here& here, const LeafHider& leaf, Choice& choice);

  // The children of a state above depth D - 1.
  template <bool Root>
  void expand_children(const Here& here, Choice& choice);
  NextChain next_chain(const Here& here);
  std::size_t seeker_code(int depth, const NextChain& next, int local1, int s1,
                          Heading heading1) const;
  const std::uint16_t* leaf_row(int node);  // (7)
  int child_state(int depth, const NextChain& next, int local1, int s1, Heading heading1,
                  std::size_t code);

  const PolicyBank& bank_;
  const RhpConfig& config_;
  const RhpPlanner::Context& ctx_;
  const World& w_;
  const VisibilityTable& vis_;
  const DistanceTable& dist_;
  const int D_;
  const int n_;
  const bool cdp_term_;  // the CDP term and the cone penalty count (some CDP in the radius)
  const CatchRule catch_rule_;
  const EvasionRule evasion_;
  const Pose root_hider_pose_;
  const Hider root_hider_;
  const Heading root_heading_;
  const int root_node_;
  const Cell root_cell_;
  const int side_;                              // of the seeker's reach (4)
  const int root_local_;                        // the root's local number
  std::array<int, kActionCount> local_step_{};  // the change of local number a move makes
  const std::size_t words_;                     // of a set of nodes as bits
  const std::size_t per_chain_;                 // slots per chain block
  const double lambda_cdp_, lambda_task_;
  const int cone_penalty_;
  const bool fast_leaves_;  // the leaves' integer keys are exact (6)
  Buffers& buf_;

  long expanded_ = 0;
  // The current strategy's search.
  int strategy_ = 0;
  std::size_t slots_used_ = 0;
  std::array<int, kActionCount> root_child_{};  // the state below each first action
  CostParts* first_ = nullptr;                  // the parts under each first action
};

}  // namespace cdp::detail
