// The map reader: a good file parses into the right Map, and every mistake a hand-edited file can
// contain is reported as a MapError that points at the line and column of the mistake and names
// the file and the problem. Maps are written inline so that each line number is visible here.

#include "cdp/io/map_file.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <ostream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <typeinfo>
#include <vector>

#include "cdp/world/world.hpp"

namespace cdp {

// So that failures print cells as [row, col] rather than as bytes.
void PrintTo(const Cell& c, std::ostream* os) { *os << "[" << c.row << ", " << c.col << "]"; }

namespace {

namespace fs = std::filesystem;

// A good map using every optional field. Line numbers, which the error tests rely on:
//   5 field_of_view   9 the 'T' legend entry   13-17 grid rows 0-4 (row r's column c is at
//   column 3 + c)   18 hiding_spots   19-20 the two spots.
constexpr std::string_view kGood = R"(name: x
description: A test room.
cell_size: 0.25
connectivity: 8
field_of_view: {angle: 120, range: 5}
legend:
  ".": floor
  "#": wall
  "T": {object: table}
  "h": {spawn: hider}
  "s": {spawn: seeker}
grid: |
  #######
  #h..T.#
  #...T.#
  #....s#
  #######
hiding_spots:
  - {name: by-table, cell: [1, 5], object: table}
  - {name: corner, cell: [3, 1]}
)";

// `text` with its only occurrence of `from` replaced; a test edit that matches nothing (or
// matches twice) would silently test the wrong file, so that is a failure of its own.
std::string replace_once(std::string_view text, std::string_view from, std::string_view to) {
  std::string s(text);
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << "'" << from << "' is not in the map text";
  if (at == std::string::npos) return s;
  EXPECT_EQ(s.find(from, at + 1), std::string::npos) << "'" << from << "' occurs twice";
  return s.replace(at, from.size(), to);
}

// `text` without the top-level field `key` (its line and the indented lines below it).
std::string without_field(std::string_view text, std::string_view key) {
  std::string out;
  bool skipping = false;
  std::size_t pos = 0;
  while (pos < text.size()) {
    const auto end = text.find('\n', pos);
    const std::string_view line =
        text.substr(pos, end == std::string_view::npos ? end : end - pos + 1);
    pos = end == std::string_view::npos ? text.size() : end + 1;
    if (line.starts_with(std::string(key) + ":")) {
      skipping = true;
      continue;
    }
    if (skipping && line.starts_with("  ")) continue;
    skipping = false;
    out += line;
  }
  return out;
}

// A walled room built from grid rows, for the geometry tests. Line numbers: grid row r is on
// line 8 + r, its column c at column 3 + c; spot k is on line 9 + rows.size() + k.
std::string room(const std::vector<std::string>& rows, const std::vector<std::string>& spots) {
  std::string y =
      "name: x\nlegend:\n  \".\": floor\n  \"#\": wall\n  \"h\": {spawn: hider}\n"
      "  \"s\": {spawn: seeker}\ngrid: |\n";
  for (const auto& r : rows) y += "  " + r + "\n";
  y += "hiding_spots:\n";
  for (const auto& s : spots) y += "  - " + s + "\n";
  return y;
}

// Succeeds when parsing `text` throws a MapError at exactly `line`:`column` whose what() starts
// with "x.yaml:LINE:COLUMN: " and contains every one of `needles`.
::testing::AssertionResult FailsAt(std::string_view text, int line, int column,
                                   std::initializer_list<std::string_view> needles) {
  try {
    parse_map(text, "x.yaml");
  } catch (const MapError& e) {
    const std::string what = e.what();
    if (e.line() != line || e.column() != column) {
      return ::testing::AssertionFailure()
             << "error at " << e.line() << ":" << e.column() << ", expected " << line << ":"
             << column << ": " << what;
    }
    const std::string prefix =
        "x.yaml:" + std::to_string(line) + ":" + std::to_string(column) + ": ";
    if (!what.starts_with(prefix)) {
      return ::testing::AssertionFailure()
             << "what() does not start with '" << prefix << "': " << what;
    }
    if (e.file() != "x.yaml")
      return ::testing::AssertionFailure() << "file() is '" << e.file() << "'";
    for (const auto& n : needles) {
      if (what.find(n) == std::string::npos) {
        return ::testing::AssertionFailure() << "what() lacks '" << n << "': " << what;
      }
    }
    return ::testing::AssertionSuccess() << what;
  } catch (const std::exception& e) {
    return ::testing::AssertionFailure()
           << "threw " << typeid(e).name() << " instead of MapError: " << e.what();
  }
  return ::testing::AssertionFailure() << "the map parsed without error";
}

bool contains(const std::string& haystack, std::string_view needle) {
  return haystack.find(needle) != std::string::npos;
}

// A fresh folder under the system's temp folder, removed at the end of the test. Named after the
// test and the process, because ctest may run the tests of this file in parallel processes.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = fs::temp_directory_path() /
            ("cdp-map-file-test-" + std::string(info->name()) + "-" + std::to_string(::getpid()));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const fs::path& path() const { return path_; }
  fs::path write(const std::string& name, std::string_view text) const {
    const fs::path file = path_ / name;
    std::ofstream(file, std::ios::binary) << text;
    return file;
  }

 private:
  fs::path path_;
};

const fs::path kMapsDir = CDP_MAPS_DIR;

// ---------------------------------------------------------------------------------------------
// A good map.

TEST(ParseMap, GoodMapHasItsGridObjectsSpotsSpawnsAndSettings) {
  const Map m = parse_map(kGood, "x.yaml");
  EXPECT_EQ(m.name, "x");
  EXPECT_EQ(m.description, "A test room.");
  EXPECT_EQ(m.source, "x.yaml");
  EXPECT_DOUBLE_EQ(m.cell_size_m, 0.25);

  ASSERT_EQ(m.grid.rows(), 5);
  ASSERT_EQ(m.grid.cols(), 7);
  EXPECT_EQ(m.grid.connectivity(), Connectivity::Eight);
  EXPECT_EQ(m.grid.kind({0, 0}), CellKind::Wall);
  EXPECT_EQ(m.grid.kind({4, 6}), CellKind::Wall);
  EXPECT_EQ(m.grid.kind({2, 1}), CellKind::Floor);
  EXPECT_EQ(m.grid.kind({1, 4}), CellKind::Object);
  EXPECT_EQ(m.grid.object_names(), std::vector<std::string>{"table"});
  EXPECT_EQ(m.grid.object_cells("table"), (std::vector<Cell>{{1, 4}, {2, 4}}));
  EXPECT_EQ(m.object_symbols, std::vector<char>{'T'});

  ASSERT_EQ(m.hiding_spots.size(), 2u);
  EXPECT_EQ(m.hiding_spots[0].name, "by-table");
  EXPECT_EQ(m.hiding_spots[0].cell, (Cell{1, 5}));
  EXPECT_EQ(m.hiding_spots[0].object, "table");
  EXPECT_EQ(m.hiding_spots[1].name, "corner");
  EXPECT_EQ(m.hiding_spots[1].cell, (Cell{3, 1}));
  EXPECT_EQ(m.hiding_spots[1].object, "");

  // Spawn symbols mark their cells and are floor underneath.
  EXPECT_EQ(m.hider_spawn, (std::vector<Cell>{{1, 1}}));
  EXPECT_EQ(m.seeker_spawn, (std::vector<Cell>{{3, 5}}));
  EXPECT_EQ(m.grid.kind({1, 1}), CellKind::Floor);
  EXPECT_EQ(m.grid.kind({3, 5}), CellKind::Floor);

  EXPECT_DOUBLE_EQ(m.field_of_view.angle_degrees, 120);
  EXPECT_DOUBLE_EQ(m.field_of_view.range_cells, 5);
}

TEST(ParseMap, OptionalFieldsTakeTheDocumentedDefaults) {
  const Map m = parse_map(room({"#####", "#...#", "#####"}, {"{name: a, cell: [1, 1]}"}), "x.yaml");
  EXPECT_EQ(m.grid.connectivity(), Connectivity::Eight);
  EXPECT_DOUBLE_EQ(m.field_of_view.angle_degrees, 90);
  EXPECT_DOUBLE_EQ(m.field_of_view.range_cells, 8);
  EXPECT_DOUBLE_EQ(m.cell_size_m, 0.3);
  EXPECT_EQ(m.description, "");
  // No spawn symbol in the grid: the file marks no spawn cells (World then allows any cell).
  EXPECT_TRUE(m.hider_spawn.empty());
  EXPECT_TRUE(m.seeker_spawn.empty());
  EXPECT_FALSE(m.step_limit);  // the game's default, the paper's 100
}

TEST(ParseMap, AStepLimitOfItsOwn) {
  const Map m = parse_map(
      replace_once(kGood, "cell_size: 0.25\n", "cell_size: 0.25\nstep_limit: 250\n"), "x.yaml");
  EXPECT_EQ(m.step_limit, 250);
  for (const char* bad : {"0", "10001", "many", "2.5"}) {
    EXPECT_TRUE(FailsAt(replace_once(kGood, "cell_size: 0.25\n",
                                     "cell_size: 0.25\nstep_limit: " + std::string(bad) + "\n"),
                        4, 13, {"step_limit"}))
        << bad;
  }
}

TEST(ParseMap, ConnectivityFourAndTheWidestFieldOfView) {
  std::string text = replace_once(kGood, "connectivity: 8", "connectivity: 4");
  text = replace_once(text, "angle: 120", "angle: 360");  // the upper bound is allowed
  const Map m = parse_map(text, "x.yaml");
  EXPECT_EQ(m.grid.connectivity(), Connectivity::Four);
  EXPECT_DOUBLE_EQ(m.field_of_view.angle_degrees, 360);
}

TEST(ParseMap, SpawnBothMarksTheCellForEachSide) {
  const std::string text = replace_once(kGood, "\"h\": {spawn: hider}", "\"h\": {spawn: both}");
  const Map m = parse_map(text, "x.yaml");
  EXPECT_EQ(m.hider_spawn, (std::vector<Cell>{{1, 1}}));
  EXPECT_EQ(m.seeker_spawn, (std::vector<Cell>{{1, 1}, {3, 5}}));
}

TEST(ParseMap, GridAsAListOfQuotedRowsReadsLikeTheBlock) {
  std::string text =
      replace_once(kGood, "grid: |\n  #######\n  #h..T.#\n  #...T.#\n  #....s#\n  #######\n",
                   "grid:\n  - \"#######\"\n  - \"#h..T.#\"\n  - \"#...T.#\"\n"
                   "  - \"#....s#\"\n  - \"#######\"\n");
  const Map list = parse_map(text, "x.yaml");
  const Map block = parse_map(kGood, "x.yaml");
  ASSERT_EQ(list.grid.rows(), block.grid.rows());
  ASSERT_EQ(list.grid.cols(), block.grid.cols());
  for (int i = 0; i < block.grid.size(); ++i) {
    EXPECT_EQ(list.grid.kind(block.grid.cell(i)), block.grid.kind(block.grid.cell(i)))
        << "cell " << i;
  }
  EXPECT_EQ(list.hider_spawn, block.hider_spawn);
}

TEST(ParseMap, WindowsLineEndingsAreRead) {
  std::string crlf;
  for (const char ch : kGood) crlf += ch == '\n' ? std::string("\r\n") : std::string(1, ch);
  const Map m = parse_map(crlf, "x.yaml");
  EXPECT_EQ(m.grid.cols(), 7);
  EXPECT_EQ(m.hiding_spots.size(), 2u);
}

// ---------------------------------------------------------------------------------------------
// The grid.

TEST(ParseMapErrors, UnknownSymbolAtItsLineAndColumn) {
  // Row 2, column 4 of the grid: file line 15, column 3 + 4.
  EXPECT_TRUE(
      FailsAt(replace_once(kGood, "#...T.#", "#...Q.#"), 15, 7, {"unknown symbol 'Q'", "legend"}));
  // The first column of the first row.
  EXPECT_TRUE(FailsAt(replace_once(kGood, "  #######\n  #h", "  Q######\n  #h"), 13, 3,
                      {"unknown symbol 'Q'"}));
}

TEST(ParseMapErrors, UnknownSymbolInAListGridAtItsColumn) {
  const std::string text =
      "name: x\nlegend:\n  \".\": floor\n  \"#\": wall\ngrid:\n  - \"#####\"\n  - \"#..Q#\"\n  - "
      "\"#####\"\n"
      "hiding_spots:\n  - {name: a, cell: [1, 1]}\n";
  // Line 7 is `  - "#..Q#"`: the quote is column 5, so the Q (index 3) is column 9.
  EXPECT_TRUE(FailsAt(text, 7, 9, {"unknown symbol 'Q'"}));
}

// An unquoted row in a list grid has no opening quote before its first cell: line 7 is
// `  - Z..QZ`, whose Q is at column 8.
TEST(ParseMapErrors, UnknownSymbolInAnUnquotedListRowAtItsColumn) {
  const std::string text =
      "name: x\nlegend:\n  \".\": floor\n  \"Z\": wall\ngrid:\n  - Z...Z\n  - Z..QZ\n  - ZZZZZ\n"
      "hiding_spots:\n  - {name: a, cell: [1, 1]}\n";
  EXPECT_TRUE(FailsAt(text, 7, 8, {"unknown symbol 'Q'"}));
}

TEST(ParseMapErrors, RaggedRowAtTheLineOfTheShortRow) {
  EXPECT_TRUE(FailsAt(replace_once(kGood, "#....s#", "#....s"), 16, 3,
                      {"grid row 3 is 6 characters long, but row 0 is 7"}));
  // A longer row is as wrong as a shorter one.
  EXPECT_TRUE(FailsAt(replace_once(kGood, "#h..T.#", "#h..T.##"), 14, 3,
                      {"grid row 1 is 8 characters long"}));
}

TEST(ParseMapErrors, EmptyGrid) {
  EXPECT_TRUE(FailsAt(
      replace_once(kGood, "grid: |\n  #######\n  #h..T.#\n  #...T.#\n  #....s#\n  #######\n",
                   "grid: \"\"\n"),
      12, 7, {"grid has no rows"}));
}

// A map larger than the World's tables take is refused at its grid, with the count and the limit.
TEST(ParseMapErrors, TooManyPlayableCellsAtTheGrid) {
  std::string grid = "grid: |\n";
  for (int r = 0; r < 1001; ++r) grid += "  " + std::string(1000, '.') + "\n";
  const std::string text = replace_once(
      replace_once(kGood, "grid: |\n  #######\n  #h..T.#\n  #...T.#\n  #....s#\n  #######\n", grid),
      "  - {name: by-table, cell: [1, 5], object: table}\n", "");
  EXPECT_TRUE(FailsAt(text, 12, 7,
                      {"the map has 1001000 playable cells, more than the 1000000 a map may have",
                       "larger --cell"}));
}

// ---------------------------------------------------------------------------------------------
// Hiding spots. The spot `corner` is on line 20, its cell's '[' at column 26.

TEST(ParseMapErrors, HidingSpotOnAWall) {
  EXPECT_TRUE(FailsAt(replace_once(kGood, "[3, 1]", "[0, 3]"), 20, 26,
                      {"hiding spot 'corner' at [0, 3] is on a wall"}));
}

TEST(ParseMapErrors, HidingSpotOnAnObjectNamesTheObject) {
  EXPECT_TRUE(FailsAt(replace_once(kGood, "[3, 1]", "[2, 4]"), 20, 26,
                      {"hiding spot 'corner' at [2, 4] is on object 'table'"}));
}

TEST(ParseMapErrors, HidingSpotOutsideTheGrid) {
  for (const char* cell : {"[5, 2]", "[-1, 2]", "[1, 7]", "[2, -1]"}) {
    SCOPED_TRACE(cell);
    EXPECT_TRUE(FailsAt(replace_once(kGood, "[3, 1]", cell), 20, 26,
                        {std::string("hiding spot 'corner' at ") + cell +
                         " is outside the grid (5 rows, 7 columns)"}));
  }
}

TEST(ParseMapErrors, HidingSpotCellMustBeTwoWholeNumbers) {
  EXPECT_TRUE(
      FailsAt(replace_once(kGood, "[3, 1]", "[3, 1, 0]"), 20, 26, {"cell must be [row, col]"}));
  // Line 20 is `  - {name: corner, cell: [3, 1.5]}`: the 1.5 starts at column 30.
  EXPECT_TRUE(FailsAt(replace_once(kGood, "[3, 1]", "[3, 1.5]"), 20, 30,
                      {"col must be a whole number, not '1.5'"}));
}

TEST(ParseMapErrors, UnreachableHidingSpotNamesBothSpots) {
  // Two rooms with no door between them.
  const std::string text = room({"#########", "#...#...#", "#...#...#", "#########"},
                                {"{name: main, cell: [1, 1]}", "{name: sealed, cell: [2, 6]}"});
  // The second spot is on line 9 + 4 + 1 = 14; its '[' at column 26.
  EXPECT_TRUE(FailsAt(
      text, 14, 26, {"hiding spot 'sealed' at [2, 6] cannot be reached from hiding spot 'main'"}));
}

TEST(ParseMapErrors, UnreachableSpawnCellAtItsGridCharacter) {
  const std::vector<std::string> spot{"{name: main, cell: [1, 1]}"};
  // Grid row 2 is line 10; column 6 is column 9.
  EXPECT_TRUE(
      FailsAt(room({"#########", "#...#...#", "#...#.s.#", "#########"}, spot), 10, 9,
              {"spawn cell of the seeker at [2, 6] cannot be reached from the hiding spots"}));
  EXPECT_TRUE(FailsAt(room({"#########", "#...#..h#", "#...#...#", "#########"}, spot), 9, 10,
                      {"spawn cell of the hider at [1, 7] cannot be reached"}));
}

// Two walls touching at a corner leave a diagonal gap between the floor cells that share that
// corner. With connectivity 8 a move may not cut a blocked corner, so the gap is no door.
TEST(ParseMapErrors, DiagonalGapBetweenWallCornersDoesNotConnectRooms) {
  const std::vector<std::string> spots{"{name: north-west, cell: [1, 1]}",
                                       "{name: south-east, cell: [4, 4]}"};
  const std::vector<std::string> gap{"######", "#..###", "#..###", "###..#", "###..#", "######"};
  // The second spot is on line 9 + 6 + 1 = 16; `  - {name: south-east, cell: ` puts '[' at 30.
  EXPECT_TRUE(FailsAt(room(gap, spots), 16, 30,
                      {"'south-east' at [4, 4] cannot be reached from hiding spot 'north-west'"}));

  // Control: open one of the two walls and the rooms join, so the failure above is the gap's.
  const std::vector<std::string> open{"######", "#..###", "#...##", "###..#", "###..#", "######"};
  const auto world = World::build(parse_map(room(open, spots), "x.yaml"));
  EXPECT_LT(world->distance({1, 1}, {4, 4}), DistanceTable::kUnreachable);
}

TEST(ParseMapErrors, DuplicateSpotNames) {
  // The second `name:` value on line 20 is at column 12.
  EXPECT_TRUE(FailsAt(replace_once(kGood, "name: corner", "name: by-table"), 20, 12,
                      {"hiding spot name 'by-table' is used twice"}));
}

TEST(ParseMapErrors, SpotNamesAnObjectNotInTheLegend) {
  // Line 19 is `  - {name: by-table, cell: [1, 5], object: lamp}`: "lamp" starts at column 44.
  EXPECT_TRUE(FailsAt(
      replace_once(kGood, "object: table}\n  - {name: corner", "object: lamp}\n  - {name: corner"),
      19, 44, {"hiding spot 'by-table' names object 'lamp', which is not in the legend"}));
}

TEST(ParseMapErrors, BadSpotNameAndUnknownSpotField) {
  EXPECT_TRUE(FailsAt(replace_once(kGood, "name: corner", "name: Corner"), 20, 12,
                      {"hiding spot name 'Corner' must be lowercase letters, digits and '-'"}));
  // `  - {name: corner, cell: [3, 1], extra: 1}`: the key `extra` is at column 34.
  EXPECT_TRUE(FailsAt(replace_once(kGood, "[3, 1]}", "[3, 1], extra: 1}"), 20, 34,
                      {"unknown field 'extra' in a hiding spot"}));
}

TEST(ParseMapErrors, NoHidingSpots) {
  EXPECT_TRUE(FailsAt(without_field(kGood, "hiding_spots") + "hiding_spots: []\n", 18, 15,
                      {"hiding_spots must be a list of at least one"}));
}

// ---------------------------------------------------------------------------------------------
// Fields.

TEST(ParseMapErrors, MissingRequiredField) {
  for (const char* field : {"name", "legend", "grid", "hiding_spots"}) {
    SCOPED_TRACE(field);
    const std::string text = without_field(kGood, field);
    ASSERT_NE(text, kGood);
    EXPECT_TRUE(FailsAt(text, 1, 1, {std::string("missing required field '") + field + "'"}));
  }
  // A field written with nothing after it is missing too.
  EXPECT_TRUE(FailsAt(without_field(kGood, "hiding_spots") + "hiding_spots:\n", 1, 1,
                      {"missing required field 'hiding_spots'"}));
}

TEST(ParseMapErrors, UnknownTopLevelFieldIsATypoNotIgnored) {
  // The typo is reported as such, not as a missing 'hiding_spots', and the message lists the
  // fields that exist so that the right spelling is at hand.
  EXPECT_TRUE(FailsAt(replace_once(kGood, "hiding_spots:", "hidding_spots:"), 18, 1,
                      {"unknown field 'hidding_spots'", "hiding_spots", "field_of_view"}));
}

TEST(ParseMapErrors, BadName) {
  EXPECT_TRUE(FailsAt(replace_once(kGood, "name: x\n", "name: Big Room\n"), 1, 7,
                      {"name 'Big Room' must be lowercase letters, digits and '-'"}));
  EXPECT_TRUE(FailsAt(replace_once(kGood, "name: x\n", "name: -x\n"), 1, 7, {"name '-x'"}));
}

TEST(ParseMapErrors, BadConnectivity) {
  // Line 4 is `connectivity: VALUE`, the value at column 15.
  for (const char* value : {"6", "0", "8.5"}) {
    SCOPED_TRACE(value);
    EXPECT_TRUE(
        FailsAt(replace_once(kGood, "connectivity: 8", std::string("connectivity: ") + value), 4,
                15, {"connectivity must be 4 or 8"}));
  }
  EXPECT_TRUE(FailsAt(replace_once(kGood, "connectivity: 8", "connectivity: eight"), 4, 15,
                      {"connectivity must be a number, not 'eight'"}));
}

TEST(ParseMapErrors, FieldOfViewAngleOutOfRange) {
  // Line 5 is `field_of_view: {angle: VALUE, ...`, the value at column 24.
  for (const char* value : {"0", "-10", "360.5", "400"}) {
    SCOPED_TRACE(value);
    EXPECT_TRUE(FailsAt(replace_once(kGood, "angle: 120", std::string("angle: ") + value), 5, 24,
                        {"field_of_view.angle must be in (0, 360] degrees"}));
  }
}

TEST(ParseMapErrors, FieldOfViewRangeAndKeys) {
  // `field_of_view: {angle: 120, range: 0}`: the range value is at column 36.
  EXPECT_TRUE(FailsAt(replace_once(kGood, "range: 5", "range: 0"), 5, 36,
                      {"field_of_view.range must be a positive"}));
  EXPECT_TRUE(FailsAt(replace_once(kGood, "range: 5", "rnage: 5"), 5, 29,
                      {"unknown field 'rnage' in field_of_view"}));
}

TEST(ParseMapErrors, BadCellSize) {
  EXPECT_TRUE(FailsAt(replace_once(kGood, "cell_size: 0.25", "cell_size: -1"), 3, 12,
                      {"cell_size must be a positive number of metres"}));
}

TEST(ParseMapErrors, MalformedYamlAtTheParsersPlace) {
  // An unclosed flow mapping on line 5: the parser notices at the ':' of `legend:` (line 6,
  // column 7), where the mapping would have had to end.
  EXPECT_TRUE(FailsAt(replace_once(kGood, "range: 5}", "range: 5"), 6, 7,
                      {"not valid YAML", "end of map flow"}));
  // A legend entry indented one space too far.
  EXPECT_TRUE(
      FailsAt(replace_once(kGood, "  \"#\": wall", "   \"#\": wall"), 8, 7, {"not valid YAML"}));
}

TEST(ParseMapErrors, NotAMapping) {
  EXPECT_TRUE(FailsAt("", 1, 1, {"a map file is a YAML mapping"}));
  EXPECT_TRUE(FailsAt("- a\n- b\n", 1, 1, {"a map file is a YAML mapping"}));
}

TEST(ParseMapErrors, BadLegendEntry) {
  struct Case {
    const char* entry;  // replaces the 'T' entry on line 9
    int column;
    const char* message;
  };
  for (const Case& c : {
           Case{"\"T\": {thing: table}", 8,
                "legend entry for 'T' must be floor, wall, {object: NAME}"},
           Case{"\"T\": flor", 8, "legend entry for 'T' must be"},
           Case{"\"T\": {object: Table}", 17, "object name 'Table' must be lowercase"},
           Case{"\"T\": {spawn: nobody}", 16, "spawn must be hider, seeker or both, not 'nobody'"},
           Case{"\"TT\": {object: table}", 3, "legend symbol 'TT' must be one visible character"},
           Case{"\" \": {object: table}", 3, "legend symbol ' ' must be one visible character"},
       }) {
    SCOPED_TRACE(c.entry);
    EXPECT_TRUE(
        FailsAt(replace_once(kGood, "\"T\": {object: table}", c.entry), 9, c.column, {c.message}));
  }
  // The legend as a plain value instead of a mapping; it then is the last line, 15.
  EXPECT_TRUE(FailsAt(without_field(kGood, "legend") + "legend: floor\n", 15, 9,
                      {"legend must map each grid symbol"}));
}

// A key that is not a plain value (a YAML sequence or mapping used as a key) is a MapError at
// the key, not a yaml-cpp conversion error without the file's name.
TEST(ParseMapErrors, NonScalarKeyIsAMapError) {
  EXPECT_TRUE(FailsAt("[1, 2]: x\n" + std::string(kGood), 1, 1, {}));
  EXPECT_TRUE(
      FailsAt(replace_once(kGood, "\"h\": {spawn: hider}", "[h]: {spawn: hider}"), 10, 3, {}));
}

// YAML requires the keys of a mapping to be unique, but yaml-cpp keeps both; the reader reports
// the second. Otherwise a second `hiding_spots:` would be silently ignored and a legend symbol
// given twice would silently take its second meaning.
TEST(ParseMapErrors, DuplicateKeyIsAnError) {
  EXPECT_TRUE(FailsAt(std::string(kGood) + "hiding_spots:\n  - {name: other, cell: [3, 2]}\n", 21,
                      1, {"hiding_spots"}));
  EXPECT_TRUE(FailsAt(replace_once(kGood, "  \"#\": wall\n", "  \"#\": wall\n  \".\": wall\n"), 9,
                      3, {"'.'"}));
}

// ---------------------------------------------------------------------------------------------
// Files.

TEST(LoadMapFile, LoadsAFileWhoseNameMatches) {
  TempDir dir;
  const fs::path file = dir.write("x.yaml", kGood);
  const Map m = load_map_file(file);
  EXPECT_EQ(m.name, "x");
  EXPECT_EQ(m.source, file.string());
  EXPECT_EQ(m.hiding_spots.size(), 2u);
}

TEST(LoadMapFile, MissingFileNamesThePath) {
  TempDir dir;
  const fs::path file = dir.path() / "nope.yaml";
  try {
    load_map_file(file);
    FAIL() << "no error for a missing file";
  } catch (const MapError& e) {
    EXPECT_EQ(e.line(), 0);
    EXPECT_EQ(e.column(), 0);
    EXPECT_EQ(e.file(), file.string());
    EXPECT_EQ(std::string(e.what()), file.string() + ": cannot open the file");
  }
}

TEST(LoadMapFile, NameMustEqualTheFileStem) {
  TempDir dir;
  const fs::path file = dir.write("other.yaml", kGood);
  try {
    load_map_file(file);
    FAIL() << "no error for a map named 'x' in other.yaml";
  } catch (const MapError& e) {
    EXPECT_EQ(e.line(), 0);
    EXPECT_EQ(std::string(e.what()),
              file.string() + ": the map's name 'x' differs from the file name 'other'");
  }
}

TEST(LoadMapFile, ErrorsInAFileNameThatFile) {
  TempDir dir;
  const fs::path file = dir.write("x.yaml", replace_once(kGood, "#...T.#", "#...Q.#"));
  try {
    load_map_file(file);
    FAIL() << "no error";
  } catch (const MapError& e) {
    EXPECT_EQ(e.file(), file.string());
    EXPECT_TRUE(std::string(e.what()).starts_with(file.string() + ":15:7: unknown symbol 'Q'"))
        << e.what();
  }
}

TEST(ResolveMap, ByNameInTheMapsFolder) {
  EXPECT_EQ(resolve_map("small-dense-room", kMapsDir), kMapsDir / "small-dense-room.yaml");
  EXPECT_EQ(resolve_map("crossroad", kMapsDir), kMapsDir / "crossroad.yaml");
}

TEST(ResolveMap, ByPathWhateverTheMapsFolder) {
  TempDir dir;
  const fs::path file = dir.write("x.yaml", kGood);
  EXPECT_EQ(resolve_map(file.string(), kMapsDir), file);
  const fs::path shipped = kMapsDir / "crossroad.yaml";
  EXPECT_EQ(resolve_map(shipped.string(), dir.path()), shipped);
}

TEST(ResolveMap, UnknownNameListsTheAvailableMaps) {
  try {
    resolve_map("nosuchmap", kMapsDir);
    FAIL() << "no error for an unknown map";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_TRUE(contains(what, "'nosuchmap'")) << what;
    EXPECT_TRUE(contains(what, kMapsDir.string())) << what;
    for (const char* name :
         {"small-dense-room", "medium-dense-room", "large-sparse-room", "crossroad"}) {
      EXPECT_TRUE(contains(what, name)) << "lacks " << name << ": " << what;
    }
  }
  TempDir empty;
  try {
    resolve_map("nosuchmap", empty.path());
    FAIL() << "no error for an unknown map";
  } catch (const std::invalid_argument& e) {
    EXPECT_TRUE(contains(e.what(), "none there")) << e.what();
  }
}

TEST(ListMapFiles, OnlyYamlFilesSortedByName) {
  TempDir dir;
  for (const char* name : {"b.yaml", "a.yaml", "c-1.yaml", "c.yml", "notes.txt", "yaml"})
    dir.write(name, "x");
  fs::create_directories(dir.path() / "d.yaml");  // a folder, not a map
  EXPECT_EQ(list_map_files(dir.path()),
            (std::vector<fs::path>{dir.path() / "a.yaml", dir.path() / "b.yaml",
                                   dir.path() / "c-1.yaml"}));
  EXPECT_TRUE(list_map_files(dir.path() / "no-such-folder").empty());
}

TEST(ListMapFiles, TheShippedMapsInOrder) {
  const auto files = list_map_files(kMapsDir);
  std::vector<std::string> stems;
  for (const auto& f : files) stems.push_back(f.stem().string());
  EXPECT_TRUE(std::is_sorted(files.begin(), files.end()));
  for (const char* name :
       {"crossroad", "large-sparse-room", "medium-dense-room", "small-dense-room"}) {
    EXPECT_NE(std::find(stems.begin(), stems.end(), name), stems.end()) << name;
  }
}

}  // namespace
}  // namespace cdp
