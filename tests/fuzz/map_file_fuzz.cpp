// Fuzzes the map file parser, parse_map (io/map_file.hpp), with the whole input as the file's
// text. A bad file must be a MapError naming a place in the text; a map that parses must hold
// what the reader promises (docs/maps.md): a well-formed grid, valid names, hiding spots on
// distinct floor cells, spawn cells on floor, a field of view in range.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <string>
#include <string_view>

#include "cdp/io/map_file.hpp"

namespace {

[[noreturn]] void fail(const char* what) {
  std::fprintf(stderr, "map_file_fuzz: a parsed map breaks a promise: %s\n", what);
  std::abort();
}

void check(bool ok, const char* what) {
  if (!ok) fail(what);
}

bool valid_name(const std::string& s) {
  return !s.empty() && s.front() != '-' && std::all_of(s.begin(), s.end(), [](char ch) {
    return (ch >= 'a' && ch <= 'z') || (ch >= '0' && ch <= '9') || ch == '-';
  });
}

void check_map(const cdp::Map& map, std::size_t text_size) {
  const cdp::Grid& g = map.grid;
  check(g.rows() > 0 && g.cols() > 0, "an empty grid");
  // Every cell is a character of the text, so the grid cannot be larger than it.
  check(static_cast<std::size_t>(g.rows()) * static_cast<std::size_t>(g.cols()) <= text_size,
        "a grid larger than its text");
  check(g.size() == g.rows() * g.cols(), "size() is not rows x cols");
  for (int i = 0; i < g.size(); ++i) {
    const cdp::Cell c = g.cell(i);
    check(g.in_bounds(c) && g.index(c) == i, "cell() and index() disagree");
    const bool object = g.kind(c) == cdp::CellKind::Object;
    check(object == g.object_at(c).has_value(), "an object cell without an object, or the reverse");
  }
  check(map.object_symbols.size() == g.object_names().size(), "not one symbol for each object");
  for (const auto& name : g.object_names()) check(valid_name(name), "an invalid object name");
  check(valid_name(map.name), "an invalid map name");
  check(map.cell_size_m > 0, "cell_size not positive");
  check(map.field_of_view.angle_degrees > 0 && map.field_of_view.angle_degrees <= 360,
        "field_of_view.angle out of (0, 360]");
  check(map.field_of_view.range_cells > 0, "field_of_view.range not positive");
  check(!map.hiding_spots.empty(), "no hiding spot");
  std::set<std::string> names;
  for (const auto& s : map.hiding_spots) {
    check(valid_name(s.name), "an invalid hiding spot name");
    check(names.insert(s.name).second, "two hiding spots of one name");
    check(g.in_bounds(s.cell), "a hiding spot outside the grid");
    check(g.kind(s.cell) == cdp::CellKind::Floor, "a hiding spot off the floor");
    if (!s.object.empty()) {
      const auto& objs = g.object_names();
      check(std::find(objs.begin(), objs.end(), s.object) != objs.end(),
            "a hiding spot at an object the map does not have");
    }
  }
  for (const auto* cells : {&map.hider_spawn, &map.seeker_spawn}) {
    for (const cdp::Cell& c : *cells) {
      check(g.in_bounds(c) && g.kind(c) == cdp::CellKind::Floor, "a spawn cell off the floor");
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    check_map(cdp::parse_map(text, "fuzz.yaml"), size);
  } catch (const cdp::MapError& e) {
    if (e.file() != "fuzz.yaml" || e.message().empty()) fail("a MapError without file or message");
    if (e.line() < 0 || e.column() < 0) fail("a MapError at a negative place");
  }
  // Anything else thrown (a yaml-cpp exception, std::out_of_range, ...) escapes: libFuzzer
  // reports it as a crash, because the reader promises a MapError for every bad file.
  return 0;
}
