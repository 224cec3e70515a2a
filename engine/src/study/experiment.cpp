#include "cdp/study/experiment.hpp"

#include <algorithm>
#include <atomic>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <tuple>

#include "cdp/study/mechanism.hpp"
#include "cdp/study/paired.hpp"
#include "cdp/util/text.hpp"

namespace cdp {

// ---- Seeds ---------------------------------------------------------------------------------

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

std::uint64_t fnv1a64(std::string_view s) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const char c : s) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  return h;
}

std::uint64_t episode_seed(std::uint64_t base_seed, std::string_view map, int strategy,
                           int episode) {
  // Each field goes through its own round, so that no two fields can cancel each other out
  // (as map ^ strategy could if they were XORed together first).
  std::uint64_t h = splitmix64(base_seed);
  h = splitmix64(h ^ fnv1a64(map));
  h = splitmix64(h ^ static_cast<std::uint64_t>(static_cast<std::uint32_t>(strategy)));
  h = splitmix64(h ^ static_cast<std::uint64_t>(static_cast<std::uint32_t>(episode)));
  return h;
}

// ---- The work list ---------------------------------------------------------------------------

namespace {

std::vector<std::string> split_commas(std::string_view text) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    std::string_view part = text.substr(start, comma - start);
    while (!part.empty() && part.front() == ' ') part.remove_prefix(1);
    while (!part.empty() && part.back() == ' ') part.remove_suffix(1);
    out.emplace_back(part);
    start = comma + 1;
  }
  return out;
}

bool parse_int(std::string_view s, int& out) {
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && end == s.data() + s.size() && !s.empty();
}

}  // namespace

Shard parse_shard(std::string_view text) {
  const std::size_t slash = text.find('/');
  Shard s;
  if (slash == std::string_view::npos || !parse_int(text.substr(0, slash), s.index) ||
      !parse_int(text.substr(slash + 1), s.count)) {
    throw std::invalid_argument("bad shard '" + std::string(text) + "': expected i/N, as in 2/4");
  }
  if (s.count < 1 || s.index < 1 || s.index > s.count) {
    throw std::invalid_argument("bad shard '" + std::string(text) + "': need 1 <= i <= N");
  }
  return s;
}

std::vector<std::string> parse_methods(std::string_view text) {
  const auto& choices = seeker_methods();
  const std::string choice_list = join(choices, ", ");
  std::vector<std::string> out;
  for (const auto& m : split_commas(text)) {
    if (m.empty()) {
      throw std::invalid_argument("empty method name in '" + std::string(text) +
                                  "' (choices: " + choice_list + ")");
    }
    if (std::find(choices.begin(), choices.end(), m) == choices.end()) {
      throw std::invalid_argument("unknown method '" + m + "' (choices: " + choice_list + ")");
    }
    if (std::find(out.begin(), out.end(), m) != out.end()) {
      throw std::invalid_argument("method '" + m + "' given twice");
    }
    out.push_back(m);
  }
  return out;
}

std::vector<WorkItem> make_work_list(const std::vector<StudyMap>& maps,
                                     const std::vector<std::string>& methods, int episodes,
                                     std::uint64_t base_seed) {
  std::vector<WorkItem> items;
  for (std::size_t m = 0; m < maps.size(); ++m) {
    const int strategies = maps[m].env->bank->size();
    for (const auto& method : methods) {
      for (int k = 0; k < strategies; ++k) {
        for (int e = 0; e < episodes; ++e) {
          items.push_back(WorkItem{m, method, k, e, episode_seed(base_seed, maps[m].name, k, e)});
        }
      }
    }
  }
  return items;
}

std::vector<WorkItem> select_shard(const std::vector<WorkItem>& all, const Shard& shard) {
  if (shard.count < 1 || shard.index < 1 || shard.index > shard.count) {
    throw std::invalid_argument("select_shard: need 1 <= index <= count");
  }
  std::vector<WorkItem> out;
  for (std::size_t k = static_cast<std::size_t>(shard.index - 1); k < all.size();
       k += static_cast<std::size_t>(shard.count)) {
    out.push_back(all[k]);
  }
  return out;
}

// ---- Running -----------------------------------------------------------------------------------

void sort_rows(std::vector<EpisodeRow>& rows) {
  std::sort(rows.begin(), rows.end(), [](const EpisodeRow& a, const EpisodeRow& b) {
    return std::tie(a.map, a.method, a.strategy, a.episode) <
           std::tie(b.map, b.method, b.strategy, b.episode);
  });
}

void run_parallel(std::size_t count, int jobs, const std::function<void(std::size_t)>& play,
                  const ProgressCallback& progress) {
  // Every call writes only its own slot, so the workers share nothing but the two counters and,
  // under a lock, the progress callback and the first error.
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::size_t done = 0;
  std::mutex mutex;
  std::exception_ptr error;
  const auto worker = [&] {
    while (!failed.load()) {
      const std::size_t k = next.fetch_add(1);
      if (k >= count) return;
      try {
        play(k);
        const std::lock_guard lock(mutex);
        ++done;
        if (progress) progress(done, count);
      } catch (...) {
        const std::lock_guard lock(mutex);
        if (!error) error = std::current_exception();
        failed.store(true);
      }
    }
  };
  const int threads =
      std::max(1, std::min<int>(jobs, static_cast<int>(std::max<std::size_t>(count, 1))));
  if (threads == 1) {
    worker();  // no thread for the common small case, and clean stacks in a debugger
  } else {
    std::vector<std::jthread> pool;
    for (int j = 0; j < threads; ++j) pool.emplace_back(worker);
  }  // the jthreads join here
  if (error) std::rethrow_exception(error);
}

EpisodeRow play_item(const std::vector<StudyMap>& maps, const WorkItem& it,
                     const SeekerConfig& config, const EpisodeDesign& design) {
  const Environment& env = *maps.at(it.map).env;
  EpisodeRow row;
  row.map = maps[it.map].name;
  row.method = it.method;
  row.strategy = it.strategy;
  row.strategy_name = env.bank->strategy(it.strategy).name();
  row.episode = it.episode;
  row.seed = it.seed;
  row.result = run_episode(env, it.method, it.strategy, it.seed, config, design);
  // Microseconds are all a wall-clock time here can tell, and the CSV stays readable.
  row.result.planning_ms = std::round(row.result.planning_ms * 1000.0) / 1000.0;
  return row;
}

std::vector<EpisodeRow> run_work(const std::vector<StudyMap>& maps,
                                 const std::vector<WorkItem>& items, const RunOptions& options,
                                 const ProgressCallback& progress) {
  std::vector<EpisodeRow> rows(items.size());
  run_parallel(
      items.size(), options.jobs,
      [&](std::size_t k) { rows[k] = play_item(maps, items[k], options.config, options.design); },
      progress);
  sort_rows(rows);
  return rows;
}

// ---- Aggregation ---------------------------------------------------------------------------

MeanSe mean_and_se(const std::vector<double>& values) {
  MeanSe r;
  const auto n = static_cast<double>(values.size());
  if (values.empty()) return r;
  double sum = 0;
  for (double v : values) sum += v;
  r.mean = sum / n;
  if (values.size() < 2) return r;
  double ss = 0;
  for (double v : values) ss += (v - r.mean) * (v - r.mean);
  r.se = std::sqrt(ss / (n - 1)) / std::sqrt(n);
  return r;
}

std::vector<SummaryRow> summarize(const std::vector<EpisodeRow>& rows) {
  std::map<std::pair<std::string, std::string>, std::vector<const EpisodeRow*>> groups;
  for (const auto& r : rows) groups[{r.map, r.method}].push_back(&r);
  std::vector<SummaryRow> out;
  for (const auto& [key, group] : groups) {
    SummaryRow s;
    s.map = key.first;
    s.method = key.second;
    s.episodes = static_cast<int>(group.size());
    std::vector<double> steps, identified;
    int caught = 0, plans = 0;
    double planning_ms = 0;
    for (const EpisodeRow* r : group) {
      steps.push_back(r->result.steps);
      caught += r->result.caught ? 1 : 0;
      if (r->result.identified_step >= 0) identified.push_back(r->result.identified_step);
      plans += r->result.plans;
      planning_ms += r->result.planning_ms;
    }
    const MeanSe ms = mean_and_se(steps);
    s.mean_steps = ms.mean;
    s.se_steps = ms.se;
    s.catch_rate = static_cast<double>(caught) / s.episodes;
    if (!identified.empty()) s.mean_identified_step = mean_and_se(identified).mean;
    s.identified_rate = static_cast<double>(identified.size()) / s.episodes;
    if (plans > 0) s.mean_planning_ms_per_plan = planning_ms / plans;
    out.push_back(std::move(s));
  }
  return out;
}

std::vector<StrategySummaryRow> summarize_by_strategy(const std::vector<EpisodeRow>& rows) {
  std::map<std::tuple<std::string, int, std::string>, std::vector<const EpisodeRow*>> groups;
  for (const auto& r : rows) groups[{r.map, r.strategy, r.method}].push_back(&r);
  std::vector<StrategySummaryRow> out;
  for (const auto& [key, group] : groups) {
    StrategySummaryRow s;
    std::tie(s.map, s.strategy, s.method) = key;
    s.strategy_name = group.front()->strategy_name;
    s.episodes = static_cast<int>(group.size());
    std::vector<double> steps;
    for (const EpisodeRow* r : group) steps.push_back(r->result.steps);
    const MeanSe ms = mean_and_se(steps);
    s.mean_steps = ms.mean;
    s.se_steps = ms.se;
    out.push_back(std::move(s));
  }
  return out;
}

// ---- Files -----------------------------------------------------------------------------------

namespace {

// The shortest text that reads back as the same double (std::to_chars' promise).
std::string exact(double v) {
  char buf[64];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return ec == std::errc() ? std::string(buf, end) : std::string("nan");
}

std::string fixed(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

std::string csv_field(const std::string& s) {
  // The reader takes one record per line, so a line break could not read back.
  if (s.find_first_of("\r\n") != std::string::npos) {
    throw std::invalid_argument("episodes.csv: a name with a line break: '" + s + "'");
  }
  if (s.find_first_of(",\"") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

// Splits one CSV record (RFC 4180 quoting; records never span lines here, since we write no
// line breaks in names). Returns false on an unterminated quote.
bool split_csv_line(const std::string& line, std::vector<std::string>& fields) {
  fields.clear();
  std::string cur;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cur += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cur += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.push_back(std::move(cur));
      cur.clear();
    } else {
      cur += c;
    }
  }
  fields.push_back(std::move(cur));
  return !quoted;
}

std::ofstream open_out(const std::filesystem::path& file) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error(file.string() + ": cannot write");
  return out;
}

void close_out(std::ofstream& out, const std::filesystem::path& file) {
  out.close();
  if (!out) throw std::runtime_error(file.string() + ": write failed");
}

}  // namespace

void write_episodes_csv(const std::filesystem::path& file, const std::vector<EpisodeRow>& rows) {
  std::ofstream out = open_out(file);
  out << kEpisodesCsvHeader << "\n";
  for (const auto& r : rows) {
    const EpisodeResult& x = r.result;
    out << csv_field(r.map) << ',' << csv_field(r.method) << ',' << r.strategy << ','
        << csv_field(r.strategy_name) << ',' << r.episode << ',' << r.seed << ',' << x.steps << ','
        << (x.caught ? 1 : 0) << ','
        << (x.identified_step >= 0 ? std::to_string(x.identified_step) : std::string()) << ','
        << x.sightings << ',' << x.plans << ',' << x.changed_plans << ',' << x.unseen_sightings
        << ',' << x.cdp_sightings << ',' << exact(x.cdp_entropy_drop) << ',' << x.other_sightings
        << ',' << exact(x.other_entropy_drop) << ',' << exact(x.planning_ms) << "\n";
  }
  close_out(out, file);
}

std::vector<EpisodeRow> read_episodes_csv(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error(file.string() + ": cannot read");
  const auto fail = [&](int line, const std::string& message) {
    throw std::runtime_error(file.string() + ":" + std::to_string(line) + ": " + message);
  };
  std::string line;
  int number = 0;
  std::vector<std::string> f;
  const auto chomp = [&] {
    if (!line.empty() && line.back() == '\r') line.pop_back();  // a file saved on Windows
  };
  if (!std::getline(in, line))
    fail(1, "empty file, expected the header " + std::string(kEpisodesCsvHeader));
  ++number;
  chomp();
  if (line != kEpisodesCsvHeader)
    fail(1, "unexpected header '" + line + "', expected " + std::string(kEpisodesCsvHeader));
  constexpr std::size_t kFields = 18;
  std::vector<EpisodeRow> rows;
  while (std::getline(in, line)) {
    ++number;
    chomp();
    if (line.empty()) continue;
    if (!split_csv_line(line, f)) fail(number, "unterminated quote");
    if (f.size() != kFields) {
      fail(number, std::to_string(f.size()) + " fields, expected " + std::to_string(kFields));
    }
    const auto integer = [&](std::size_t i, const char* name) {
      int v = 0;
      if (!parse_int(f[i], v))
        fail(number, std::string(name) + " '" + f[i] + "' is not an integer");
      return v;
    };
    const auto real = [&](std::size_t i, const char* name) {
      double v = 0;
      const auto [end, ec] = std::from_chars(f[i].data(), f[i].data() + f[i].size(), v);
      if (ec != std::errc() || end != f[i].data() + f[i].size() || f[i].empty())
        fail(number, std::string(name) + " '" + f[i] + "' is not a number");
      return v;
    };
    EpisodeRow r;
    r.map = f[0];
    r.method = f[1];
    r.strategy = integer(2, "strategy");
    r.strategy_name = f[3];
    r.episode = integer(4, "episode");
    {
      const auto [end, ec] = std::from_chars(f[5].data(), f[5].data() + f[5].size(), r.seed);
      if (ec != std::errc() || end != f[5].data() + f[5].size() || f[5].empty()) {
        fail(number, "seed '" + f[5] + "' is not an unsigned 64-bit integer");
      }
    }
    r.result.steps = integer(6, "steps");
    if (f[7] != "0" && f[7] != "1") fail(number, "caught '" + f[7] + "' is not 0 or 1");
    r.result.caught = f[7] == "1";
    r.result.identified_step = f[8].empty() ? -1 : integer(8, "identified_step");
    r.result.sightings = integer(9, "sightings");
    r.result.plans = integer(10, "plans");
    r.result.changed_plans = integer(11, "changed_plans");
    r.result.unseen_sightings = integer(12, "unseen_sightings");
    r.result.cdp_sightings = integer(13, "cdp_sightings");
    r.result.cdp_entropy_drop = real(14, "cdp_entropy_drop");
    r.result.other_sightings = integer(15, "other_sightings");
    r.result.other_entropy_drop = real(16, "other_entropy_drop");
    r.result.planning_ms = real(17, "planning_ms");
    rows.push_back(std::move(r));
  }
  return rows;
}

std::string summary_markdown_table(const std::vector<SummaryRow>& summary) {
  std::ostringstream md;
  md << "| map | method | episodes | mean steps | se | catch rate | mean identified step | "
        "identified rate | "
        "ms per plan |\n";
  md << "|---|---|--:|--:|--:|--:|--:|--:|--:|\n";
  for (const auto& s : summary) {
    md << "| " << s.map << " | " << s.method << " | " << s.episodes << " | "
       << fixed(s.mean_steps, 2) << " | " << fixed(s.se_steps, 2) << " | " << fixed(s.catch_rate, 3)
       << " | " << (s.mean_identified_step ? fixed(*s.mean_identified_step, 2) : "-") << " | "
       << fixed(s.identified_rate, 3) << " | "
       << (s.mean_planning_ms_per_plan ? fixed(*s.mean_planning_ms_per_plan, 3) : "-") << " |\n";
  }
  return md.str();
}

namespace {

void write_summary_json(const std::filesystem::path& file, const std::vector<SummaryRow>& summary) {
  nlohmann::json list = nlohmann::json::array();
  const auto opt = [](const std::optional<double>& v) {
    return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
  };
  for (const auto& s : summary) {
    list.push_back({{"map", s.map},
                    {"method", s.method},
                    {"episodes", s.episodes},
                    {"mean_steps", s.mean_steps},
                    {"se_steps", s.se_steps},
                    {"catch_rate", s.catch_rate},
                    {"mean_identified_step", opt(s.mean_identified_step)},
                    {"identified_rate", s.identified_rate},
                    {"mean_planning_ms_per_plan", opt(s.mean_planning_ms_per_plan)}});
  }
  std::ofstream out = open_out(file);
  out << list.dump(2) << "\n";
  close_out(out, file);
}

std::string step_limit_text(std::optional<int> step_limit) {
  return step_limit ? "an escape counts as the step limit, " + std::to_string(*step_limit)
                    : std::string("an escape counts as the step limit");
}

void write_summary_md(const std::filesystem::path& file, const std::vector<SummaryRow>& summary,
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

  // Per map: a strategy x method grid, so that a method's mean can be traced to the strategies
  // that make it (one hard hiding spot can dominate a map's average).
  const auto by_strategy = summarize_by_strategy(rows);
  std::vector<std::string> maps;
  for (const auto& s : summary) {
    if (maps.empty() || maps.back() != s.map) maps.push_back(s.map);
  }
  for (const auto& map : maps) {
    std::vector<std::string> methods;
    for (const auto& s : summary) {
      if (s.map == map) methods.push_back(s.method);
    }
    std::map<std::pair<int, std::string>, std::map<std::string, const StrategySummaryRow*>> grid;
    for (const auto& s : by_strategy) {
      if (s.map == map) grid[{s.strategy, s.strategy_name}][s.method] = &s;
    }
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
  }
  std::ofstream out = open_out(file);
  out << md.str();
  close_out(out, file);
}

// Quotes a string for a POSIX shell.
std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// Quotes a string for gnuplot (double quotes, backslash escapes).
std::string gp_quote(const std::string& s) {
  std::string q = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') q += '\\';
    q += c;
  }
  return q + "\"";
}

// Runs a shell command and returns what it printed (stdout and stderr) and its status.
std::pair<int, std::string> run_capture(const std::string& command) {
  std::string output;
  FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return {-1, output};
  char buf[4096];
  while (const std::size_t n = std::fread(buf, 1, sizeof buf, pipe)) output.append(buf, n);
  return {::pclose(pipe), output};
}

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

// The PNG terminal gnuplot has: pngcairo draws anti-aliased text and bars; the libgd png
// terminal is the fallback some builds have instead. `set terminal` lists them (on stderr).
// Empty when gnuplot does not run (status != 0) or has neither.
std::pair<int, std::string> png_terminal(const FigureOptions& options) {
  const auto [status, terminals] = run_capture(shell_quote(options.gnuplot) + " -e 'set terminal'");
  std::string terminal;
  if (status == 0) {
    if (terminals.find("pngcairo") != std::string::npos) {
      terminal = "pngcairo";
    } else if (terminals.find(" png ") != std::string::npos) {
      terminal = "png";
    }
  }
  return {status, terminal};
}

// Runs `script` (already written in `dir`) to draw `png`. Returns an empty string on success,
// else why there is no picture.
std::string draw_figure(const std::filesystem::path& dir, const std::string& script,
                        const std::string& png, int status, const std::string& terminal,
                        const FigureOptions& options) {
  std::filesystem::remove(dir / png);  // never leave the picture of an earlier run
  if (status != 0) {
    return "gnuplot ('" + options.gnuplot + "') not found or not working; " + png +
           " not drawn (install gnuplot-nox, then run: cd " + dir.string() + " && gnuplot " +
           script + ")";
  }
  if (terminal.empty())
    return "gnuplot has neither the pngcairo nor the png terminal; " + png + " not drawn";
  const auto [draw_status, draw_output] = run_capture("cd " + shell_quote(dir.string()) + " && " +
                                                      shell_quote(options.gnuplot) + " " + script);
  if (draw_status != 0 || !std::filesystem::exists(dir / png))
    return "gnuplot failed on " + script + ": " + draw_output;
  return {};
}

void write_file(const std::filesystem::path& file, const std::string& text) {
  std::ofstream out = open_out(file);
  out << text;
  close_out(out, file);
}

// Writes fig5.dat and fig5.gp, then draws fig5.png if gnuplot is there. Returns an empty
// string on success, else why there is no picture.
std::string write_figure(const std::filesystem::path& dir, const std::vector<SummaryRow>& summary,
                         std::optional<int> step_limit, const FigureOptions& options) {
  std::vector<std::string> maps, methods;
  for (const auto& s : summary) {
    if (std::find(maps.begin(), maps.end(), s.map) == maps.end()) maps.push_back(s.map);
    if (std::find(methods.begin(), methods.end(), s.method) == methods.end())
      methods.push_back(s.method);
  }
  std::sort(methods.begin(), methods.end());
  const auto [status, terminal] = png_terminal(options);
  write_file(dir / "fig5.dat", figure_data(summary, maps, methods));
  write_file(dir / "fig5.gp",
             figure_script(methods, step_limit, terminal.empty() ? "pngcairo" : terminal,
                           static_cast<int>(maps.size())));
  if (summary.empty()) {
    std::filesystem::remove(dir / "fig5.png");
    return "no episodes; fig5.png not drawn";
  }
  return draw_figure(dir, "fig5.gp", "fig5.png", status, terminal, options);
}

// paired.dat: one block per baseline (gnuplot's `index`), a line per map: its number, name,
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

// paired.gp: a panel per baseline, each map's mean paired difference with its interval, and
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

namespace {

// <stem>.md, .json, .dat, .gp and .png: `method` against each other method of the rows but
// `left_out`, start by start (paired.hpp), when the rows hold it and another method; returns
// the pooled table, or "" when not written. paired.* holds the CDP seeker (without cdp-watch,
// whose own comparisons, cdp among them, go to paired-watch.*).
std::string write_paired(const std::filesystem::path& dir, const std::vector<EpisodeRow>& rows,
                         const std::string& method, const std::string& left_out,
                         const std::string& stem, const FigureOptions& figure,
                         std::string& figure_warning) {
  std::vector<PairedDifference> d = paired_differences(rows, method);
  std::erase_if(d, [&](const PairedDifference& x) { return x.baseline == left_out; });
  for (const char* ext : {".md", ".json", ".dat", ".gp", ".png"})
    std::filesystem::remove(dir / (stem + ext));
  if (d.empty()) return "";
  const std::string pooled = paired_markdown_table(d);
  std::ofstream md = open_out(dir / (stem + ".md"));
  md << "# The " << method << " seeker against each baseline, start by start\n\n"
     << "Each start (map, strategy, episode) is played by every method; the difference is the "
     << method
     << " seeker's steps to catch minus the baseline's (an escape counts as the step limit), so a "
        "negative difference means the "
     << method
     << " seeker caught the hider sooner. Intervals: percentile "
        "bootstrap, 10000 resamples of the starts within each strategy, seed 1.\n\n"
     << pooled << "\n## Per strategy\n\n"
     << paired_strategy_markdown_table(d);
  close_out(md, dir / (stem + ".md"));
  std::ofstream js = open_out(dir / (stem + ".json"));
  js << paired_json(d) << "\n";
  close_out(js, dir / (stem + ".json"));
  std::vector<std::string> baselines, maps;
  for (const auto& r : d) {
    if (std::find(baselines.begin(), baselines.end(), r.baseline) == baselines.end())
      baselines.push_back(r.baseline);
    if (std::find(maps.begin(), maps.end(), r.map) == maps.end()) maps.push_back(r.map);
  }
  const auto [status, terminal] = png_terminal(figure);
  write_file(dir / (stem + ".dat"), paired_data(d, baselines));
  write_file(dir / (stem + ".gp"),
             paired_script(method, stem, baselines, terminal.empty() ? "pngcairo" : terminal,
                           static_cast<int>(maps.size())));
  figure_warning = draw_figure(dir, stem + ".gp", stem + ".png", status, terminal, figure);
  return pooled;
}

}  // namespace

OutputReport write_outputs(const std::filesystem::path& dir, std::vector<EpisodeRow> rows,
                           std::optional<int> step_limit, const FigureOptions& figure) {
  std::filesystem::create_directories(dir);
  sort_rows(rows);
  if (!step_limit) {
    for (const auto& r : rows) {
      if (!r.result.caught) step_limit = std::max(step_limit.value_or(0), r.result.steps);
    }
  }
  OutputReport report;
  report.summary = summarize(rows);
  write_episodes_csv(dir / "episodes.csv", rows);
  write_summary_json(dir / "summary.json", report.summary);
  write_summary_md(dir / "summary.md", report.summary, rows, step_limit);
  const std::vector<MechanismRow> mechanism = mechanism_rows(rows);
  write_file(dir / "mechanism.md", mechanism_markdown(mechanism));
  write_file(dir / "mechanism.json", mechanism_json(mechanism) + "\n");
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

std::vector<EpisodeRow> merge_shards(const std::vector<std::filesystem::path>& shard_dirs) {
  std::vector<EpisodeRow> all;
  std::map<std::tuple<std::string, std::string, int, int>, std::filesystem::path> seen;
  for (const auto& dir : shard_dirs) {
    const auto file = dir / "episodes.csv";
    for (auto& r : read_episodes_csv(file)) {
      const auto [it, fresh] = seen.try_emplace({r.map, r.method, r.strategy, r.episode}, file);
      if (!fresh) {
        throw std::runtime_error("episode (map " + r.map + ", method " + r.method + ", strategy " +
                                 std::to_string(r.strategy) + ", episode " +
                                 std::to_string(r.episode) + ") appears twice: in " +
                                 it->second.string() + " and in " + file.string());
      }
      all.push_back(std::move(r));
    }
  }
  sort_rows(all);
  return all;
}

}  // namespace cdp
