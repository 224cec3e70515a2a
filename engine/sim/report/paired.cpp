#include "report/paired.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "report/format.hpp"

namespace cdp::report {

// ---- Tables and JSON --------------------------------------------------------------------------

namespace {

// Steps to two decimals, without the "-0.00" that a tiny negative rounding error would print.
std::string steps(double v) {
  const std::string s = fixed(v, 2);
  return s == "-0.00" ? "0.00" : s;
}

std::string ci_header(const std::vector<PairedDifference>& d) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g%% CI", 100 * (d.empty() ? 0.95 : d.front().level));
  return buf;
}

// The columns both tables share, from "method - baseline" on.
std::string comparison_cells(const PairedDifference& r) {
  std::ostringstream md;
  const std::string ci =
      std::isnan(r.ci.low) ? "n/a" : "[" + steps(r.ci.low) + ", " + steps(r.ci.high) + "]";
  md << r.method << " - " << r.baseline << " | " << r.pairs << " | " << steps(r.mean_difference)
     << " | " << ci << " | " << r.faster << " | " << r.same << " | " << r.slower << " |\n";
  return md.str();
}

}  // namespace

std::string paired_markdown_table(const std::vector<PairedDifference>& d) {
  std::ostringstream md;
  md << "| map | method - baseline | pairs | mean difference | " << ci_header(d)
     << " | faster | same | slower |\n"
     << "|---|---|--:|--:|--:|--:|--:|--:|\n";
  for (const auto& r : d) {
    if (r.strategy == -1) md << "| " << r.map << " | " << comparison_cells(r);
  }
  return md.str();
}

std::string paired_strategy_markdown_table(const std::vector<PairedDifference>& d) {
  std::ostringstream md;
  md << "| map | strategy | method - baseline | pairs | mean difference | " << ci_header(d)
     << " | faster | same | slower |\n"
     << "|---|---|---|--:|--:|--:|--:|--:|--:|\n";
  for (const auto& r : d) {
    if (r.strategy == -1) continue;
    md << "| " << r.map << " | " << r.strategy << " " << r.strategy_name << " | "
       << comparison_cells(r);
  }
  return md.str();
}

std::string paired_json(const std::vector<PairedDifference>& d) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& r : d) {
    list.push_back({{"map", r.map},
                    {"method", r.method},
                    {"baseline", r.baseline},
                    {"strategy", r.strategy},
                    {"strategy_name", r.strategy_name},
                    {"pairs", r.pairs},
                    {"mean_method", r.mean_method},
                    {"mean_baseline", r.mean_baseline},
                    {"mean_difference", r.mean_difference},
                    {"ci", {{"low", r.ci.low}, {"high", r.ci.high}}},
                    {"level", r.level},
                    {"faster", r.faster},
                    {"same", r.same},
                    {"slower", r.slower}});
  }
  return list.dump(2);
}

// ---- Files -------------------------------------------------------------------------------------

namespace {

// STEM.md: what the numbers are, the pooled table and the per-strategy one.
std::string paired_markdown(const std::vector<PairedDifference>& d, const std::string& method) {
  std::ostringstream md;
  md << "# The " << method << " seeker against each baseline, start by start\n\n"
     << "Each start (map, strategy, episode) is played by every method; the difference is the "
     << method
     << " seeker's steps to catch minus the baseline's (an escape counts as the step limit), so a "
        "negative difference means the "
     << method
     << " seeker caught the hider sooner. Intervals: percentile "
        "bootstrap, 10000 resamples of the starts within each strategy, seed 1.\n\n"
     << paired_markdown_table(d) << "\n## Per strategy\n\n"
     << paired_strategy_markdown_table(d);
  return md.str();
}

// STEM.dat: one block per baseline (gnuplot's `index`), a line per map: its number, name,
// mean difference and interval.
std::string paired_data(const std::vector<PairedDifference>& d,
                        const std::vector<std::string>& baselines) {
  std::ostringstream dat;
  for (std::size_t b = 0; b < baselines.size(); ++b) {
    dat << (b ? "\n\n" : "") << "# cdp - " << baselines[b] << ": x map mean low high\n";
    int x = 0;
    for (const auto& r : d) {
      if (r.strategy >= 0 || r.baseline != baselines[b]) continue;
      dat << x++ << ' ' << gp_quote(r.map) << ' ' << exact(r.mean_difference) << ' '
          << exact(r.ci.low) << ' ' << exact(r.ci.high) << "\n";
    }
  }
  return dat.str();
}

// STEM.gp: a panel per baseline, each map's mean paired difference with its interval, and
// the zero line: a point whose bar stays clear of the line is a difference the study can see.
std::string paired_script(const std::string& method, const std::string& stem,
                          const std::vector<std::string>& baselines, const std::string& terminal,
                          int map_count) {
  std::ostringstream gp;
  const int width = std::max(700, 200 + 110 * map_count) * static_cast<int>(baselines.size());
  gp << "# The " << method << " seeker minus each baseline, start by start, from " << stem
     << ".dat (written by cdp-sim).\n"
     << "# Restyle freely and redraw with:  gnuplot " << stem << ".gp   (in this folder)\n"
     << "set encoding utf8\n"
     << "set terminal " << terminal << " size " << width << ",520"
     << (terminal == "pngcairo" ? " font \",11\"" : "") << "\n"
     << "set output '" << stem << ".png'\n"
     << "set termoption noenhanced\n"
     << "set multiplot layout 1," << baselines.size()
     << " title \"Mean paired difference in steps to catch, 95% bootstrap interval (below 0: the "
     << method << " seeker catches sooner)\"\n"
     << "set grid ytics\n"
     << "set xtics rotate by -30 nomirror\n"
     << "set xrange [-0.6:" << map_count - 0.4 << "]\n"
     << "unset key\n";
  for (std::size_t b = 0; b < baselines.size(); ++b) {
    gp << "set title " << gp_quote(method + " - " + baselines[b]) << "\n"
       << "set ylabel 'steps'\n"
       << "plot '" << stem << ".dat' index " << b
       << " using 1:3:4:5:xtic(2) with yerrorbars pt 7 ps 1.3 lw 2 lc rgb '#2166ac', \\\n"
       << "     0 with lines lt -1 lw 1.5  # the zero line, inside the axis's range whatever the "
          "data\n";
  }
  gp << "unset multiplot\n";
  return gp.str();
}

}  // namespace

std::string write_paired(const std::filesystem::path& dir, const std::vector<EpisodeRow>& rows,
                         const std::string& method, const std::string& left_out,
                         const std::string& stem, const FigureOptions& figure,
                         std::string& figure_warning) {
  std::vector<PairedDifference> d = paired_differences(rows, method);
  std::erase_if(d, [&](const PairedDifference& x) { return x.baseline == left_out; });
  for (const char* ext : {".md", ".json", ".dat", ".gp", ".png"})
    std::filesystem::remove(dir / (stem + ext));
  if (d.empty()) return "";
  write_text(dir / (stem + ".md"), paired_markdown(d, method));
  // A blank line ends the file, as it always has, so that a rerun's file compares equal.
  write_text(dir / (stem + ".json"), paired_json(d) + "\n\n");
  std::vector<std::string> baselines, maps;
  for (const auto& r : d) {
    add_once(baselines, r.baseline);
    add_once(maps, r.map);
  }
  const Gnuplot gnuplot = find_gnuplot(figure);
  write_text(dir / (stem + ".dat"), paired_data(d, baselines));
  write_text(dir / (stem + ".gp"), paired_script(method, stem, baselines, gnuplot.script_terminal(),
                                                 static_cast<int>(maps.size())));
  figure_warning = draw_figure(dir, stem, gnuplot);
  return paired_markdown_table(d);
}

}  // namespace cdp::report
