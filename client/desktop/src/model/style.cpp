#include "model/style.hpp"

#include <algorithm>
#include <fstream>
#include <initializer_list>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <utility>

namespace cdp::client {

namespace {

using nlohmann::json;

// Reads one style file, naming the field that is wrong in every error.
class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& field, const std::string& what) const {
    throw StyleError(source_ + ": " + (field.empty() ? "" : field + ": ") + what);
  }
  const json& at(const json& j, const std::string& field, const char* key) const {
    if (!j.is_object()) fail(field, "expected an object");
    if (!j.contains(key)) fail(field, std::string("missing \"") + key + "\"");
    return j.at(key);
  }
  std::string text(const json& j, const std::string& field) const {
    if (!j.is_string()) fail(field, "expected a string");
    return j.get<std::string>();
  }
  double number(const json& j, const std::string& field) const {
    if (!j.is_number()) fail(field, "expected a number");
    return j.get<double>();
  }
  Rgba colour(const json& j, const std::string& field) const;
  Primitive primitive(const json& j, const std::string& field) const;
  Drawing drawing(const json& j, const std::string& field) const;
  ObjectStyle object(const json& j, const std::string& field, bool with_icon) const;
  Seam seam(const json& j, const std::string& field) const {
    return {number(at(j, field, "width"), field + ".width"),
            number(at(j, field, "shade"), field + ".shade")};
  }

 private:
  std::string source_;
};

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

Rgba Reader::colour(const json& j, const std::string& field) const {
  const std::string s = text(j, field);
  // "#rrggbb" or "#rrggbbaa", as CSS writes them, so that the web client uses the text as it is.
  if ((s.size() != 7 && s.size() != 9) || s[0] != '#')
    fail(field, "\"" + s + "\" is not a colour: write #rrggbb or #rrggbbaa");
  std::uint8_t v[4] = {0, 0, 0, 255};
  for (std::size_t i = 1; i + 1 < s.size(); i += 2) {
    const int hi = hex_digit(s[i]), lo = hex_digit(s[i + 1]);
    if (hi < 0 || lo < 0) fail(field, "\"" + s + "\" is not a colour: hex digits only");
    v[(i - 1) / 2] = static_cast<std::uint8_t>(hi * 16 + lo);
  }
  return {v[0], v[1], v[2], v[3]};
}

Primitive Reader::primitive(const json& j, const std::string& field) const {
  Primitive p;
  const std::string shape = text(at(j, field, "shape"), field + ".shape");
  auto num = [&](const char* key, float fallback) {
    return j.contains(key) ? static_cast<float>(number(j.at(key), field + "." + key)) : fallback;
  };
  auto need = [&](const char* key) {
    return static_cast<float>(number(at(j, field, key), field + "." + key));
  };
  if (shape == "rect") {
    p.shape = Primitive::Shape::Rect;
    p.x = need("x"), p.y = need("y"), p.w = need("w"), p.h = need("h"), p.r = num("r", 0);
  } else if (shape == "circle") {
    p.shape = Primitive::Shape::Circle;
    p.x = need("x"), p.y = need("y"), p.r = need("r");
  } else if (shape == "line") {
    p.shape = Primitive::Shape::Line;
    p.x = need("x0"), p.y = need("y0"), p.x1 = need("x1"), p.y1 = need("y1");
  } else {
    fail(field + ".shape", "\"" + shape + "\": expected rect, circle or line");
  }
  p.width = num("width", p.width);
  if (j.contains("fill")) {
    if (!j.at("fill").is_boolean()) fail(field + ".fill", "expected true or false");
    p.fill = j.at("fill").get<bool>();
  }
  if (j.contains("colour")) p.colour = colour(j.at("colour"), field + ".colour");
  if (j.contains("facing")) {
    if (!j.at("facing").is_boolean()) fail(field + ".facing", "expected true or false");
    p.facing = j.at("facing").get<bool>();
  }
  return p;
}

Drawing Reader::drawing(const json& j, const std::string& field) const {
  if (!j.is_array()) fail(field, "expected a list of shapes");
  Drawing d;
  for (std::size_t i = 0; i < j.size(); ++i)
    d.push_back(primitive(j[i], field + "[" + std::to_string(i) + "]"));
  return d;
}

ObjectStyle Reader::object(const json& j, const std::string& field, bool with_icon) const {
  ObjectStyle o;
  if (j.contains("name")) o.name = text(j.at("name"), field + ".name");
  o.colour = colour(at(j, field, "colour"), field + ".colour");
  if (with_icon) o.icon = drawing(at(j, field, "icon"), field + ".icon");
  return o;
}

void read_first_person(const Reader& in, const json& j, Style& s) {
  const std::string f = "first_person";
  Style::FirstPerson& fp = s.first_person;
  fp.ceiling = in.colour(in.at(j, f, "ceiling"), f + ".ceiling");
  fp.floor_lit = in.colour(in.at(j, f, "floor_lit"), f + ".floor_lit");
  fp.floor_dim = in.colour(in.at(j, f, "floor_dim"), f + ".floor_dim");
  fp.beyond_range = in.colour(in.at(j, f, "beyond_range"), f + ".beyond_range");
  fp.tile_seam = in.seam(in.at(j, f, "tile_seam"), f + ".tile_seam");
  fp.wall_seam = in.seam(in.at(j, f, "wall_seam"), f + ".wall_seam");
  fp.side_face_shade = in.number(in.at(j, f, "side_face_shade"), f + ".side_face_shade");
  fp.object_height = in.number(in.at(j, f, "object_height"), f + ".object_height");
}

void read_agents_and_marks(const Reader& in, const json& j, Style& s) {
  const json& agents = in.at(j, "", "agents");
  for (auto [agent, key] : {std::pair{&s.hider, "hider"}, std::pair{&s.seeker, "seeker"}}) {
    const std::string f = std::string("agents.") + key;
    const json& a = in.at(agents, "agents", key);
    agent->name = in.text(in.at(a, f, "name"), f + ".name");
    agent->colour = in.colour(in.at(a, f, "colour"), f + ".colour");
  }
  const json& marks = in.at(j, "", "marks");
  const std::initializer_list<std::pair<Rgba*, const char*>> kinds{{&s.target_spot, "target_spot"},
                                                                   {&s.hiding_spot, "hiding_spot"},
                                                                   {&s.caught, "caught"},
                                                                   {&s.escaped, "escaped"},
                                                                   {&s.icon_ink, "icon_ink"}};
  for (auto [mark, key] : kinds)
    *mark = in.colour(in.at(marks, "marks", key), std::string("marks.") + key);
  const json& strategies = in.at(j, "", "strategies");
  if (!strategies.is_array() || strategies.empty()) in.fail("strategies", "expected colours");
  for (std::size_t i = 0; i < strategies.size(); ++i)
    s.strategies.push_back(in.colour(strategies[i], "strategies[" + std::to_string(i) + "]"));
}

void read_objects(const Reader& in, const json& j, Style& s) {
  const json& objects = in.at(j, "", "objects");
  if (!objects.is_object()) in.fail("objects", "expected kinds of object");
  for (const auto& [kind, o] : objects.items()) {
    ObjectStyle style = in.object(o, "objects." + kind, true);
    if (style.name.empty()) style.name = kind;
    s.objects.emplace(kind, std::move(style));
  }
  s.object_default = in.object(in.at(j, "", "object_default"), "object_default", true);
}

void read_assets(const Reader& in, const json& j, Style& s) {
  const json& robot = in.at(j, "", "robot");
  s.robot.height = in.number(in.at(robot, "robot", "height"), "robot.height");
  s.robot.parts = in.drawing(in.at(robot, "robot", "parts"), "robot.parts");
  const json& fonts = in.at(j, "", "fonts");
  s.text_font = in.text(in.at(fonts, "fonts", "text"), "fonts.text");
  s.bold_font = in.text(in.at(fonts, "fonts", "bold"), "fonts.bold");
  const json& sounds = in.at(j, "", "sounds");
  if (!sounds.is_object()) in.fail("sounds", "expected cue names and files");
  for (const auto& [cue, file] : sounds.items())
    s.sounds.emplace(cue, in.text(file, "sounds." + cue));
}

std::unique_ptr<Style>& current() {
  static std::unique_ptr<Style> s;
  return s;
}

}  // namespace

ObjectStyle Style::object(std::string_view kind) const {
  if (const auto it = objects.find(kind); it != objects.end()) return it->second;
  ObjectStyle o = object_default;
  o.name = std::string(kind);
  return o;
}

Rgba Style::strategy(int i) const {
  if (strategies.empty()) return {};
  return strategies[static_cast<std::size_t>(std::max(i, 0)) % strategies.size()];
}

std::string object_kind(const session::MapLayout* map, char symbol) {
  if (!map) return "";
  for (const auto& [sym, meaning] : map->legend)
    if (sym == symbol) return meaning;
  for (const auto& o : map->objects)
    if (o.symbol == symbol) return o.name;
  return "";
}

ObjectStyle symbol_style(const Style& s, const session::MapLayout* map, char symbol) {
  if (symbol == '#') return s.wall;
  if (symbol == '.') return s.floor;
  if (symbol == ' ') return s.unknown;
  const std::string kind = object_kind(map, symbol);
  return s.object(kind.empty() ? std::string(1, symbol) : kind);
}

Style parse_style(std::string_view json_text, const std::string& source) {
  json j;
  try {
    j = json::parse(json_text);
  } catch (const json::parse_error& e) {
    throw StyleError(source + ": not JSON: " + e.what());
  }
  const Reader in(source);
  Style s;
  const json& terrain = in.at(j, "", "terrain");
  s.wall = in.object(in.at(terrain, "terrain", "wall"), "terrain.wall", false);
  s.floor = in.object(in.at(terrain, "terrain", "floor"), "terrain.floor", false);
  s.unknown = in.object(in.at(terrain, "terrain", "unknown"), "terrain.unknown", false);
  read_agents_and_marks(in, j, s);
  read_first_person(in, in.at(j, "", "first_person"), s);
  read_objects(in, j, s);
  read_assets(in, j, s);
  return s;
}

Style load_style(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw StyleError(path + ": cannot read the file");
  std::stringstream text;
  text << in.rdbuf();
  return parse_style(text.str(), path);
}

const Style& style() {
  auto& s = current();
  if (!s) s = std::make_unique<Style>(parse_style(built_in_style_json(), "assets/style.json"));
  return *s;
}

void use_style(Style s) { current() = std::make_unique<Style>(std::move(s)); }

}  // namespace cdp::client
