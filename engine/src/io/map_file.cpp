#include "cdp/io/map_file.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "cdp/io/ros_map.hpp"

namespace cdp {

MapError::MapError(std::string file, int line, int column, std::string message)
    : std::runtime_error(
          file +
          (line > 0 ? ":" + std::to_string(line) + (column > 0 ? ":" + std::to_string(column) : "")
                    : "") +
          ": " + message),
      file_(std::move(file)),
      line_(line),
      column_(column),
      message_(std::move(message)) {}

namespace {

const std::set<std::string> kTopLevelFields{"name",         "description",   "cell_size",
                                            "connectivity", "field_of_view", "legend",
                                            "grid",         "hiding_spots",  "step_limit"};

struct LegendEntry {
  CellKind kind = CellKind::Floor;
  std::string object;  // for objects
  bool hider_spawn = false;
  bool seeker_spawn = false;
};

std::string quote(const std::string& s) { return "'" + s + "'"; }
std::string cell_text(Cell c) {
  return "[" + std::to_string(c.row) + ", " + std::to_string(c.col) + "]";
}

bool valid_name(const std::string& s) {
  if (s.empty() || s.front() == '-') return false;
  return std::all_of(s.begin(), s.end(), [](char ch) {
    return (ch >= 'a' && ch <= 'z') || (ch >= '0' && ch <= '9') || ch == '-';
  });
}

class Reader {
 public:
  Reader(std::string_view text, std::string source) : text_(text), source_(std::move(source)) {
    std::string line;
    std::istringstream in{std::string(text)};
    while (std::getline(in, line)) lines_.push_back(line);
  }

  // The keys of a mapping, checked: each a plain value, none given twice (yaml-cpp keeps
  // duplicates, and a repeated field or legend symbol is a hand-editing slip to report).
  std::vector<std::pair<std::string, YAML::Node>> keys(const YAML::Node& mapping,
                                                       const std::string& where) const {
    std::vector<std::pair<std::string, YAML::Node>> out;
    for (const auto& kv : mapping) {
      if (!kv.first.IsScalar())
        fail(kv.first, "a key " + where + " must be a plain value, not a list or mapping");
      const std::string key = kv.first.Scalar();
      for (const auto& [seen, node] : out) {
        if (seen == key) {
          fail(kv.first, "'" + key + "' is given twice " + where + " (first on line " +
                             std::to_string(node.Mark().line + 1) + ")");
        }
      }
      out.emplace_back(key, kv.first);
    }
    return out;
  }

  [[noreturn]] void fail(const YAML::Node& at, const std::string& message) const {
    const auto m = at.Mark();
    fail_at(m.line >= 0 ? m.line + 1 : 0, m.column >= 0 ? m.column + 1 : 0, message);
  }
  [[noreturn]] void fail_at(int line, int column, const std::string& message) const {
    throw MapError(source_, line, column, message);
  }

  Map read() {
    YAML::Node root;
    try {
      root = YAML::Load(std::string(text_));
    } catch (const YAML::ParserException& e) {
      fail_at(e.mark.line + 1, e.mark.column + 1, "not valid YAML: " + e.msg);
    }
    if (!root.IsMap())
      fail_at(1, 1,
              "a map file is a YAML mapping with the fields name, legend, grid, hiding_spots");
    for (const auto& [key, node] : keys(root, "at the top level")) {
      if (!kTopLevelFields.count(key)) {
        std::string all;
        for (const auto& f : kTopLevelFields) all += (all.empty() ? "" : ", ") + f;
        fail(node, "unknown field " + quote(key) + " (the fields are: " + all + ")");
      }
    }
    root_ = root;

    Map map{.name = "",
            .description = "",
            .source = source_,
            .cell_size_m = 0.3,
            .grid = Grid(1, 1, {CellKind::Wall}, {-1}, {}, Connectivity::Eight),
            .field_of_view = {},
            .hiding_spots = {},
            .hider_spawn = {},
            .seeker_spawn = {},
            .object_symbols = {},
            .step_limit = std::nullopt};
    map.name = scalar_string(required("name"), "name");
    if (!valid_name(map.name)) {
      fail(root["name"], "name " + quote(map.name) + " must be lowercase letters, digits and '-'");
    }
    if (root["description"]) map.description = scalar_string(root["description"], "description");
    if (root["cell_size"]) {
      map.cell_size_m = number(root["cell_size"], "cell_size");
      if (!(map.cell_size_m > 0))
        fail(root["cell_size"], "cell_size must be a positive number of metres");
    }
    if (root["step_limit"]) {
      const int limit = integer(root["step_limit"], "step_limit");
      if (limit < 1 || limit > kMaxStepLimit)
        fail(root["step_limit"],
             "step_limit must be 1 to " + std::to_string(kMaxStepLimit) + " steps");
      map.step_limit = limit;
    }
    Connectivity connectivity = Connectivity::Eight;
    if (root["connectivity"]) {
      const double c = number(root["connectivity"], "connectivity");
      if (c == 4)
        connectivity = Connectivity::Four;
      else if (c != 8)
        fail(root["connectivity"], "connectivity must be 4 or 8");
    }
    if (const auto fov = root["field_of_view"]) {
      if (!fov.IsMap()) fail(fov, "field_of_view must be a mapping with angle and range");
      for (const auto& [key, node] : keys(fov, "in field_of_view")) {
        if (key != "angle" && key != "range")
          fail(node, "unknown field " + quote(key) + " in field_of_view (angle, range)");
      }
      if (fov["angle"]) {
        map.field_of_view.angle_degrees = number(fov["angle"], "field_of_view.angle");
        if (!(map.field_of_view.angle_degrees > 0 && map.field_of_view.angle_degrees <= 360)) {
          fail(fov["angle"], "field_of_view.angle must be in (0, 360] degrees");
        }
      }
      if (fov["range"]) {
        map.field_of_view.range_cells = number(fov["range"], "field_of_view.range");
        if (!(map.field_of_view.range_cells > 0))
          fail(fov["range"], "field_of_view.range must be a positive number of cells");
      }
    }

    const auto legend = read_legend(required("legend"));
    read_grid(required("grid"), legend, connectivity, map);
    check_size(required("grid"), map);
    read_hiding_spots(required("hiding_spots"), map);
    check_connected(map);
    return map;
  }

 private:
  YAML::Node required(const char* field) const {
    const YAML::Node n = root_[field];
    if (!n || n.IsNull()) fail_at(1, 1, std::string("missing required field '") + field + "'");
    return n;
  }
  std::string scalar_string(const YAML::Node& n, const std::string& field) const {
    if (!n.IsScalar()) fail(n, field + " must be a text value");
    return n.Scalar();
  }
  double number(const YAML::Node& n, const std::string& field) const {
    if (!n.IsScalar()) fail(n, field + " must be a number");
    try {
      return n.as<double>();
    } catch (const YAML::Exception&) {
      fail(n, field + " must be a number, not " + quote(n.Scalar()));
    }
  }
  int integer(const YAML::Node& n, const std::string& field) const {
    if (!n.IsScalar()) fail(n, field + " must be a whole number");
    try {
      return n.as<int>();
    } catch (const YAML::Exception&) {
      fail(n, field + " must be a whole number, not " + quote(n.Scalar()));
    }
  }

  std::map<char, LegendEntry> read_legend(const YAML::Node& legend) {
    if (!legend.IsMap())
      fail(legend,
           "legend must map each grid symbol to floor, wall, {object: NAME} or {spawn: "
           "hider|seeker}");
    std::map<char, LegendEntry> out;
    keys(legend, "in the legend");
    for (const auto& kv : legend) {
      const std::string sym = kv.first.Scalar();
      if (sym.size() != 1 || sym[0] == ' ' || sym[0] == '\t') {
        fail(kv.first, "legend symbol " + quote(sym) + " must be one visible character");
      }
      const YAML::Node& v = kv.second;
      LegendEntry e;
      if (v.IsScalar() && v.Scalar() == "floor") {
        e.kind = CellKind::Floor;
      } else if (v.IsScalar() && v.Scalar() == "wall") {
        e.kind = CellKind::Wall;
      } else if (v.IsMap() && v.size() == 1 && v["object"]) {
        e.kind = CellKind::Object;
        e.object = scalar_string(v["object"], "legend " + quote(sym) + " object");
        if (!valid_name(e.object))
          fail(v["object"],
               "object name " + quote(e.object) + " must be lowercase letters, digits and '-'");
      } else if (v.IsMap() && v.size() == 1 && v["spawn"]) {
        const std::string who = scalar_string(v["spawn"], "legend " + quote(sym) + " spawn");
        if (who == "hider")
          e.hider_spawn = true;
        else if (who == "seeker")
          e.seeker_spawn = true;
        else if (who == "both")
          e.hider_spawn = e.seeker_spawn = true;
        else
          fail(v["spawn"], "spawn must be hider, seeker or both, not " + quote(who));
      } else {
        fail(v, "legend entry for " + quote(sym) +
                    " must be floor, wall, {object: NAME} or {spawn: hider|seeker|both}");
      }
      out[sym[0]] = e;
    }
    return out;
  }

  // Where row r of the grid starts in the file (1-based line and column), for messages.
  std::pair<int, int> row_place(const YAML::Node& grid, int r, const std::string& row_text) const {
    if (grid.IsSequence()) {
      const YAML::Node row = grid[static_cast<std::size_t>(r)];
      const auto m = row.Mark();
      const bool quoted = row.Tag() == "!";  // yaml-cpp tags quoted scalars "!", plain ones "?"
      return {m.line + 1, m.column + (quoted ? 2 : 1)};
    }
    const int line0 = grid.Mark().line + 1 + r;  // a block scalar's rows start below its '|'
    if (grid.Tag() != "!" || line0 < 0 || static_cast<std::size_t>(line0) >= lines_.size()) {
      return {grid.Mark().line + 1, grid.Mark().column + 1};
    }
    const std::string& raw = lines_[static_cast<std::size_t>(line0)];
    const auto at = raw.find(row_text);
    return {line0 + 1, at == std::string::npos ? 1 : static_cast<int>(at) + 1};
  }

  void read_grid(const YAML::Node& grid, const std::map<char, LegendEntry>& legend,
                 Connectivity connectivity, Map& map) {
    std::vector<std::string> rows;
    if (grid.IsScalar()) {
      std::istringstream in(grid.Scalar());
      std::string line;
      while (std::getline(in, line)) rows.push_back(line);
      while (!rows.empty() && rows.back().empty()) rows.pop_back();
    } else if (grid.IsSequence()) {
      for (const auto& r : grid) rows.push_back(scalar_string(r, "each grid row"));
    } else {
      fail(grid, "grid must be a block of text (grid: |) with one line per row");
    }
    if (rows.empty()) fail(grid, "grid has no rows");
    const std::size_t width = rows.front().size();
    if (width == 0) fail(grid, "grid's first row is empty");
    grid_node_ = grid;
    grid_rows_ = rows;

    const int n_rows = static_cast<int>(rows.size()), n_cols = static_cast<int>(width);
    std::vector<CellKind> kinds;
    std::vector<int> object_ids;
    std::vector<std::string> object_names;
    for (int r = 0; r < n_rows; ++r) {
      const std::string& row = rows[static_cast<std::size_t>(r)];
      const auto [line, col0] = row_place(grid, r, row);
      if (row.size() != width) {
        fail_at(line, col0,
                "grid row " + std::to_string(r) + " is " + std::to_string(row.size()) +
                    " characters long, but row 0 is " + std::to_string(width) +
                    " (rows must be equal)");
      }
      for (int c = 0; c < n_cols; ++c) {
        const char ch = row[static_cast<std::size_t>(c)];
        const auto it = legend.find(ch);
        if (it == legend.end()) {
          fail_at(line, col0 + c,
                  std::string("unknown symbol '") + ch + "' in grid (not in legend)");
        }
        const LegendEntry& e = it->second;
        kinds.push_back(e.kind);
        int id = -1;
        if (e.kind == CellKind::Object) {
          auto pos = std::find(object_names.begin(), object_names.end(), e.object);
          if (pos == object_names.end()) {
            object_names.push_back(e.object);
            map.object_symbols.push_back(ch);
            pos = object_names.end() - 1;
          }
          id = static_cast<int>(pos - object_names.begin());
        }
        object_ids.push_back(id);
        if (e.hider_spawn) map.hider_spawn.push_back({r, c});
        if (e.seeker_spawn) map.seeker_spawn.push_back({r, c});
      }
    }
    map.grid = Grid(n_rows, n_cols, std::move(kinds), std::move(object_ids),
                    std::move(object_names), connectivity);
  }

  void read_hiding_spots(const YAML::Node& spots, Map& map) {
    if (!spots.IsSequence() || spots.size() == 0) {
      fail(spots, "hiding_spots must be a list of at least one {name, cell, object}");
    }
    std::set<std::string> names;
    for (const auto& s : spots) {
      if (!s.IsMap())
        fail(s, "each hiding spot is a mapping with name, cell and optionally object");
      for (const auto& [key, node] : keys(s, "in a hiding spot")) {
        if (key != "name" && key != "cell" && key != "object") {
          fail(node, "unknown field " + quote(key) + " in a hiding spot (name, cell, object)");
        }
      }
      if (!s["name"]) fail(s, "hiding spot is missing required field 'name'");
      if (!s["cell"]) fail(s, "hiding spot is missing required field 'cell'");
      HidingSpot spot;
      spot.name = scalar_string(s["name"], "hiding spot name");
      if (!valid_name(spot.name))
        fail(s["name"],
             "hiding spot name " + quote(spot.name) + " must be lowercase letters, digits and '-'");
      if (!names.insert(spot.name).second)
        fail(s["name"], "hiding spot name " + quote(spot.name) + " is used twice");
      const YAML::Node cell = s["cell"];
      if (!cell.IsSequence() || cell.size() != 2)
        fail(cell, "hiding spot " + quote(spot.name) + ": cell must be [row, col]");
      spot.cell = {integer(cell[0], "row"), integer(cell[1], "col")};
      const Grid& g = map.grid;
      if (!g.in_bounds(spot.cell)) {
        fail(cell, "hiding spot " + quote(spot.name) + " at " + cell_text(spot.cell) +
                       " is outside the grid (" + std::to_string(g.rows()) + " rows, " +
                       std::to_string(g.cols()) + " columns)");
      }
      if (g.kind(spot.cell) == CellKind::Wall)
        fail(cell,
             "hiding spot " + quote(spot.name) + " at " + cell_text(spot.cell) + " is on a wall");
      if (g.kind(spot.cell) == CellKind::Object) {
        fail(cell, "hiding spot " + quote(spot.name) + " at " + cell_text(spot.cell) +
                       " is on object " + quote(std::string(*g.object_at(spot.cell))) +
                       " (spots are floor cells; name the object with 'object:')");
      }
      if (s["object"]) {
        spot.object = scalar_string(s["object"], "hiding spot object");
        const auto& objs = g.object_names();
        if (std::find(objs.begin(), objs.end(), spot.object) == objs.end()) {
          fail(s["object"], "hiding spot " + quote(spot.name) + " names object " +
                                quote(spot.object) + ", which is not in the legend");
        }
      }
      spot_nodes_.push_back(cell);
      map.hiding_spots.push_back(spot);
    }
  }

  // Every hiding spot and spawn cell must be reachable from the first hiding spot.
  void check_size(const YAML::Node& grid, const Map& map) {
    int playable = 0;
    for (int i = 0; i < map.grid.size(); ++i)
      playable += map.grid.blocked(map.grid.cell(i)) ? 0 : 1;
    if (playable <= kMaxPlayableCells) return;
    fail(grid, "the map has " + std::to_string(playable) + " playable cells, more than the " +
                   std::to_string(kMaxPlayableCells) +
                   " a map may have (the exact-state search numbers a cell's poses in 23 bits); "
                   "draw it with larger cells, or import it again with a larger --cell");
  }

  void check_connected(const Map& map) {
    const Grid& g = map.grid;
    std::vector<char> seen(static_cast<std::size_t>(g.size()), 0);
    const Cell start = map.hiding_spots.front().cell;
    std::vector<Cell> stack{start};
    seen[static_cast<std::size_t>(g.index(start))] = 1;
    while (!stack.empty()) {
      const Cell c = stack.back();
      stack.pop_back();
      for (Action a : kAllActions) {
        if (!is_move(a) || !g.is_legal(c, a)) continue;
        const Cell to = Grid::apply({c, Heading::E}, a).cell;
        if (!seen[static_cast<std::size_t>(g.index(to))]) {
          seen[static_cast<std::size_t>(g.index(to))] = 1;
          stack.push_back(to);
        }
      }
    }
    const auto reached = [&](Cell c) { return seen[static_cast<std::size_t>(g.index(c))] != 0; };
    for (std::size_t k = 1; k < map.hiding_spots.size(); ++k) {
      const auto& s = map.hiding_spots[k];
      if (!reached(s.cell)) {
        fail(spot_nodes_[k], "hiding spot " + quote(s.name) + " at " + cell_text(s.cell) +
                                 " cannot be reached from hiding spot " +
                                 quote(map.hiding_spots.front().name));
      }
    }
    const auto check_spawn = [&](const std::vector<Cell>& cells, const char* role) {
      for (const Cell& c : cells) {
        if (reached(c)) continue;
        const auto [line, col0] =
            row_place(grid_node_, c.row, grid_rows_[static_cast<std::size_t>(c.row)]);
        fail_at(line, col0 + c.col,
                std::string("spawn cell of the ") + role + " at " + cell_text(c) +
                    " cannot be reached from the hiding spots");
      }
    };
    check_spawn(map.hider_spawn, "hider");
    check_spawn(map.seeker_spawn, "seeker");
  }

  std::string_view text_;
  std::string source_;
  std::vector<std::string> lines_;
  YAML::Node root_;
  YAML::Node grid_node_;
  std::vector<std::string> grid_rows_;
  std::vector<YAML::Node> spot_nodes_;
};

}  // namespace

Map parse_map(std::string_view text, const std::string& source) {
  return Reader(text, source).read();
}

Map load_map_file(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw MapError(file.string(), 0, 0, "cannot open the file");
  std::ostringstream buf;
  buf << in.rdbuf();
  // A ROS map_server yaml (it names an `image`, a field ours does not have) is imported with the
  // default settings of cdp-sim import-ros: 0.3 m cells, the largest free region, 7 hiding
  // spots. Its name comes from the file's stem, made a valid map name.
  if (is_ros_map_yaml(buf.str())) return import_ros_map(file, {}).map;
  Map map = parse_map(buf.str(), file.string());
  if (map.name != file.stem().string()) {
    throw MapError(file.string(), 0, 0,
                   "the map's name " + quote(map.name) + " differs from the file name " +
                       quote(file.stem().string()));
  }
  return map;
}

std::vector<std::filesystem::path> list_map_files(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> files;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    if (e.is_regular_file() && e.path().extension() == ".yaml") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::filesystem::path resolve_map(std::string_view name_or_path,
                                  const std::filesystem::path& maps_dir) {
  const std::filesystem::path given(name_or_path);
  if (std::filesystem::is_regular_file(given)) return given;
  const auto named = maps_dir / (std::string(name_or_path) + ".yaml");
  if (std::filesystem::is_regular_file(named)) return named;
  std::string names;
  for (const auto& f : list_map_files(maps_dir))
    names += (names.empty() ? "" : ", ") + f.stem().string();
  throw std::invalid_argument("no map '" + std::string(name_or_path) +
                              "': not a file, and not a map in " + maps_dir.string() + " (" +
                              (names.empty() ? "none there" : names) + ")");
}

}  // namespace cdp
