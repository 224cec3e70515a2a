#pragma once
// The one look both clients share: assets/style.json (assets/README.md says what each field
// is), compiled into the desktop client when it is built, as the web client bundles it. Colours,
// display names and icons per object kind, the agents' colours, the first-person view's colours
// and seams, and the robot's sprite. `cdp-client --style FILE` draws with another file instead
// (a colour-blind palette, or a test that changes one colour).

#include <cstdint>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "cdp/session/protocol.hpp"
#include "model/rgba.hpp"

namespace cdp::client {

// A style file that cannot be read or is not as assets/README.md says: names the file and field.
class StyleError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// One shape of an icon or of the robot's sprite, in a unit box (x right, y down).
struct Primitive {
  enum class Shape { Rect, Circle, Line };
  Shape shape = Shape::Rect;
  float x = 0, y = 0, w = 0, h = 0;  // a rect's corner and size; a circle's centre; a line's start
  float r = 0;                       // a circle's radius, a rect's corner radius
  float x1 = 0, y1 = 0;              // a line's end
  float width = 0.06f;               // a line's or an outline's width
  bool fill = true;
  std::optional<Rgba> colour;  // else the drawing's default (icons: marks.icon_ink)
  bool facing = false;         // the robot's: drawn only when it faces the viewer
};
using Drawing = std::vector<Primitive>;

struct ObjectStyle {
  std::string name;  // what a participant reads ("coffee table")
  Rgba colour;
  Drawing icon;
};

struct Seam {
  double width = 0;  // in cells, either side of a cell's edge
  double shade = 1;  // the colour's factor on the seam
};

struct Style {
  ObjectStyle wall, floor, unknown;  // terrain: no icons
  struct Agent {
    std::string name;
    Rgba colour;
  };
  Agent hider, seeker;
  Rgba target_spot, hiding_spot, caught, escaped, icon_ink;
  std::vector<Rgba> strategies;
  struct FirstPerson {
    Rgba ceiling, floor_lit, floor_dim, beyond_range;
    Seam tile_seam, wall_seam;
    double side_face_shade = 0.8;
    double object_height = 0.6;  // an object's height as a share of a wall's
  } first_person;
  std::map<std::string, ObjectStyle, std::less<>> objects;  // by the map legend's object name
  ObjectStyle object_default;
  struct Robot {
    double height = 0.8;  // the sprite box's height as a share of a wall's; as wide as tall
    Drawing parts;
  } robot;
  std::string text_font, bold_font;           // paths relative to assets/
  std::map<std::string, std::string> sounds;  // cue -> path relative to assets/

  // The style of the legend's object `kind`: its entry, else object_default named `kind`.
  ObjectStyle object(std::string_view kind) const;
  Rgba strategy(int i) const;  // strategy i's colour, the palette repeating
};

// A map symbol's kind on `map`: the legend's name for it ("desk"), "" when the map does not
// say (or there is no map yet).
std::string object_kind(const session::MapLayout* map, char symbol);
// How a map symbol looks: '#' the wall's, '.' the floor's, ' ' (not seen yet) the unknown's,
// anything else its object kind's.
ObjectStyle symbol_style(const Style& s, const session::MapLayout* map, char symbol);

// Reads a style file's text; `source` names it in errors.
Style parse_style(std::string_view json_text, const std::string& source);
Style load_style(const std::string& path);

// assets/style.json as it was when the client was built.
std::string_view built_in_style_json();
// The style the panels draw with: the built-in one unless use_style replaced it (at start-up,
// before any frame).
const Style& style();
void use_style(Style s);

}  // namespace cdp::client
