#include "report/sweep.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "cdp/io/advantage_figure.hpp"
#include "cdp/io/render.hpp"
#include "cdp/util/text.hpp"
#include "report/episodes_csv.hpp"
#include "report/format.hpp"

namespace cdp::report {

std::string sweep_cells_json(const SweepSpec& spec, const std::vector<SweepCell>& cells) {
  const auto axes_json = [](const std::vector<SweepAxis>& list) {
    nlohmann::json a = nlohmann::json::array();
    for (const auto& x : list) a.push_back({{"name", x.name}, {"values", x.values}});
    return a;
  };
  nlohmann::json j = {{"grid", axes_json(spec.grid)},
                      {"vary", axes_json(spec.vary)},
                      {"seed", spec.seed},
                      {"episodes", spec.episodes},
                      {"maps", spec.maps},
                      {"cells", nlohmann::json::array()}};
  for (const SweepCell& c : cells) {
    j["cells"].push_back({{"id", c.id},
                          {"column", c.column_label()},
                          {"variant", c.variant},
                          {"settings", nlohmann::json::parse(sweep_settings_json(c.settings))}});
  }
  return j.dump(2);
}

namespace {

// The columns (grid combinations) and rows (variants) of the table and the figure, in the
// cells' order.
struct Layout {
  std::vector<std::string> columns, rows;
  std::map<std::pair<std::string, std::string>, int> cell;  // (variant, column) -> id
};
Layout layout_of(const std::vector<SweepCell>& cells) {
  Layout l;
  for (const SweepCell& c : cells) {
    const std::string col = c.column_label().empty() ? "all" : c.column_label();
    add_once(l.columns, col);
    add_once(l.rows, c.variant);
    l.cell[{c.variant, col}] = c.id;
  }
  return l;
}

std::string sweep_csv(const std::vector<SweepCell>& cells,
                      const std::vector<SweepResult>& results) {
  std::ostringstream csv;
  csv << "cell,column,variant,map,pairs,mean_cdp,mean_distance,mean_difference,ci_low,ci_high,"
         "faster,same,slower,"
         "cdp_sightings,cdp_catch_rate,distance_catch_rate\n";
  for (const SweepResult& r : results) {
    const SweepCell& c = cells[static_cast<std::size_t>(r.cell)];
    const PairedDifference& d = r.paired;
    csv << c.id << ',' << c.column_label() << ',' << c.variant << ',' << r.map << ',' << d.pairs
        << ',' << fixed(d.mean_method, 3) << ',' << fixed(d.mean_baseline, 3) << ','
        << fixed(d.mean_difference, 3) << ',' << fixed(d.ci.low, 3) << ',' << fixed(d.ci.high, 3)
        << ',' << d.faster << ',' << d.same << ',' << d.slower << ',' << fixed(r.cdp_sightings, 3)
        << ',' << fixed(r.cdp_catch_rate, 3) << ',' << fixed(r.distance_catch_rate, 3) << "\n";
  }
  return csv.str();
}

std::vector<std::string> maps_of(const std::vector<SweepResult>& results) {
  std::vector<std::string> maps;
  for (const auto& r : results) add_once(maps, r.map);
  return maps;
}

// The result of the table's cell (row, col) on `map`; null when there is none or it has no pairs.
const SweepResult* paired_result(const std::vector<SweepResult>& results, const Layout& l,
                                 const std::string& row, const std::string& col,
                                 const std::string& map) {
  const auto it = l.cell.find({row, col});
  if (it == l.cell.end()) return nullptr;
  for (const auto& r : results) {
    if (r.cell == it->second && r.map == map) return r.paired.pairs == 0 ? nullptr : &r;
  }
  return nullptr;
}

// A cell of sweep.md: the mean difference and its interval, bold when it excludes 0.
std::string md_cell(const PairedDifference& d) {
  const bool sig = d.ci.low > 0 || d.ci.high < 0;
  const std::string ci =
      std::isnan(d.ci.low) ? "n/a" : "[" + fixed(d.ci.low, 1) + ", " + fixed(d.ci.high, 1) + "]";
  const std::string v = fixed(d.mean_difference, 1) + " " + ci;
  return sig ? "**" + v + "**" : v;
}

std::string sweep_md(const SweepSpec& spec, const std::vector<SweepCell>& cells,
                     const std::vector<SweepResult>& results) {
  const Layout l = layout_of(cells);
  std::vector<std::string> grid_names;
  for (const auto& a : spec.grid) grid_names.push_back(a.name);
  std::ostringstream md;
  md << "# Sensitivity sweep: the CDP seeker minus Baseline 2\n\n"
     << "Mean paired difference in steps to catch (negative: the CDP seeker catches sooner) with "
        "its 95% "
        "bootstrap interval; **bold** where the interval excludes 0. Columns: "
     << (grid_names.empty() ? std::string("the base") : join(grid_names, " / "))
     << "; rows: the base settings, then one choice changed at a time.\n";
  for (const std::string& map : maps_of(results)) {
    md << "\n## " << map << "\n\n| variant |";
    for (const auto& c : l.columns) md << ' ' << c << " |";
    md << "\n|---|";
    for (std::size_t k = 0; k < l.columns.size(); ++k) md << "--:|";
    md << "\n";
    for (const auto& row : l.rows) {
      md << "| " << row << " |";
      for (const auto& col : l.columns) {
        const SweepResult* r = paired_result(results, l, row, col, map);
        md << ' ' << (r ? md_cell(r->paired) : "-") << " |";
      }
      md << "\n";
    }
  }
  return md.str();
}

cv::Mat sweep_figure(const std::vector<SweepCell>& cells, const std::vector<SweepResult>& results) {
  const Layout l = layout_of(cells);
  std::vector<AdvantagePanel> panels;
  for (const std::string& map : maps_of(results)) {
    AdvantagePanel p{map, l.rows, l.columns, {}};
    for (const auto& row : l.rows) {
      std::vector<AdvantageCell> line;
      for (const auto& col : l.columns) {
        const SweepResult* r = paired_result(results, l, row, col, map);
        if (!r) {
          line.push_back({});
        } else {
          line.push_back({r->paired.mean_difference, r->paired.ci.low, r->paired.ci.high});
        }
      }
      p.cells.push_back(std::move(line));
    }
    panels.push_back(std::move(p));
  }
  AdvantageFigureOptions o;
  o.caption =
      "CDP seeker minus Baseline 2, mean paired steps to catch; outlined: 95% interval excludes 0";
  return render_advantage_figure(panels, o);
}

}  // namespace

std::vector<SweepResult> write_sweep_outputs(const std::filesystem::path& dir,
                                             const SweepSpec& spec,
                                             const std::vector<SweepCell>& cells,
                                             std::vector<std::vector<EpisodeRow>> rows_by_cell,
                                             const BootstrapOptions& bootstrap) {
  std::filesystem::create_directories(dir / "cells");
  write_text(dir / "cells.json", sweep_cells_json(spec, cells) + "\n");
  for (const SweepCell& c : cells) {
    auto& rows = rows_by_cell.at(static_cast<std::size_t>(c.id));
    sort_rows(rows);
    const auto folder = dir / "cells" / std::to_string(c.id);
    std::filesystem::create_directories(folder);
    write_episodes_csv(folder / "episodes.csv", rows);
  }
  const std::vector<SweepResult> results = summarize_sweep(cells, rows_by_cell, bootstrap);
  write_text(dir / "sweep.csv", sweep_csv(cells, results));
  write_text(dir / "sweep.md", sweep_md(spec, cells, results));
  if (!results.empty()) write_png(sweep_figure(cells, results), dir / "sweep.png");
  return results;
}

std::vector<std::vector<EpisodeRow>> merge_sweep_shards(
    const std::vector<std::filesystem::path>& dirs, const std::string& cells_json,
    std::size_t cell_count) {
  for (const auto& d : dirs) {
    std::ifstream in(d / "cells.json", std::ios::binary);
    if (!in)
      throw std::runtime_error((d / "cells.json").string() +
                               ": cannot read (not a sweep's folder?)");
    std::stringstream text;
    text << in.rdbuf();
    if (text.str() != cells_json + "\n") {
      throw std::runtime_error(
          (d / "cells.json").string() +
          ": another sweep's cells (a shard run with other flags, or of another sweep)");
    }
  }
  std::vector<std::vector<EpisodeRow>> rows(cell_count);
  for (std::size_t c = 0; c < cell_count; ++c) {
    std::vector<std::filesystem::path> folders;
    for (const auto& d : dirs) folders.push_back(d / "cells" / std::to_string(c));
    rows[c] = merge_shards(folders);
  }
  return rows;
}

}  // namespace cdp::report
