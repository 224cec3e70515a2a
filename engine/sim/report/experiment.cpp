#include "report/experiment.hpp"

#include <algorithm>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <tuple>

#include "cdp/study/mechanism.hpp"
#include "report/episodes_csv.hpp"
#include "report/format.hpp"
#include "report/mechanism.hpp"
#include "report/paired.hpp"

namespace cdp::report {

// ---- summary.md and summary.json ---------------------------------------------------------------

std::string summary_markdown_table(const std::vector<SummaryRow>& summary) {
  std::ostringstream md;
  md << "| map | method | episodes | mean steps | se | catch rate | mean identified step | "
        "identified rate | "
        "ms per plan |\n";
  md << "|---|---|--:|--:|--:|--:|--:|--:|--:|\n";
  for (const auto& s : summary) {
    md << "| " << s.map << " | " << s.method << " | " << s.episodes << " | "
       << fixed(s.mean_steps, 2) << " | " << fixed(s.se_steps, 2) << " | " << fixed(s.catch_rate, 3)
       << " | " << fixed(s.mean_identified_step, 2) << " | " << fixed(s.identified_rate, 3) << " | "
       << fixed(s.mean_planning_ms_per_plan, 3) << " |\n";
  }
  return md.str();
}

std::string summary_json(const std::vector<SummaryRow>& summary) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& s : summary) {
    list.push_back({{"map", s.map},
                    {"method", s.method},
                    {"episodes", s.episodes},
                    {"mean_steps", s.mean_steps},
                    {"se_steps", s.se_steps},
                    {"catch_rate", s.catch_rate},
                    {"mean_identified_step", json_or_null(s.mean_identified_step)},
                    {"identified_rate", s.identified_rate},
                    {"mean_planning_ms_per_plan", json_or_null(s.mean_planning_ms_per_plan)}});
  }
  return list.dump(2);
}

namespace {

std::string step_limit_text(std::optional<int> step_limit) {
  return step_limit ? "an escape counts as the step limit, " + std::to_string(*step_limit)
                    : std::string("an escape counts as the step limit");
}

// One map's strategy x method table, so that a method's mean can be traced to the strategies
// that make it (one hard hiding spot can dominate a map's average).
std::string strategy_table(const std::string& map, const std::vector<SummaryRow>& summary,
                           const std::vector<StrategySummaryRow>& by_strategy) {
  std::vector<std::string> methods;
  for (const auto& s : summary) {
    if (s.map == map) methods.push_back(s.method);
  }
  std::map<std::pair<int, std::string>, std::map<std::string, const StrategySummaryRow*>> grid;
  for (const auto& s : by_strategy) {
    if (s.map == map) grid[{s.strategy, s.strategy_name}][s.method] = &s;
  }
  std::ostringstream md;
  md << "\n## " << map << ": mean steps per strategy (± se)\n\n| strategy |";
  for (const auto& m : methods) md << " " << m << " |";
  md << "\n|---|";
  for (std::size_t i = 0; i < methods.size(); ++i) md << "--:|";
  md << "\n";
  for (const auto& [strategy, cells] : grid) {
    md << "| " << strategy.first << " " << strategy.second << " |";
    for (const auto& m : methods) {
      const auto it = cells.find(m);
      if (it == cells.end()) {
        md << " - |";
      } else {
        md << " " << fixed(it->second->mean_steps, 1) << " ± " << fixed(it->second->se_steps, 1)
           << " |";
      }
    }
    md << "\n";
  }
  return md.str();
}

}  // namespace

std::string summary_markdown(const std::vector<SummaryRow>& summary,
                             const std::vector<EpisodeRow>& rows, std::optional<int> step_limit) {
  std::ostringstream md;
  md << "# Simulation study: steps to catch the hider\n\n"
     << "Mean over every ground-truth strategy and episode of a map; "
     << step_limit_text(step_limit)
     << ". se: standard error of the mean. Identified: the belief's most likely strategy was the "
        "true one "
        "from that step to the end. ms per plan: wall-clock planning time per planning "
        "decision.\n\n";
  md << summary_markdown_table(summary);
  const auto by_strategy = summarize_by_strategy(rows);
  std::vector<std::string> maps;
  for (const auto& s : summary) add_once(maps, s.map);
  for (const auto& map : maps) md << strategy_table(map, summary, by_strategy);
  return md.str();
}

// ---- Fig. 5 ------------------------------------------------------------------------------------

namespace {

// fig5.dat: one line per map, then (mean, se) per method; gnuplot's "errorbars" histogram
// reads exactly this layout. A (map, method) with no rows (a partial merge) is NaN, which
// gnuplot leaves out.
std::string figure_data(const std::vector<SummaryRow>& summary,
                        const std::vector<std::string>& maps,
                        const std::vector<std::string>& methods) {
  std::ostringstream dat;
  dat << "# Fig. 5: mean steps to catch and their standard error, per map (rows) and method\n# map";
  for (const auto& m : methods) dat << "  " << m << "_mean " << m << "_se";
  dat << "\n";
  for (const auto& map : maps) {
    dat << gp_quote(map);
    for (const auto& m : methods) {
      const auto it = std::find_if(summary.begin(), summary.end(), [&](const SummaryRow& s) {
        return s.map == map && s.method == m;
      });
      if (it == summary.end()) {
        dat << "  NaN NaN";
      } else {
        dat << "  " << fixed(it->mean_steps, 4) << " " << fixed(it->se_steps, 4);
      }
    }
    dat << "\n";
  }
  return dat.str();
}

std::string figure_script(const std::vector<std::string>& methods, std::optional<int> step_limit,
                          const std::string& terminal, int map_count) {
  std::ostringstream gp;
  const int width = std::max(800, 260 + 200 * map_count);
  gp << "# Fig. 5 of \"Planning with Critical Decision Points\", from fig5.dat (written by "
        "cdp-sim).\n"
     << "# Restyle freely and redraw with:  gnuplot fig5.gp   (in this folder)\n"
     << "set encoding utf8\n"
     << "set terminal " << terminal << " size " << width << ",600"
     << (terminal == "pngcairo" ? " font \",11\"" : "") << "\n"
     << "set output 'fig5.png'\n"
     << "set termoption noenhanced  # map and method names are shown as written\n"
     << "set title \"Mean steps to catch the hider (lower is better)\\nover all hider strategies "
        "and episodes of "
        "each map\"\n"
     << "set ylabel \"mean steps to catch ± standard error\\n(" << step_limit_text(step_limit)
     << ")\"\n"
     << "set style data histograms\n"
     << "set style histogram errorbars gap 2 lw 1.5\n"
     << "set style fill solid 0.85 border -1\n"
     << "set boxwidth 0.9\n"
     << "set grid ytics\n"
     << "set key outside bottom center horizontal\n"
     << "set xtics nomirror\n"
     << "set ytics nomirror\n";
  // With the step limit known, the axis ends just above it and a dashed line marks it: a bar
  // that touches the line is a method that (almost) never catches.
  if (step_limit) {
    gp << "set yrange [0:" << *step_limit * 1.08 << "]\n"
       << "set arrow from graph 0, first " << *step_limit << " to graph 1, first " << *step_limit
       << " nohead dt 2 lc rgb 'gray40'\n";
  } else {
    gp << "set yrange [0:*]\n";
  }
  gp << "plot ";
  for (std::size_t i = 0; i < methods.size(); ++i) {
    const std::size_t col = 2 + 2 * i;
    gp << (i ? ", \\\n     '' " : "'fig5.dat' ") << "using " << col << ":" << col + 1
       << (i ? "" : ":xtic(1)") << " title " << gp_quote(methods[i]);
  }
  gp << "\n";
  return gp.str();
}

// Writes fig5.dat and fig5.gp, then draws fig5.png if gnuplot is there. Returns an empty
// string on success, else why there is no picture.
std::string write_figure(const std::filesystem::path& dir, const std::vector<SummaryRow>& summary,
                         std::optional<int> step_limit, const FigureOptions& options) {
  std::vector<std::string> maps, methods;
  for (const auto& s : summary) {
    add_once(maps, s.map);
    add_once(methods, s.method);
  }
  std::sort(methods.begin(), methods.end());
  const Gnuplot gnuplot = find_gnuplot(options);
  write_text(dir / "fig5.dat", figure_data(summary, maps, methods));
  write_text(dir / "fig5.gp", figure_script(methods, step_limit, gnuplot.script_terminal(),
                                            static_cast<int>(maps.size())));
  if (summary.empty()) {
    std::filesystem::remove(dir / "fig5.png");
    return "no episodes; fig5.png not drawn";
  }
  return draw_figure(dir, "fig5", gnuplot);
}

// The step limit the escapes ended at (all end at it), when `given` is not; none when they ended
// at different steps (each map played to its own limit).
std::optional<int> step_limit_of(const std::vector<EpisodeRow>& rows, std::optional<int> given) {
  if (given) return given;
  std::optional<int> limit;
  for (const auto& r : rows) {
    if (r.result.caught) continue;
    if (limit && *limit != r.result.steps) return std::nullopt;
    limit = r.result.steps;
  }
  return limit;
}

}  // namespace

// ---- Every file
// ----------------------------------------------------------------------------------

OutputReport write_outputs(const std::filesystem::path& dir, std::vector<EpisodeRow> rows,
                           std::optional<int> step_limit, const FigureOptions& figure) {
  std::filesystem::create_directories(dir);
  sort_rows(rows);
  step_limit = step_limit_of(rows, step_limit);
  OutputReport report;
  report.summary = summarize(rows);
  write_episodes_csv(dir / "episodes.csv", rows);
  write_text(dir / "summary.json", summary_json(report.summary) + "\n");
  write_text(dir / "summary.md", summary_markdown(report.summary, rows, step_limit));
  const std::vector<MechanismRow> mechanism = mechanism_rows(rows);
  write_text(dir / "mechanism.md", mechanism_markdown(mechanism));
  write_text(dir / "mechanism.json", mechanism_json(mechanism) + "\n");
  report.figure_warning = write_figure(dir, report.summary, step_limit, figure);
  report.figure_drawn = report.figure_warning.empty();
  for (const auto& [method, left_out, stem] :
       {std::tuple{"cdp", "cdp-watch", "paired"}, std::tuple{"cdp-watch", "", "paired-watch"}}) {
    std::string paired_warning;
    const std::string table =
        write_paired(dir, rows, method, left_out, stem, figure, paired_warning);
    if (!table.empty()) report.paired_table += (report.paired_table.empty() ? "" : "\n") + table;
    if (report.figure_warning.empty() && !paired_warning.empty())
      report.figure_warning = paired_warning;
  }
  return report;
}

}  // namespace cdp::report
