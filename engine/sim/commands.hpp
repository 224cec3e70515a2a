#pragma once
// The subcommands of cdp-sim, one function each, so main.cpp only wires the command line.

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "cdp/inference/cdp_map.hpp"
#include "cdp/inference/environment.hpp"
#include "cdp/io/ros_map.hpp"
#include "cdp/planning/seekers.hpp"
#include "cdp/study/episode.hpp"
#include "cdp/study/experiment.hpp"

namespace CLI {
class App;
}

namespace cdp::sim {

// The method's settings that play and experiment share: the planner's (Eq. 2's weights, the
// horizon, ...), the belief's and theta. The defaults are the paper's method as docs/method.md
// describes it.
struct MethodOptions {
  SeekerConfig seeker;
  int theta = kPaperTheta;
};
// The flags of seeker_settings.hpp, checked as they are parsed, and --theta.
void add_method_options(CLI::App& command, MethodOptions& options);

// The rules and the study's design, shared by play, experiment and sweep: a rule set by name,
// each of its rules overridable, how starts are drawn, and how the simulated hider departs
// from the bank. The defaults are the paper's rule set and the study design of
// docs/results.md.
struct StudyOptions {
  std::string rules = "paper";
  std::string catch_rule;      // empty: the rule set's
  std::string evasion;         // empty: the rule set's
  std::string view_angle;      // degrees; empty: the rule set's
  std::string view_range;      // cells, "unlimited" or "map"; empty: the rule set's
  double noise = 0;            // the design's observation noise
  std::string starts = "map";  // "map" (the whole playable area) or "spawn" (the map's spawn areas)
  int min_start_distance = -1;  // < 0: kStudyMinStartDistance with map starts, 0 with spawn
  HiderModel hider;
};
void add_study_options(CLI::App& command, StudyOptions& options);
// Throw std::invalid_argument naming the flag and the value when one does not parse.
Rules study_rules(const StudyOptions& options);
EpisodeDesign episode_design(const StudyOptions& options, int step_limit);

struct PlayOptions {
  std::string map;
  std::string strategy = "0";
  std::string method = "random";
  std::uint64_t seed = 1;
  std::optional<int> step_limit;  // none: the map's (its file's step_limit, else the paper's 100)
  int delay_ms = 0;
  bool quiet = false;  // print only the outcome
  bool tree = false;  // print the plan behind each planning decision, and Baseline 2's action there
  MethodOptions method_options;
  StudyOptions study;
};

int play(const std::filesystem::path& map_file, const PlayOptions& options);

// A pose as "[row, col] heading", the form every printed frame and plan uses.
std::string pose_text(const Pose& p);
// The plan behind a planning decision, as the inspector's tree shows it, and the action Baseline
// 2 takes on the same state (plan_text.cpp).
void print_plan(const Environment& env, const Plan& plan, const Eigen::VectorXd& belief,
                const SeekerConfig& config);
// A subtree of the literal tree (RhpPlanner::subtree), a node a line with its strategies below.
void print_subtree(const Environment& env, const Subtree& tree);

// cdp-sim plan --case: a decision case (io/decision_case.hpp) planned again and printed; exit 0
// when the plan is the case's, 3 when it differs.
struct PlanCaseOptions {
  std::string case_file;
  std::string open;  // the path to open, "N,NW"; empty: the root
  int depth = 1;     // levels below it
  int max_nodes = 500;
};
inline constexpr int kPlanDiffers = 3;

int plan_case(const std::filesystem::path& maps_dir, const PlanCaseOptions& options);

// cdp-sim experiment: the simulation study of the paper (IV.C), or one shard of it.
struct ExperimentOptions {
  std::string maps = "all";  // "all" (every map in the maps folder) or a comma list
  std::string methods = "cdp,distance,random";
  int episodes = 20;          // per map, method and strategy (the paper: 20)
  std::uint64_t seed = 1;     // the base of every episode's seed
  std::string out;            // the folder for episodes.csv, summary.*, fig5.*
  std::string shard = "1/1";  // i/N: run every N-th episode, from the i-th
  int jobs = 0;               // threads; 0: one per hardware thread
  int step_limit = 100;
  // Each map to its own file's step_limit (step_limit above where a file has none), instead of
  // one limit for every map.
  bool map_step_limits = false;
  MethodOptions method_options;
  StudyOptions study;
};

int experiment(const std::filesystem::path& maps_dir, const ExperimentOptions& options);

// cdp-sim sweep: the sensitivity sweep (study/sweep.hpp), one shard of it, or (with merge
// folders) its shards joined.
struct SweepOptions {
  std::string maps = "small-dense-room,medium-dense-room,large-sparse-room,crossroad";
  int episodes = 30;  // per cell, map, method and strategy
  std::uint64_t seed = 1;
  std::string out;
  std::string shard = "1/1";
  int jobs = 0;
  int step_limit = 100;
  int resamples = 2000;            // bootstrap resamples per interval
  std::vector<std::string> grid;   // "axis=v1,v2"; empty: the default sweep's
  std::vector<std::string> vary;   // the same; empty: the default's; "none": no variants
  std::vector<std::string> merge;  // shard folders to join instead of running
  MethodOptions method_options;    // the base's seeker
  StudyOptions study;              // the base's rules and design
};

int sweep(const std::filesystem::path& maps_dir, const SweepOptions& options);

// What experiment and sweep share: the map files of --maps, a progress printer, and a clock.
std::vector<std::filesystem::path> chosen_map_files(const std::string& maps,
                                                    const std::filesystem::path& maps_dir);
ProgressCallback progress_printer(const std::string& label, const std::string& unit = "episodes");
double elapsed_seconds(std::chrono::steady_clock::time_point since);

// cdp-sim merge: the shards' episodes.csv into one set of outputs in `out`.
int merge(const std::filesystem::path& out, const std::vector<std::string>& shard_dirs);

// cdp-sim import-ros: a ROS map_server yaml imported as a map file of our format.
struct ImportRosOptions {
  std::string ros_yaml;       // the map_server yaml
  std::string out;            // the map file to write; its stem is the map's name
  double cell_m = 0.3;        // game cell side, metres
  std::string keep_around;    // "X,Y" in metres, or empty for the largest free region
  std::string crop;           // "X0,Y0,X1,Y1" in metres, or empty for the whole image
  bool keep_outside = false;  // may the region kept be the outside
  bool no_clean = false;      // keep SLAM noise as the image has it
  double speckle_m = RosCleanup{}.speckle_m;
  double streak_m = RosCleanup{}.streak_m;
  int spots = 7;           // hiding spots to choose
  int spot_keep_off = -1;  // steps off the start centres; -1: a quarter of the way between
  double spot_clearance = RosImportOptions{}.spot_clearance_m;  // metres of room at a spot
  double free_thresh = -1;                                      // replaces the yaml's when >= 0
  double occupied_thresh = -1;                                  // the same
  double fov_angle = 90;
  double fov_range = 8;
};

int import_ros(const ImportRosOptions& options);

}  // namespace cdp::sim
