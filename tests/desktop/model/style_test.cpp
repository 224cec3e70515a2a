// The one look both clients share (model/style, assets/style.json): the file compiled in is the
// file in assets/, every kind of object on the shipped maps has its own look, and a style file
// that is not as assets/README.md says is refused naming the field.

#include "model/style.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cdp/io/map_file.hpp"

namespace cdp::client::test {
namespace {

std::string read(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

const std::filesystem::path kStyleFile =
    std::filesystem::path(CDP_SOURCE_DIR) / "assets/style.json";

TEST(Style, TheBuiltInStyleIsTheAssetsFileAsItIsNow) {
  EXPECT_EQ(built_in_style_json(), read(kStyleFile))
      << "the client was built from another assets/style.json: rebuild";
  const Style& s = style();
  EXPECT_EQ(s.wall.name, "wall");
  EXPECT_EQ(s.seeker.name, "robot");  // the participant's word for the seeker
  EXPECT_FALSE(s.robot.parts.empty());
  EXPECT_FALSE(s.strategies.empty());
}

TEST(Style, ColoursAreReadExactly) {
  const nlohmann::json j = nlohmann::json::parse(read(kStyleFile));
  const std::string wall = j["terrain"]["wall"]["colour"];
  const Rgba& c = style().wall.colour;
  char text[8];
  std::snprintf(text, sizeof text, "#%02x%02x%02x", c.r, c.g, c.b);
  EXPECT_EQ(text, wall);
  const Style eight =
      parse_style(std::string(built_in_style_json())
                      .replace(read(kStyleFile).find(wall), wall.size(), "#10203040"),
                  "x");
  EXPECT_EQ(eight.wall.colour, (Rgba{0x10, 0x20, 0x30, 0x40}));
}

// Every kind of object a shipped map names is drawn in its own colour and icon, with a name a
// participant reads, not the default box.
TEST(Style, EveryObjectKindOnTheShippedMapsHasItsOwnLook) {
  int kinds = 0;
  for (const auto& entry : std::filesystem::directory_iterator(CDP_MAPS_DIR)) {
    if (entry.path().extension() != ".yaml") continue;
    const Map map = load_map_file(entry.path());
    for (const std::string& kind : map.grid.object_names()) {
      ++kinds;
      EXPECT_TRUE(style().objects.contains(kind))
          << entry.path().filename() << " has \"" << kind << "\", which assets/style.json lacks";
    }
  }
  EXPECT_GT(kinds, 10);
}

TEST(Style, AKindTheStyleDoesNotKnowLooksLikeTheDefaultWithItsOwnName) {
  const ObjectStyle o = style().object("jukebox");
  EXPECT_EQ(o.name, "jukebox");
  EXPECT_EQ(o.colour, style().object_default.colour);
  EXPECT_EQ(o.icon.size(), style().object_default.icon.size());
  session::MapLayout map;
  map.legend = {{'J', "jukebox"}, {'D', "desk"}};
  EXPECT_EQ(object_kind(&map, 'D'), "desk");
  EXPECT_EQ(object_kind(&map, 'Z'), "");
  EXPECT_EQ(symbol_style(style(), &map, 'D').name, style().objects.at("desk").name);
  EXPECT_EQ(symbol_style(style(), &map, '#').colour, style().wall.colour);
}

TEST(Style, ShapesAreReadWithTheirDefaults) {
  const Style& s = style();
  const Primitive& band = s.robot.parts.at(3);
  EXPECT_TRUE(band.facing);
  EXPECT_TRUE(band.colour.has_value());
  const Drawing& bookshelf = s.objects.at("bookshelf").icon;
  ASSERT_GE(bookshelf.size(), 2u);
  EXPECT_EQ(bookshelf[0].shape, Primitive::Shape::Rect);
  EXPECT_FALSE(bookshelf[0].fill);
  EXPECT_EQ(bookshelf[1].shape, Primitive::Shape::Line);
  EXPECT_FLOAT_EQ(bookshelf[1].width, 0.06f);     // the default stroke
  EXPECT_FALSE(bookshelf[1].colour.has_value());  // drawn in marks.icon_ink
}

// A broken style file names itself and the field that is wrong.
void expect_refused(const std::string& edit_from, const std::string& edit_to,
                    const std::string& names) {
  std::string text(built_in_style_json());
  const auto at = text.find(edit_from);
  ASSERT_NE(at, std::string::npos) << edit_from;
  text.replace(at, edit_from.size(), edit_to);
  try {
    parse_style(text, "my-style.json");
    ADD_FAILURE() << "accepted " << edit_to;
  } catch (const StyleError& e) {
    EXPECT_NE(std::string(e.what()).find("my-style.json: " + names), std::string::npos) << e.what();
  }
}

TEST(Style, ABrokenFileIsRefusedNamingTheField) {
  const nlohmann::json j = nlohmann::json::parse(built_in_style_json());
  const std::string wall = j["terrain"]["wall"]["colour"];
  expect_refused("\"colour\": \"" + wall + "\"", "\"colour\": \"grey\"", "terrain.wall.colour");
  expect_refused("\"colour\": \"" + wall + "\"", "\"colour\": \"#12345g\"", "terrain.wall.colour");
  expect_refused("\"shape\": \"rect\"", "\"shape\": \"star\"", "objects.desk.icon[0].shape");
  expect_refused("\"height\": 0.8", "\"height\": \"tall\"", "robot.height");
  expect_refused("\"ceiling\"", "\"sky\"", "first_person: missing \"ceiling\"");
  expect_refused("{", "[", "not JSON");
  // At the top level the message names no field, only the file and what is wrong.
  for (const auto& [text, message] : {std::pair{"[1, 2]", "list.json: expected an object"},
                                      std::pair{"{}", "list.json: missing \"terrain\""}}) {
    try {
      parse_style(text, "list.json");
      ADD_FAILURE() << "accepted " << text;
    } catch (const StyleError& e) {
      EXPECT_STREQ(e.what(), message);
    }
  }
  EXPECT_THROW(load_style("/nonexistent/style.json"), StyleError);
}

}  // namespace
}  // namespace cdp::client::test
