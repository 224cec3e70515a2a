// cdp-sim: maps, validation, pictures and headless games on the command line.
//
//   cdp-sim maps                          the maps with size, objects and hiding spots
//   cdp-sim validate FILE...              exit 0 on good maps, 1 with the error otherwise
//   cdp-sim render --map MAP --out F.png  the map as a picture, hiding spots marked
//   cdp-sim play --map MAP --strategy K --seed S
//                                         one game, printed as text frames
//   cdp-sim experiment --maps all --methods cdp,distance,random --episodes 20 --out DIR
//                                         the simulation study (Fig. 5); --shard i/N, --jobs J
//   cdp-sim merge --out DIR SHARD_DIR...  the shards' results as one study
//   cdp-sim sweep --out DIR               the sensitivity sweep over the open choices
//   cdp-sim import-ros MAP.yaml --cell M --out maps/NAME.yaml
//                                         a ROS map_server map as a map file of ours
//
// MAP is a map's name (a file in the maps folder) or a path to a map file (ours, or a ROS
// map_server yaml, imported on the fly with import-ros's defaults).

#include <CLI/CLI.hpp>
#include <array>
#include <cstdlib>
#include <iostream>

#include "cdp/inference/environment.hpp"
#include "cdp/io/map_file.hpp"
#include "cdp/io/render.hpp"
#include "cdp/planning/seekers.hpp"
#include "cdp/world/world.hpp"
#include "commands.hpp"

namespace {

std::filesystem::path default_maps_dir() {
  if (const char* env = std::getenv("CDP_MAPS_DIR"); env && *env) return env;
  return CDP_DEFAULT_MAPS_DIR;
}

int list_maps(const std::filesystem::path& dir) {
  const auto files = cdp::list_map_files(dir);
  if (files.empty()) {
    std::cerr << "no map files in " << dir.string() << "\n";
    return 1;
  }
  int status = 0;
  for (const auto& f : files) {
    try {
      const cdp::World world(cdp::load_map_file(f));
      const auto& m = world.map();
      std::cout << m.name << "  " << m.grid.rows() << "x" << m.grid.cols() << " cells, "
                << world.node_count() << " playable, fov " << m.field_of_view.angle_degrees
                << " deg / " << m.field_of_view.range_cells << " cells\n  objects:";
      for (const auto& o : m.grid.object_names()) std::cout << " " << o;
      std::cout << "\n  hiding spots:";
      for (std::size_t k = 0; k < m.hiding_spots.size(); ++k)
        std::cout << " " << k << ":" << m.hiding_spots[k].name;
      std::cout << "\n";
    } catch (const std::exception& e) {
      std::cerr << e.what() << "\n";
      status = 1;
    }
  }
  return status;
}

int validate(const std::vector<std::string>& files) {
  int status = 0;
  for (const auto& f : files) {
    try {
      const cdp::World world(cdp::load_map_file(f));
      std::cout << f << ": ok (" << world.map().grid.rows() << "x" << world.map().grid.cols()
                << ", " << world.node_count() << " playable cells, "
                << world.map().hiding_spots.size() << " hiding spots)\n";
    } catch (const std::exception& e) {
      std::cerr << e.what() << "\n";
      status = 1;
    }
  }
  return status;
}

int cdp_heatmap(const std::filesystem::path& map_file, const std::filesystem::path& out, int theta,
                int cell_pixels) {
  const auto env = cdp::Environment::build(cdp::load_map_file(map_file), {}, theta);
  cdp::RenderOptions o;
  o.cell_pixels = cell_pixels;
  cdp::write_png(cdp::render_cdp_heatmap(*env->world, *env->cdp, o), out);
  const auto& crit = env->cdp->critical_nodes();
  std::cout << env->world->map().name << ": " << crit.size() << " CDPs (strategy_div >= " << theta
            << ") of " << env->world->node_count() << " free cells, " << env->bank->size()
            << " strategies\n";
  std::array<int, cdp::kActionCount + 1> histogram{};
  for (int n = 0; n < env->world->node_count(); ++n)
    ++histogram[static_cast<std::size_t>(env->cdp->divergence(n))];
  std::cout << "strategy_div histogram:";
  for (int v = 1; v <= cdp::kActionCount; ++v) {
    if (histogram[static_cast<std::size_t>(v)])
      std::cout << "  " << v << ": " << histogram[static_cast<std::size_t>(v)];
  }
  std::cout << "\nwrote " << out.string() << "\n";
  return 0;
}

int render(const std::filesystem::path& map_file, const std::filesystem::path& out,
           int cell_pixels) {
  const cdp::World world(cdp::load_map_file(map_file));
  cdp::RenderOptions o;
  o.cell_pixels = cell_pixels;
  cdp::write_png(cdp::render_map(world, o), out);
  std::cout << "wrote " << out.string() << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"cdp-sim: hide-and-seek with Critical Decision Points, headless"};
  app.require_subcommand(1);
  std::string maps_dir = default_maps_dir().string();
  app.add_option("--maps-dir", maps_dir,
                 "Folder of named maps (default: the repository's maps/, or $CDP_MAPS_DIR)");

  auto* maps_cmd = app.add_subcommand("maps", "List the maps with size, objects and hiding spots");

  std::vector<std::string> validate_files;
  auto* validate_cmd =
      app.add_subcommand("validate", "Check map files; exit 1 with the error when one is bad");
  validate_cmd->add_option("files", validate_files, "Map files")->required();

  std::string render_map_name, render_out;
  int cell_pixels = 24;
  auto* render_cmd = app.add_subcommand("render", "Draw a map as a PNG, hiding spots marked");
  render_cmd->add_option("--map", render_map_name, "Map name or file")->required();
  render_cmd->add_option("--out", render_out, "PNG file to write")->required();
  render_cmd->add_option("--cell-pixels", cell_pixels, "Pixels per cell")
      ->check(CLI::Range(4, 200));

  std::string cdp_map_name, cdp_out;
  int theta = cdp::kPaperTheta;
  auto* cdp_cmd = app.add_subcommand(
      "cdp", "Compute the Critical Decision Points (Eq. 1) and draw their heatmap");
  cdp_cmd->add_option("--map", cdp_map_name, "Map name or file")->required();
  cdp_cmd->add_option("--out", cdp_out, "PNG file to write")->required();
  cdp_cmd->add_option("--theta", theta, "The divergence threshold (the paper: 4)")
      ->check(CLI::Range(1, cdp::kActionCount));
  cdp_cmd->add_option("--cell-pixels", cell_pixels, "Pixels per cell")->check(CLI::Range(4, 200));

  cdp::sim::PlayOptions play;
  auto* play_cmd =
      app.add_subcommand("play", "Play one game between a simulated hider and a seeker");
  play_cmd->add_option("--map", play.map, "Map name or file")->required();
  play_cmd->add_option("--strategy", play.strategy,
                       "The hider's strategy: a hiding spot's name or index");
  play_cmd
      ->add_option("--method", play.method,
                   "The seeker: cdp (the paper's method), distance (Baseline 2), random (Baseline "
                   "1), cdp-watch (ours: cdp "
                   "watching the hider at CDPs and intercepting a learned strategy)")
      ->check(CLI::IsMember(cdp::seeker_methods()));
  play_cmd->add_option("--seed", play.seed, "Seed of the game: one seed, one game");
  play_cmd
      ->add_option("--step-limit", play.step_limit,
                   "Steps before the hider has escaped (default: the map's, else 100)")
      ->check(CLI::Range(1, 100000));
  play_cmd->add_option("--delay-ms", play.delay_ms, "Pause between frames, for watching")
      ->check(CLI::Range(0, 10000));
  play_cmd->add_flag("--quiet", play.quiet, "Print only the outcome");
  play_cmd->add_flag(
      "--tree", play.tree,
      "At each planning decision print the plan's tree (as the inspector shows it) and the action "
      "Baseline 2 takes on the same state");
  cdp::sim::add_method_options(*play_cmd, play.method_options);
  cdp::sim::add_study_options(*play_cmd, play.study);

  cdp::sim::PlanCaseOptions plan_case;
  auto* plan_cmd = app.add_subcommand(
      "plan",
      "Make a decision again from its case file (the inspector's Export case) and print it");
  plan_cmd->add_option("--case", plan_case.case_file, "The decision case, JSON")->required();
  plan_cmd->add_option("--open", plan_case.open,
                       "The node of the literal tree to print, as actions from the root: N,NW");
  plan_cmd->add_option("--depth", plan_case.depth, "Levels below it to print")
      ->capture_default_str()
      ->check(CLI::Range(0, 12));
  plan_cmd->add_option("--max-nodes", plan_case.max_nodes, "At most this many nodes")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));

  cdp::sim::ExperimentOptions exp;
  auto* exp_cmd = app.add_subcommand(
      "experiment", "Run the simulation study (paper IV.C, Fig. 5), or one shard of it");
  exp_cmd
      ->add_option("--maps", exp.maps,
                   "'all' (every map in --maps-dir) or a comma list of map names or files")
      ->capture_default_str();
  exp_cmd
      ->add_option("--methods", exp.methods,
                   "Comma list of seekers: cdp, distance, random, cdp-watch")
      ->capture_default_str();
  exp_cmd
      ->add_option("--episodes", exp.episodes,
                   "Episodes per map, method and hider strategy (the paper: 20)")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000000));
  exp_cmd->add_option("--seed", exp.seed, "Base seed; every episode's seed derives from it")
      ->capture_default_str();
  exp_cmd
      ->add_option("--out", exp.out,
                   "Folder for episodes.csv, summary.json, summary.md and fig5.png")
      ->required();
  exp_cmd
      ->add_option("--shard", exp.shard,
                   "Run only shard i of N (1-based), e.g. 2/4; merge the shards afterwards")
      ->capture_default_str();
  exp_cmd->add_option("--jobs", exp.jobs, "Threads (default: one per hardware thread)")
      ->check(CLI::Range(1, 4096));
  cdp::sim::add_method_options(*exp_cmd, exp.method_options);
  cdp::sim::add_study_options(*exp_cmd, exp.study);
  exp_cmd
      ->add_option("--step-limit", exp.step_limit,
                   "Steps before the hider has escaped (the paper: 100)")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  exp_cmd->add_flag("--map-step-limits", exp.map_step_limits,
                    "Play each map to its own file's step_limit (an imported floor's fits its "
                    "size; --step-limit where a file has none)");

  cdp::sim::SweepOptions sw;
  auto* sweep_cmd = app.add_subcommand("sweep",
                                       "The sensitivity sweep: CDP minus Baseline 2 over the open "
                                       "choices (grid axes crossed, the rest one at a time)");
  sweep_cmd->add_option("--maps", sw.maps, "'all' or a comma list of map names or files")
      ->capture_default_str();
  sweep_cmd
      ->add_option("--episodes", sw.episodes, "Episodes per cell, map, method and hider strategy")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000000));
  sweep_cmd->add_option("--seed", sw.seed, "Base seed; the same starts in every cell")
      ->capture_default_str();
  sweep_cmd
      ->add_option("--out", sw.out,
                   "Folder for sweep.md, sweep.csv, sweep.png, cells.json and cells/")
      ->required();
  sweep_cmd
      ->add_option("--shard", sw.shard,
                   "Run only shard i of N (1-based); join the shards with --merge")
      ->capture_default_str();
  sweep_cmd->add_option("--jobs", sw.jobs, "Threads (default: one per hardware thread)")
      ->check(CLI::Range(1, 4096));
  sweep_cmd
      ->add_option("--step-limit", sw.step_limit,
                   "Steps before the hider has escaped (the paper: 100)")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  sweep_cmd->add_option("--resamples", sw.resamples, "Bootstrap resamples per interval")
      ->capture_default_str()
      ->check(CLI::Range(100, 1000000));
  sweep_cmd->add_option(
      "--grid", sw.grid,
      "A crossed axis, AXIS=V1,V2,... (repeat; default angle=90,120,180 range=8,12,unlimited)");
  sweep_cmd->add_option(
      "--vary", sw.vary,
      "An axis tried one value at a time, AXIS=V1,... (repeat; 'none' for no variants)");
  sweep_cmd->add_option("--merge", sw.merge,
                        "Join these shard folders (run with the same flags) instead of playing");
  cdp::sim::add_method_options(*sweep_cmd, sw.method_options);
  cdp::sim::add_study_options(*sweep_cmd, sw.study);
  sweep_cmd->footer(
      "Axes: angle, range, catch, evasion, noise, likelihood, lambda (L1:L2), theta, cone-penalty, "
      "horizon, "
      "explore-ties, hider-switch, hider-random. The base is the rest of the flags (default: the "
      "paper's "
      "rule set).");

  std::string merge_out;
  std::vector<std::string> merge_dirs;
  auto* merge_cmd =
      app.add_subcommand("merge", "Merge the outputs of experiment shards into one study");
  merge_cmd->add_option("--out", merge_out, "Folder for the merged outputs")->required();
  merge_cmd->add_option("shard_dirs", merge_dirs, "The shards' --out folders")->required();

  cdp::sim::ImportRosOptions ros;
  auto* ros_cmd = app.add_subcommand(
      "import-ros", "Import a ROS map_server map (yaml + PGM/PNG) as a map file of ours");
  ros_cmd->add_option("ros_yaml", ros.ros_yaml, "The map_server yaml")->required();
  ros_cmd
      ->add_option("--out", ros.out,
                   "The map file to write, e.g. maps/lab.yaml (its stem is the map's name)")
      ->required();
  ros_cmd
      ->add_option("--cell", ros.cell_m, "Game cell side in metres (at least the map's resolution)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  ros_cmd->add_option(
      "--keep-around", ros.keep_around,
      "X,Y in metres of the map frame: keep the free region there (default: the largest one)");
  ros_cmd->add_option("--crop", ros.crop,
                      "X0,Y0,X1,Y1 in metres of the map frame: only this rectangle of the map "
                      "counts (the rest is unknown)");
  ros_cmd->add_flag("--keep-outside", ros.keep_outside,
                    "Without --keep-around, keep the largest free region even if it is the "
                    "outside (a region lining a quarter of the image's edge: a yard or the free "
                    "value painted around a building, by default dropped when there is free "
                    "space inside)");
  ros_cmd
      ->add_option("--speckle", ros.speckle_m,
                   "Metres: a lone occupied blob this wide or less, ringed by free space, is "
                   "laser speckle and becomes free")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 10.0));
  ros_cmd
      ->add_option("--streak", ros.streak_m,
                   "Metres: free space narrower than this is a laser streak and becomes "
                   "unknown (a morphological opening)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 10.0));
  ros_cmd->add_flag("--no-clean", ros.no_clean,
                    "Keep the map's speckle and streaks as the image has them");
  ros_cmd
      ->add_option("--spot-keep-off", ros.spot_keep_off,
                   "Steps the hiding spots keep off both start centres (default: a quarter of "
                   "the way between the two starts, at least 3)")
      ->check(CLI::Range(0, 10000));
  ros_cmd
      ->add_option("--free-thresh", ros.free_thresh,
                   "Replace the yaml's free_thresh (for a map whose yaml reads its unmapped grey "
                   "as free)")
      ->check(CLI::Range(0.0, 1.0));
  ros_cmd
      ->add_option("--occupied-thresh", ros.occupied_thresh, "Replace the yaml's occupied_thresh")
      ->check(CLI::Range(0.0, 1.0));
  ros_cmd
      ->add_option("--spot-clearance", ros.spot_clearance,
                   "Metres: a hiding spot lies in a square of free cells at least this wide "
                   "(room for a person; 0: any cell)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 10.0));
  ros_cmd->add_option("--spots", ros.spots, "Hiding spots to choose by occlusion")
      ->capture_default_str()
      ->check(CLI::Range(1, 26));
  ros_cmd->add_option("--fov-angle", ros.fov_angle, "The field of view's angle in degrees")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 360.0));
  ros_cmd->add_option("--fov-range", ros.fov_range, "The field of view's range in cells")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);

  CLI11_PARSE(app, argc, argv);

  try {
    if (*maps_cmd) return list_maps(maps_dir);
    if (*validate_cmd) return validate(validate_files);
    if (*render_cmd)
      return render(cdp::resolve_map(render_map_name, maps_dir), render_out, cell_pixels);
    if (*cdp_cmd)
      return cdp_heatmap(cdp::resolve_map(cdp_map_name, maps_dir), cdp_out, theta, cell_pixels);
    if (*play_cmd) return cdp::sim::play(cdp::resolve_map(play.map, maps_dir), play);
    if (*plan_cmd) return cdp::sim::plan_case(maps_dir, plan_case);
    if (*exp_cmd) return cdp::sim::experiment(maps_dir, exp);
    if (*merge_cmd) return cdp::sim::merge(merge_out, merge_dirs);
    if (*sweep_cmd) return cdp::sim::sweep(maps_dir, sw);
    if (*ros_cmd) return cdp::sim::import_ros(ros);
  } catch (const std::exception& e) {
    std::cerr << "cdp-sim: " << e.what() << "\n";
    return 1;
  }
  return 1;
}
