#include "report/episodes_csv.hpp"

#include <charconv>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <tuple>

#include "report/format.hpp"

namespace cdp::report {

namespace {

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

std::string csv_line(const EpisodeRow& r) {
  const EpisodeResult& x = r.result;
  std::ostringstream out;
  out << csv_field(r.map) << ',' << csv_field(r.method) << ',' << r.strategy << ','
      << csv_field(r.strategy_name) << ',' << r.episode << ',' << r.seed << ',' << x.steps << ','
      << (x.caught ? 1 : 0) << ','
      << (x.identified_step >= 0 ? std::to_string(x.identified_step) : std::string()) << ','
      << x.sightings << ',' << x.plans << ',' << x.changed_plans << ',' << x.unseen_sightings << ','
      << x.cdp_sightings << ',' << exact(x.cdp_entropy_drop) << ',' << x.other_sightings << ','
      << exact(x.other_entropy_drop) << ',' << exact(x.planning_ms) << "\n";
  return out.str();
}

// One line's fields, read with errors that name the file and the line.
class Fields {
 public:
  Fields(const std::filesystem::path& file, int line) : file_(file), line_(line) {}
  std::vector<std::string>& text() { return f_; }
  [[noreturn]] void fail(const std::string& message) const {
    throw std::runtime_error(file_.string() + ":" + std::to_string(line_) + ": " + message);
  }
  // Field i as a T, the whole field and nothing else; `what` names it in the error.
  template <typename T>
  T number(std::size_t i, const char* name, const char* what) const {
    T v{};
    const std::string& s = f_[i];
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || end != s.data() + s.size() || s.empty())
      fail(std::string(name) + " '" + s + "' is not " + what);
    return v;
  }
  int integer(std::size_t i, const char* name) const { return number<int>(i, name, "an integer"); }
  double real(std::size_t i, const char* name) const { return number<double>(i, name, "a number"); }
  const std::string& operator[](std::size_t i) const { return f_[i]; }

 private:
  const std::filesystem::path& file_;
  int line_;
  std::vector<std::string> f_;
};

EpisodeRow parse_row(const Fields& f) {
  EpisodeRow r;
  r.map = f[0];
  r.method = f[1];
  r.strategy = f.integer(2, "strategy");
  r.strategy_name = f[3];
  r.episode = f.integer(4, "episode");
  r.seed = f.number<std::uint64_t>(5, "seed", "an unsigned 64-bit integer");
  r.result.steps = f.integer(6, "steps");
  if (f[7] != "0" && f[7] != "1") f.fail("caught '" + f[7] + "' is not 0 or 1");
  r.result.caught = f[7] == "1";
  r.result.identified_step = f[8].empty() ? -1 : f.integer(8, "identified_step");
  r.result.sightings = f.integer(9, "sightings");
  r.result.plans = f.integer(10, "plans");
  r.result.changed_plans = f.integer(11, "changed_plans");
  r.result.unseen_sightings = f.integer(12, "unseen_sightings");
  r.result.cdp_sightings = f.integer(13, "cdp_sightings");
  r.result.cdp_entropy_drop = f.real(14, "cdp_entropy_drop");
  r.result.other_sightings = f.integer(15, "other_sightings");
  r.result.other_entropy_drop = f.real(16, "other_entropy_drop");
  r.result.planning_ms = f.real(17, "planning_ms");
  return r;
}

// Reads one line, without the '\r' of a file saved on Windows.
bool read_line(std::istream& in, std::string& line) {
  if (!std::getline(in, line)) return false;
  if (!line.empty() && line.back() == '\r') line.pop_back();
  return true;
}

}  // namespace

void write_episodes_csv(const std::filesystem::path& file, const std::vector<EpisodeRow>& rows) {
  std::string text = std::string(kEpisodesCsvHeader) + "\n";
  for (const auto& r : rows) text += csv_line(r);
  write_text(file, text);
}

std::vector<EpisodeRow> read_episodes_csv(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error(file.string() + ": cannot read");
  const std::string header(kEpisodesCsvHeader);
  std::string line;
  if (!read_line(in, line)) Fields(file, 1).fail("empty file, expected the header " + header);
  if (line != header) Fields(file, 1).fail("unexpected header '" + line + "', expected " + header);
  constexpr std::size_t kFields = 18;
  std::vector<EpisodeRow> rows;
  for (int number = 2; read_line(in, line); ++number) {
    if (line.empty()) continue;
    Fields f(file, number);
    if (!split_csv_line(line, f.text())) f.fail("unterminated quote");
    if (f.text().size() != kFields) {
      f.fail(std::to_string(f.text().size()) + " fields, expected " + std::to_string(kFields));
    }
    rows.push_back(parse_row(f));
  }
  return rows;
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

}  // namespace cdp::report
