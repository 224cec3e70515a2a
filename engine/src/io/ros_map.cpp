#include "cdp/io/ros_map.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <sstream>

#include "cdp/io/map_file.hpp"
#include "cdp/world/hiding_spots.hpp"
#include "cdp/world/world.hpp"

namespace cdp {

std::string_view ros_map_mode_name(RosMapMode m) {
  switch (m) {
    case RosMapMode::Trinary:
      return "trinary";
    case RosMapMode::Scale:
      return "scale";
    case RosMapMode::Raw:
      return "raw";
  }
  return "?";
}

PixelClass classify(std::int8_t occupancy) {
  if (occupancy < 0) return PixelClass::Unknown;
  return occupancy >= kRosOccupied ? PixelClass::Occupied : PixelClass::Free;
}

namespace {

std::string quote(const std::string& s) { return "'" + s + "'"; }

// The shortest decimal text that reads back as the same double.
// Metres for the description: rounded to a micrometre, so that sums like -10 + 7.3 read -2.7.
std::string metres_text(double v) {
  const double r = std::round(v * 1e6) / 1e6;
  std::array<char, 32> buf{};
  const auto res = std::to_chars(buf.data(), buf.data() + buf.size(), r == 0 ? 0.0 : r);
  return std::string(buf.data(), res.ptr);
}

std::string number_text(double v) {
  std::array<char, 32> buf{};
  const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return std::string(buf.data(), r.ptr);
}

[[noreturn]] void fail_at(const std::filesystem::path& file, const YAML::Node& at,
                          const std::string& message) {
  const auto m = at.Mark();
  throw MapError(file.string(), m.line >= 0 ? m.line + 1 : 0, m.column >= 0 ? m.column + 1 : 0,
                 message);
}

// The fields as nav2_map_server's loadMapYaml reads them: image, resolution, origin, negate,
// occupied_thresh and free_thresh are required, mode defaults to trinary, other keys are ignored.
class InfoReader {
 public:
  InfoReader(std::string_view text, std::filesystem::path yaml, RosThresholds given = {})
      : text_(text), yaml_(std::move(yaml)), given_(given) {}

  // The thresholds: the yaml's, or those given instead (the yaml's are then not read). map_server
  // checks them only when saving; a map whose thresholds are out of order would load as nonsense
  // (every pixel both "above occupied" and "below free"), so it is refused.
  void read_thresholds(RosMapInfo& info) const {
    info.free_thresh_given = given_.free_thresh.has_value();
    info.occupied_thresh_given = given_.occupied_thresh.has_value();
    const auto threshold = [&](const std::optional<double>& given, const char* key) {
      if (given) {
        if (!(*given >= 0 && *given <= 1)) {
          throw MapError(
              yaml_.string(), 0, 0,
              std::string("the ") + key + " given (" + number_text(*given) + ") is not in [0, 1]");
        }
        return *given;
      }
      const double v = number(key);
      if (!(v >= 0 && v <= 1)) fail_at(yaml_, root_[key], std::string(key) + " must be in [0, 1]");
      return v;
    };
    info.occupied_thresh = threshold(given_.occupied_thresh, "occupied_thresh");
    info.free_thresh = threshold(given_.free_thresh, "free_thresh");
    if (!(info.free_thresh < info.occupied_thresh)) {
      const auto said = [](bool given) { return given ? ", given" : ", the yaml's"; };
      const bool any_given = info.free_thresh_given || info.occupied_thresh_given;
      const std::string what =
          "thresholds out of order: free_thresh (" + number_text(info.free_thresh) +
          (any_given ? said(info.free_thresh_given) : "") + ") must be below occupied_thresh (" +
          number_text(info.occupied_thresh) + (any_given ? said(info.occupied_thresh_given) : "") +
          ")";
      if (any_given) throw MapError(yaml_.string(), 0, 0, what);
      fail_at(yaml_, root_["free_thresh"], what);
    }
  }

  // An absolute `image` from another machine: the image beside the yaml under its base name, if
  // the path does not exist here and that file does (a departure from map_server, which fails).
  void use_image_beside_yaml(RosMapInfo& info, const std::filesystem::path& given) const {
    std::error_code ec;
    const std::filesystem::path beside = yaml_.parent_path() / given.filename();
    if (std::filesystem::exists(given, ec) || !std::filesystem::is_regular_file(beside, ec)) return;
    info.image = beside;
    info.image_fallback = "image " + quote(given.string()) + " does not exist here; read " +
                          quote(beside.string()) + " beside the yaml instead";
  }

  RosMapInfo read() {
    try {
      root_ = YAML::Load(std::string(text_));
    } catch (const YAML::ParserException& e) {
      throw MapError(yaml_.string(), e.mark.line + 1, e.mark.column + 1,
                     "not valid YAML: " + e.msg);
    }
    if (!root_.IsMap())
      throw MapError(yaml_.string(), 1, 1,
                     "a ROS map file is a YAML mapping with image, resolution, origin, ...");
    RosMapInfo info;
    info.yaml = yaml_;
    const YAML::Node image = required("image");
    if (!image.IsScalar() || image.Scalar().empty())
      fail_at(yaml_, image, "image must name the map's image file");
    info.image_line = image.Mark().line + 1;
    info.image_column = image.Mark().column + 1;
    // Relative to the yaml's folder, as map_server resolves it (not to the working directory).
    const std::filesystem::path image_path(image.Scalar());
    info.image = image_path.is_absolute() ? image_path : yaml_.parent_path() / image_path;
    if (image_path.is_absolute()) use_image_beside_yaml(info, image_path);

    info.resolution = number("resolution");
    if (!(info.resolution > 0 && std::isfinite(info.resolution)))
      fail_at(yaml_, root_["resolution"],
              "resolution must be a positive number of metres per pixel");

    const YAML::Node origin = required("origin");
    if (!origin.IsSequence() || origin.size() != 3) {
      fail_at(yaml_, origin,
              "origin must be [x, y, yaw] (3 numbers), the pose of the image's lower-left corner");
    }
    info.origin_x = element(origin, 0, "origin x");
    info.origin_y = element(origin, 1, "origin y");
    info.origin_yaw = element(origin, 2, "origin yaw");
    if (!std::isfinite(info.origin_x) || !std::isfinite(info.origin_y) ||
        !std::isfinite(info.origin_yaw)) {
      fail_at(yaml_, origin, "origin must be [x, y, yaw] of finite numbers");
    }

    const YAML::Node negate = required("negate");
    // map_server reads an int, then a bool; we take 0, 1, true or false and refuse other numbers
    // (map_server would treat any non-zero number as true).
    if (!negate.IsScalar()) fail_at(yaml_, negate, "negate must be 0 or 1");
    const std::string nv = negate.Scalar();
    if (nv == "0" || nv == "false")
      info.negate = false;
    else if (nv == "1" || nv == "true")
      info.negate = true;
    else
      fail_at(yaml_, negate, "negate must be 0 or 1 (or false/true), not " + quote(nv));

    read_thresholds(info);
    if (const YAML::Node mode = root_["mode"]; mode && !mode.IsNull()) {
      if (!mode.IsScalar()) fail_at(yaml_, mode, "mode must be trinary, scale or raw");
      const std::string m = mode.Scalar();
      if (m == "trinary")
        info.mode = RosMapMode::Trinary;
      else if (m == "scale")
        info.mode = RosMapMode::Scale;
      else if (m == "raw")
        info.mode = RosMapMode::Raw;
      else
        fail_at(yaml_, mode, "mode must be trinary, scale or raw, not " + quote(m));
    }
    return info;
  }

 private:
  YAML::Node required(const char* field) const {
    const YAML::Node n = root_[field];
    if (!n || n.IsNull())
      throw MapError(yaml_.string(), 1, 1, std::string("missing required field '") + field + "'");
    return n;
  }
  double as_number(const YAML::Node& n, const std::string& field) const {
    if (!n.IsScalar()) fail_at(yaml_, n, field + " must be a number");
    try {
      return n.as<double>();
    } catch (const YAML::Exception&) {
      fail_at(yaml_, n, field + " must be a number, not " + quote(n.Scalar()));
    }
  }
  double number(const char* field) const { return as_number(required(field), field); }
  double element(const YAML::Node& seq, std::size_t k, const std::string& field) const {
    return as_number(seq[k], field);
  }

  std::string_view text_;
  std::filesystem::path yaml_;
  RosThresholds given_;
  YAML::Node root_;
};

std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw MapError(file.string(), 0, 0, "cannot open the file");
  std::ostringstream buf;
  buf << in.rdbuf();
  return buf.str();
}

// What an image's header says, read before OpenCV decodes it: its size, so that a header
// naming a giant image is refused before anything is allocated for it, and a Netpbm image's
// maxval. OpenCV returns a PGM's samples as stored, whatever its header's maxval, while map_server
// (ImageMagick) scales them by it.
struct ImageHeader {
  long long width = 0;
  long long height = 0;
  int maxval = 0;  // Netpbm: the largest sample (1 for bitmaps); 0: by the samples' depth
};

// A Netpbm header (P1 to P6: magic, width, height, maxval, '#' comments between them), or a PNG's
// IHDR; none for anything else, or a header cut short.
std::optional<ImageHeader> read_image_header(std::string_view bytes) {
  static constexpr std::string_view kPng = "\x89PNG\r\n\x1a\n";
  if (bytes.substr(0, kPng.size()) == kPng) {
    // The signature, then the IHDR chunk: length (4 bytes), "IHDR", width and height (4 bytes
    // each, big-endian).
    if (bytes.size() < 24 || bytes.substr(12, 4) != "IHDR") return std::nullopt;
    const auto be32 = [&](std::size_t at) {
      long long v = 0;
      for (std::size_t k = 0; k < 4; ++k) v = v * 256 + static_cast<unsigned char>(bytes[at + k]);
      return v;
    };
    return ImageHeader{be32(16), be32(20), 0};
  }
  if (bytes.size() < 2 || bytes[0] != 'P' || bytes[1] < '1' || bytes[1] > '6') return std::nullopt;
  const char kind = bytes[1];
  const bool bitmap = kind == '1' || kind == '4';
  std::array<long long, 3> fields{};
  std::size_t at = 2;
  const auto next = [&]() -> int {
    return at < bytes.size() ? static_cast<unsigned char>(bytes[at++]) : EOF;
  };
  for (std::size_t k = 0; k < (bitmap ? 2u : 3u); ++k) {
    int ch = next();
    for (;;) {
      while (ch != EOF && std::isspace(ch)) ch = next();
      if (ch != '#') break;
      while (ch != EOF && ch != '\n' && ch != '\r') ch = next();
    }
    if (ch == EOF || !std::isdigit(ch)) return std::nullopt;
    long long& f = fields[k];
    while (ch != EOF && std::isdigit(ch)) {
      f = std::min(f * 10 + (ch - '0'), 1LL << 40);  // larger is refused anyway
      ch = next();
    }
  }
  const int maxval = bitmap                                ? 1
                     : fields[2] > 0 && fields[2] <= 65535 ? static_cast<int>(fields[2])
                                                           : 0;
  return ImageHeader{fields[0], fields[1], maxval};
}

// One pixel as nav2_map_server's loadMapFromFile turns it into an occupancy value. `sum` is the
// sum of the colour samples (a grey sample counts for each of red, green and blue, as ImageMagick
// reports a grey pixel), `alpha` the opacity sample or -1 without an alpha channel.
std::int8_t occupancy_of(const RosMapInfo& info, long sum, long alpha, long max) {
  long n = 3;
  if (info.mode == RosMapMode::Raw) {
    // The average brightness on the 0..255 scale, as is: 0..100 are occupancies, above is
    // unknown. negate is not applied, as in map_server.
    const long v = std::lround(static_cast<double>(sum) * 255.0 / static_cast<double>(n * max));
    return v <= kRosOccupied ? static_cast<std::int8_t>(v) : kRosUnknown;
  }
  if (info.mode == RosMapMode::Trinary && alpha >= 0) {
    sum += alpha;  // map_server averages the opacity in with the colours in trinary mode
    ++n;
  }
  // p = (255 - x) / 255 for the average x (x / 255 with negate), from the exact integers: one
  // rounding, so that a pixel lying exactly on a threshold compares as the documentation says.
  // (map_server's code computes 1.0 - x / 255, which can land one unit in the last place below a
  // threshold that the documented formula meets exactly; we follow the documented formula.)
  const long den = n * max;
  const double p = static_cast<double>(info.negate ? sum : den - sum) / static_cast<double>(den);
  if (info.mode == RosMapMode::Scale && alpha >= 0 && alpha != max) return kRosUnknown;
  if (info.occupied_thresh < p) return kRosOccupied;
  if (p < info.free_thresh) return kRosFree;
  if (info.mode == RosMapMode::Trinary) return kRosUnknown;
  // scale: the position between the thresholds, 0..100.
  const double v =
      std::rint((p - info.free_thresh) / (info.occupied_thresh - info.free_thresh) * 100.0);
  return static_cast<std::int8_t>(std::clamp(v, 0.0, 100.0));
}

}  // namespace

bool is_ros_map_yaml(std::string_view text) {
  // Every map file loaded passes here; most are ours, which never say "image".
  if (text.find("image") == std::string_view::npos) return false;
  try {
    const YAML::Node root = YAML::Load(std::string(text));
    return root.IsMap() && root["image"].IsDefined();
  } catch (const YAML::Exception&) {
    return false;  // not valid YAML: our own reader reports it with its place
  }
}

RosMapInfo parse_ros_map_info(std::string_view text, const std::filesystem::path& yaml,
                              const RosThresholds& thresholds) {
  return InfoReader(text, yaml, thresholds).read();
}

RosMapInfo read_ros_map_info(const std::filesystem::path& yaml) {
  return parse_ros_map_info(read_text(yaml), yaml);
}

RosOccupancy load_ros_occupancy(const std::filesystem::path& yaml,
                                const RosThresholds& thresholds) {
  const RosMapInfo info = parse_ros_map_info(read_text(yaml), yaml, thresholds);
  const auto image_error = [&](const std::string& what) {
    return MapError(yaml.string(), info.image_line, info.image_column,
                    "image " + quote(info.image.string()) + " " + what);
  };
  std::error_code ec;
  if (!std::filesystem::is_regular_file(info.image, ec)) {
    throw image_error(std::filesystem::exists(info.image, ec) ? "is not a file" : "does not exist");
  }
  std::ifstream in(info.image, std::ios::binary);
  if (!in) throw image_error("cannot be opened");
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return decode_ros_occupancy(info, bytes.str());
}

RosOccupancy decode_ros_occupancy(const RosMapInfo& info, std::string_view image,
                                  long long max_pixels) {
  const auto image_error = [&](const std::string& what) {
    return MapError(info.yaml.string(), info.image_line, info.image_column,
                    "image " + quote(info.image.string()) + " " + what);
  };
  // Only the formats whose size is read here first: OpenCV's other decoders would allocate
  // whatever their headers say.
  const auto header = read_image_header(image);
  if (!header) throw image_error("cannot be read (not a PGM or PNG image)");
  if (image.size() > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw image_error("is too large: more than 2 GB");
  // Each side first, so that the product cannot overflow.
  if (header->width > max_pixels || header->height > max_pixels ||
      header->width * header->height > max_pixels) {
    throw image_error("is too large: " + std::to_string(header->width) + " x " +
                      std::to_string(header->height) + " pixels, more than the " +
                      std::to_string(max_pixels) + " the importer reads");
  }
  RosOccupancy out;
  out.info = info;
  cv::Mat img;
  try {
    // imdecode takes a Mat of the bytes; it only reads them.
    const cv::Mat raw(1, static_cast<int>(image.size()), CV_8U,
                      const_cast<char*>(image.data()));  // NOLINT: not written
    img = cv::imdecode(raw, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    throw image_error(std::string("cannot be read: ") + e.what());
  }
  if (img.empty()) throw image_error("cannot be read (a broken PGM or PNG image)");
  if (img.depth() != CV_8U && img.depth() != CV_16U)
    throw image_error("has samples of an unsupported depth (8 or 16 bits are read)");
  const int channels = img.channels();
  if (channels < 1 || channels > 4)
    throw image_error("has " + std::to_string(channels) + " channels (1 to 4 are read)");
  out.width = img.cols;
  out.height = img.rows;
  const long max = header->maxval > 0 ? header->maxval : img.depth() == CV_16U ? 65535 : 255;
  out.data.resize(static_cast<std::size_t>(out.width) * static_cast<std::size_t>(out.height));
  // OpenCV orders colours B, G, R (the average does not care) and puts alpha last.
  const bool has_alpha = channels == 2 || channels == 4;
  const int colours = has_alpha ? channels - 1 : channels;
  for (int r = 0; r < img.rows; ++r) {
    for (int c = 0; c < img.cols; ++c) {
      std::array<long, 4> s{};
      for (int k = 0; k < channels; ++k) {
        const int at = c * channels + k;
        s[static_cast<std::size_t>(k)] =
            img.depth() == CV_8U ? img.ptr<std::uint8_t>(r)[at] : img.ptr<std::uint16_t>(r)[at];
      }
      long sum = 0;
      if (colours == 1)
        sum = 3 * s[0];
      else
        sum = s[0] + s[1] + s[2];
      const long alpha = has_alpha ? s[static_cast<std::size_t>(channels - 1)] : -1;
      out.data[static_cast<std::size_t>(r) * static_cast<std::size_t>(out.width) +
               static_cast<std::size_t>(c)] =
          occupancy_of(info, std::min(sum, 3 * max), alpha >= 0 ? std::min(alpha, max) : -1, max);
    }
  }
  return out;
}

namespace {

// The pixels of one class as an 8-bit mask (255 where they are), in image order.
cv::Mat class_mask(const RosOccupancy& occ, PixelClass which) {
  cv::Mat mask(occ.height, occ.width, CV_8U, cv::Scalar(0));
  for (int r = 0; r < occ.height; ++r) {
    auto* row = mask.ptr<std::uint8_t>(r);
    for (int c = 0; c < occ.width; ++c)
      if (classify(occ.at(r, c)) == which) row[c] = 255;
  }
  return mask;
}

std::int8_t& pixel(RosOccupancy& occ, int r, int c) {
  return occ.data[static_cast<std::size_t>(r) * static_cast<std::size_t>(occ.width) +
                  static_cast<std::size_t>(c)];
}

// Does every pixel 8-adjacent to blob `id` (and not in it) lie inside the image and free?
bool ringed_by_free(const RosOccupancy& occ, const cv::Mat& labels, int id, const cv::Rect& box) {
  for (int r = box.y - 1; r <= box.y + box.height; ++r) {
    for (int c = box.x - 1; c <= box.x + box.width; ++c) {
      const bool outside = r < 0 || c < 0 || r >= occ.height || c >= occ.width;
      if (!outside && labels.at<int>(r, c) == id) continue;
      bool next_to_blob = false;
      for (int dr = -1; dr <= 1 && !next_to_blob; ++dr)
        for (int dc = -1; dc <= 1 && !next_to_blob; ++dc) {
          const int rr = r + dr, cc = c + dc;
          next_to_blob = rr >= 0 && cc >= 0 && rr < occ.height && cc < occ.width &&
                         labels.at<int>(rr, cc) == id;
        }
      if (!next_to_blob) continue;
      if (outside || classify(occ.at(r, c)) != PixelClass::Free) return false;
    }
  }
  return true;
}

// Lone occupied blobs no wider than `side` pixels, ringed by free space, become free.
void clear_speckle(RosOccupancy& occ, int side, RosCleanupReport& report) {
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(class_mask(occ, PixelClass::Occupied), labels,
                                                 stats, centroids, 8, CV_32S);
  for (int id = 1; id < n; ++id) {
    const cv::Rect box(stats.at<int>(id, cv::CC_STAT_LEFT), stats.at<int>(id, cv::CC_STAT_TOP),
                       stats.at<int>(id, cv::CC_STAT_WIDTH), stats.at<int>(id, cv::CC_STAT_HEIGHT));
    if (box.width > side || box.height > side || !ringed_by_free(occ, labels, id, box)) continue;
    ++report.speckles;
    for (int r = box.y; r < box.y + box.height; ++r)
      for (int c = box.x; c < box.x + box.width; ++c)
        if (labels.at<int>(r, c) == id) pixel(occ, r, c) = kRosFree, ++report.speckle_pixels;
  }
}

// Free pixels that no `side` x `side` square of free pixels covers become unknown: the
// morphological opening of the free space (OpenCV's erode, then dilate).
void clear_streaks(RosOccupancy& occ, int side, RosCleanupReport& report) {
  const cv::Mat free = class_mask(occ, PixelClass::Free);
  cv::Mat opened;
  // Outside the image counts as not free, so that a streak running off the edge goes too.
  cv::morphologyEx(free, opened, cv::MORPH_OPEN,
                   cv::getStructuringElement(cv::MORPH_RECT, cv::Size(side, side)),
                   cv::Point(-1, -1), 1, cv::BORDER_CONSTANT, cv::Scalar(0));
  for (int r = 0; r < occ.height; ++r) {
    const auto* was = free.ptr<std::uint8_t>(r);
    const auto* kept = opened.ptr<std::uint8_t>(r);
    for (int c = 0; c < occ.width; ++c)
      if (was[c] && !kept[c]) pixel(occ, r, c) = kRosUnknown, ++report.streak_pixels;
  }
}

}  // namespace

RosCleanupReport clean_ros_occupancy(RosOccupancy& occ, const RosCleanup& c) {
  RosCleanupReport report;
  if (occ.width <= 0 || occ.height <= 0) return report;
  const double res = occ.info.resolution;
  // Whole pixels, at most the image's larger side (a width that is not a number clears nothing).
  const double most = std::max(occ.width, occ.height);
  const auto pixels = [&](double m) {
    const double p = std::floor(m / res + 1e-9);
    return std::isfinite(p) && p > 0 ? static_cast<int>(std::min(p, most)) : 0;
  };
  const int speckle = pixels(c.speckle_m);
  // An odd side, rounded up: OpenCV's opening uses one anchor for the erosion and the dilation,
  // so an even square would shift what it keeps by a pixel.
  const int streak = pixels(c.streak_m) | 1;
  if (speckle >= 1) clear_speckle(occ, speckle, report);
  if (streak >= 2) clear_streaks(occ, streak, report);
  return report;
}

std::string ros_map_default_name(const std::filesystem::path& yaml) {
  std::string name;
  for (char ch : yaml.stem().string()) {
    const char lower = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    const bool ok = (lower >= 'a' && lower <= 'z') || (lower >= '0' && lower <= '9');
    name += ok ? lower : '-';
  }
  while (!name.empty() && name.front() == '-') name.erase(name.begin());
  return name.empty() ? "imported" : name;
}

namespace {

// Game cells over the image. Columns count from the origin's left edge and rows from its bottom
// edge, so that a cell's place in metres is a whole number of cells from the origin; `rows` and
// `cols` cover the whole image, the last ones reaching past its edges.
struct CellRaster {
  int rows = 0;
  int cols = 0;
  std::vector<char> free;  // row-major, row 0 the top (far from the origin)
};

// A pixel's game cell along one axis: the cell its centre falls in.
int cell_of_pixel(int pixel, double res, double cell) {
  return static_cast<int>(std::floor((pixel + 0.5) * res / cell));
}

// The down-sampling rule (docs/maps.md): a game cell is free when no occupied pixel lies in it
// and at least half of its pixels are free. Pixels past the image's edge count as unknown.
// Any occupied pixel blocks, because SLAM maps draw walls one or two pixels thin: a majority
// rule would open them, and sight and paths would pass through walls. Unknown pixels block only
// as a majority, so that the specks of unknown that SLAM leaves along free space do not close it,
// while a cell mostly outside what the robot saw stays out of the game.
CellRaster down_sample(const RosOccupancy& occ, double cell) {
  const double res = occ.info.resolution;
  CellRaster g;
  g.cols = static_cast<int>(std::ceil(occ.width * res / cell - 1e-9));
  g.rows = static_cast<int>(std::ceil(occ.height * res / cell - 1e-9));
  g.cols = std::max(g.cols, cell_of_pixel(occ.width - 1, res, cell) + 1);
  g.rows = std::max(g.rows, cell_of_pixel(occ.height - 1, res, cell) + 1);
  // How many pixel centres of the endless pixel lattice fall in each column (row) of cells: the
  // cell's full area in pixels, inside the image or not.
  const auto lattice = [&](int cells) {
    std::vector<long> n(static_cast<std::size_t>(cells), 0);
    for (int p = 0;; ++p) {
      const int k = cell_of_pixel(p, res, cell);
      if (k >= cells) break;
      ++n[static_cast<std::size_t>(k)];
    }
    return n;
  };
  const auto per_col = lattice(g.cols), per_row = lattice(g.rows);
  const std::size_t n = static_cast<std::size_t>(g.rows) * static_cast<std::size_t>(g.cols);
  std::vector<long> free(n, 0), occupied(n, 0);
  for (int r = 0; r < occ.height; ++r) {
    const int from_bottom = cell_of_pixel(occ.height - 1 - r, res, cell);
    const int gr = g.rows - 1 - from_bottom;
    for (int c = 0; c < occ.width; ++c) {
      const std::size_t k = static_cast<std::size_t>(gr) * static_cast<std::size_t>(g.cols) +
                            static_cast<std::size_t>(cell_of_pixel(c, res, cell));
      switch (classify(occ.at(r, c))) {
        case PixelClass::Free:
          ++free[k];
          break;
        case PixelClass::Occupied:
          ++occupied[k];
          break;
        case PixelClass::Unknown:
          break;
      }
    }
  }
  g.free.assign(n, 0);
  for (int r = 0; r < g.rows; ++r) {
    for (int c = 0; c < g.cols; ++c) {
      const std::size_t k = static_cast<std::size_t>(r) * static_cast<std::size_t>(g.cols) +
                            static_cast<std::size_t>(c);
      const long area =
          per_row[static_cast<std::size_t>(g.rows - 1 - r)] * per_col[static_cast<std::size_t>(c)];
      g.free[k] = occupied[k] == 0 && 2 * free[k] >= area ? 1 : 0;
    }
  }
  return g;
}

Grid raster_grid(const CellRaster& g) {
  std::vector<CellKind> kinds;
  for (char f : g.free) kinds.push_back(f ? CellKind::Floor : CellKind::Wall);
  return Grid(g.rows, g.cols, std::move(kinds), std::vector<int>(g.free.size(), -1), {},
              Connectivity::Eight);
}

// Connected free regions under the game's moves (8 neighbours, no cut corners): a label per cell,
// -1 for blocked cells, and each region's size.
std::vector<int> label_regions(const Grid& grid, std::vector<int>& sizes) {
  std::vector<int> label(static_cast<std::size_t>(grid.size()), -1);
  for (int i = 0; i < grid.size(); ++i) {
    if (grid.blocked(grid.cell(i)) || label[static_cast<std::size_t>(i)] >= 0) continue;
    const int id = static_cast<int>(sizes.size());
    sizes.push_back(0);
    std::vector<Cell> stack{grid.cell(i)};
    label[static_cast<std::size_t>(i)] = id;
    while (!stack.empty()) {
      const Cell c = stack.back();
      stack.pop_back();
      ++sizes.back();
      for (Action a : kAllActions) {
        if (!is_move(a) || !grid.is_legal(c, a)) continue;
        const Cell to = Grid::apply({c, Heading::E}, a).cell;
        auto& l = label[static_cast<std::size_t>(grid.index(to))];
        if (l < 0) {
          l = id;
          stack.push_back(to);
        }
      }
    }
  }
  return label;
}

// The outside (RosImportOptions::keep_outside): the regions that run along at least a quarter of
// the raster's edge (one side of a square image). The free space around a building surrounds it, so
// it lines most of the edge (a track or a floor plan drawn on free ground: all of it); a floor
// that the image cuts off, or whose outer wall has its doorways on the image's last row, touches
// the edge only there (Willow Garage's SLAM map: 1% of the edge's pixels; nav2's warehouse: 10%).
std::vector<char> outside_regions(const Grid& grid, const std::vector<int>& label, int regions) {
  std::vector<int> on_edge(static_cast<std::size_t>(regions), 0);
  int edge_cells = 0;
  for (int i = 0; i < grid.size(); ++i) {
    const Cell c = grid.cell(i);
    if (!(c.row == 0 || c.col == 0 || c.row == grid.rows() - 1 || c.col == grid.cols() - 1))
      continue;
    ++edge_cells;
    if (const int l = label[static_cast<std::size_t>(i)]; l >= 0)
      ++on_edge[static_cast<std::size_t>(l)];
  }
  std::vector<char> outside(static_cast<std::size_t>(regions), 0);
  for (std::size_t k = 0; k < outside.size(); ++k) outside[k] = 4 * on_edge[k] >= edge_cells;
  return outside;
}

// The region kept without a point: the largest (the first in row-major order among equals) of
// those inside the building, or of all when every region is outside or the outside is kept.
int largest_region(const std::vector<int>& sizes, const std::vector<char>& edge, bool outside) {
  int best = -1;
  for (int pass = 0; pass < 2 && best < 0; ++pass) {
    for (std::size_t k = 0; k < sizes.size(); ++k) {
      if (pass == 0 && !outside && edge[k]) continue;
      if (best < 0 || sizes[k] > sizes[static_cast<std::size_t>(best)]) best = static_cast<int>(k);
    }
  }
  return best;
}

// Makes every pixel whose centre lies outside `crop` (map frame) unknown, as if the robot had
// never seen it. Throws MapError when no pixel is left inside.
void crop_occupancy(RosOccupancy& occ, const RosCrop& crop, const std::string& file) {
  const RosMapInfo& info = occ.info;
  const double c = std::cos(info.origin_yaw), s = std::sin(info.origin_yaw);
  long inside = 0;
  for (int r = 0; r < occ.height; ++r) {
    for (int col = 0; col < occ.width; ++col) {
      // The pixel's centre in the origin's axes, then in the map frame.
      const double u = (col + 0.5) * info.resolution, v = (occ.height - r - 0.5) * info.resolution;
      const double x = info.origin_x + c * u - s * v, y = info.origin_y + s * u + c * v;
      const bool in = x >= crop.x0 && x <= crop.x1 && y >= crop.y0 && y <= crop.y1;
      inside += in ? 1 : 0;
      if (!in)
        occ.data[static_cast<std::size_t>(r) * static_cast<std::size_t>(occ.width) +
                 static_cast<std::size_t>(col)] = kRosUnknown;
    }
  }
  if (inside == 0) {
    throw MapError(file, 0, 0,
                   "the crop (" + number_text(crop.x0) + ", " + number_text(crop.y0) + ") to (" +
                       number_text(crop.x1) + ", " + number_text(crop.y1) +
                       ") holds no pixel of the map");
  }
}

// The step limit an imported map gets (docs/maps.md, "A step limit that fits"): four times the
// steps from the seeker's start to the farthest playable cell, rounded up to ten, and never below
// the paper's 100. On the paper's four maps that distance is 17 to 30 steps, so its 100 steps let
// the seeker cross the map 3.3 to 5.9 times; a building gets about the middle of that.
constexpr int kCrossingsPerGame = 4;

int fitting_step_limit(const World& world, Cell seeker_centre) {
  int farthest = 0;
  const DistanceRow from_seeker = world.distances().from(world.node_of(seeker_centre));
  for (int n = 0; n < world.node_count(); ++n)
    farthest = std::max(farthest, static_cast<int>(from_seeker[n]));
  const int limit = (kCrossingsPerGame * farthest + 9) / 10 * 10;
  return std::clamp(limit, 100, kMaxStepLimit);
}

// A point of the map frame in the origin's axes (the image's, rotated by yaw).
std::pair<double, double> to_image_axes(const RosMapInfo& info, double x, double y) {
  const double dx = x - info.origin_x, dy = y - info.origin_y;
  const double c = std::cos(info.origin_yaw), s = std::sin(info.origin_yaw);
  return {c * dx + s * dy, -s * dx + c * dy};
}

// Eight compass words for the parts of the grid and "centre", for spot names.
std::string compass(Cell c, int rows, int cols) {
  const int band_r = c.row * 3 / rows, band_c = c.col * 3 / cols;
  const std::string ns = band_r == 0 ? "north" : band_r == 2 ? "south" : "";
  const std::string we = band_c == 0 ? "west" : band_c == 2 ? "east" : "";
  if (ns.empty() && we.empty()) return "centre";
  if (ns.empty()) return we;
  if (we.empty()) return ns;
  return ns + "-" + we;
}

}  // namespace

RosImport import_ros_map(const std::filesystem::path& yaml, const RosImportOptions& options) {
  return import_ros_occupancy(load_ros_occupancy(yaml), options);
}

RosImport import_ros_occupancy(RosOccupancy occupancy, const RosImportOptions& options) {
  const std::filesystem::path yaml = occupancy.info.yaml;
  const std::string file = yaml.string();
  // Everything but the map, which is parsed from the finished text at the end.
  struct Draft {
    RosOccupancy occupancy;
    std::string yaml;
    int region_cells = 0, other_regions = 0, dropped_cells = 0, pixels_per_cell_side = 0;
    int outside_regions = 0;
    bool kept_outside = false;
    std::vector<int> spot_scores;
    RosCleanupReport cleaned;
  } out;
  out.occupancy = std::move(occupancy);
  if (options.crop) {
    const RosCrop& k = *options.crop;
    if (!(k.x0 < k.x1 && k.y0 < k.y1) || !std::isfinite(k.x0 + k.y0 + k.x1 + k.y1)) {
      throw MapError(file, 0, 0,
                     "the crop must be X0,Y0,X1,Y1 in metres of the map frame with X0 < X1 and "
                     "Y0 < Y1");
    }
    crop_occupancy(out.occupancy, k, file);
  }
  const RosOccupancy& occ = out.occupancy;
  const RosMapInfo& info = occ.info;
  const std::string name = options.name.empty() ? ros_map_default_name(yaml) : options.name;
  if (!(options.cell_m >= info.resolution)) {
    throw MapError(file, 0, 0,
                   "the game cell (" + number_text(options.cell_m) +
                       " m) must be at least the map's resolution (" +
                       number_text(info.resolution) + " m)");
  }
  // Each game cell's side counts the pixels its centre lattice holds, one by one: a cell of
  // millions of pixels a side (a resolution of 1e-12 m, say) would count for ever, and past the
  // range of an int.
  if (!(options.cell_m <= info.resolution * kRosMaxPixelsPerCellSide)) {
    throw MapError(file, 0, 0,
                   "the game cell (" + number_text(options.cell_m) + " m) is more than " +
                       std::to_string(kRosMaxPixelsPerCellSide) +
                       " pixels of the map's resolution (" + number_text(info.resolution) +
                       " m) a side");
  }
  if (options.spot_count < 1 || options.spot_count > 26)
    throw MapError(file, 0, 0, "the number of hiding spots must be 1 to 26");
  const double cell = options.cell_m;
  if (options.clean) out.cleaned = clean_ros_occupancy(out.occupancy, *options.clean);
  const CellRaster raster = down_sample(occ, cell);
  const Grid full = raster_grid(raster);
  out.pixels_per_cell_side = static_cast<int>(std::lround(cell / info.resolution));

  std::vector<int> sizes;
  const std::vector<int> label = label_regions(full, sizes);
  const std::string rule = "(a " + number_text(cell) +
                           " m cell is free when it holds no occupied pixel and at least half "
                           "its pixels are free)";
  if (sizes.empty()) {
    throw MapError(file, 0, 0,
                   "no playable area: none of the " + std::to_string(full.size()) +
                       " game cells is free " + rule);
  }
  const std::vector<char> edge = outside_regions(full, label, static_cast<int>(sizes.size()));
  int keep = 0;
  if (options.keep_around) {
    const auto [x, y] = *options.keep_around;
    const auto [u, v] = to_image_axes(info, x, y);
    // In cells before any conversion to int: a point far away (or not a number) is outside.
    const double col = std::floor(u / cell), from_bottom = std::floor(v / cell);
    const std::string point = "the point (" + number_text(x) + ", " + number_text(y) + ")";
    if (!(col >= 0 && col < raster.cols && from_bottom >= 0 && from_bottom < raster.rows))
      throw MapError(file, 0, 0, point + " is outside the map");
    const Cell at{raster.rows - 1 - static_cast<int>(from_bottom), static_cast<int>(col)};
    if (full.blocked(at)) {
      throw MapError(
          file, 0, 0,
          point + " is in a blocked game cell " + rule + "; choose a point in free space");
    }
    keep = label[static_cast<std::size_t>(full.index(at))];
  } else {
    keep = largest_region(sizes, edge, options.keep_outside);
  }
  out.outside_regions = static_cast<int>(std::count(edge.begin(), edge.end(), 1));
  out.kept_outside = edge[static_cast<std::size_t>(keep)] != 0;
  out.region_cells = sizes[static_cast<std::size_t>(keep)];
  out.other_regions = static_cast<int>(sizes.size()) - 1;
  out.dropped_cells = 0;
  for (std::size_t k = 0; k < sizes.size(); ++k) {
    if (static_cast<int>(k) != keep) out.dropped_cells += sizes[k];
  }

  if (out.region_cells > kMaxPlayableCells) {
    // The count goes with the square of the cell's side: a side this much larger fits, rounded
    // up to 5 cm and with 5% to spare for the cells that the coarser grid keeps whole.
    const double fits =
        std::ceil(cell * std::sqrt(1.05 * out.region_cells / kMaxPlayableCells) * 20.0) / 20.0;
    throw MapError(
        file, 0, 0,
        "the playable region has " + std::to_string(out.region_cells) + " game cells of " +
            number_text(cell) + " m, more than the " + std::to_string(kMaxPlayableCells) +
            " a map may have (the exact-state search numbers a cell's poses in 23 bits); "
            "try cells of " +
            number_text(fits) + " m (cdp-sim import-ros --cell " + number_text(fits) +
            "), or keep a part of the map (--keep-around X,Y)");
  }

  // Crop to the region, with one cell of wall around it.
  int r0 = full.rows(), r1 = -1, c0 = full.cols(), c1 = -1;
  for (int i = 0; i < full.size(); ++i) {
    if (label[static_cast<std::size_t>(i)] != keep) continue;
    const Cell c = full.cell(i);
    r0 = std::min(r0, c.row);
    r1 = std::max(r1, c.row);
    c0 = std::min(c0, c.col);
    c1 = std::max(c1, c.col);
  }
  const int rows = r1 - r0 + 3, cols = c1 - c0 + 3;
  std::vector<std::string> grid(static_cast<std::size_t>(rows),
                                std::string(static_cast<std::size_t>(cols), '#'));
  for (int r = r0; r <= r1; ++r) {
    for (int c = c0; c <= c1; ++c) {
      if (label[static_cast<std::size_t>(full.index({r, c}))] == keep) {
        grid[static_cast<std::size_t>(r - r0 + 1)][static_cast<std::size_t>(c - c0 + 1)] = '.';
      }
    }
  }

  // The spawn areas and hiding spots, chosen on the cropped region's World.
  std::vector<CellKind> kinds;
  for (const auto& row : grid) {
    for (char ch : row) kinds.push_back(ch == '.' ? CellKind::Floor : CellKind::Wall);
  }
  Cell first{};
  for (int i = 0; i < rows * cols; ++i) {
    if (kinds[static_cast<std::size_t>(i)] == CellKind::Floor) {
      first = {i / cols, i % cols};
      break;
    }
  }
  Map probe{.name = name,
            .description = "",
            .source = file,
            .cell_size_m = cell,
            .grid = Grid(rows, cols, std::move(kinds),
                         std::vector<int>(static_cast<std::size_t>(rows * cols), -1), {},
                         Connectivity::Eight),
            .field_of_view = options.field_of_view,
            .hiding_spots = {HidingSpot{"probe", first, ""}},
            .hider_spawn = {},
            .seeker_spawn = {},
            .object_symbols = {},
            .step_limit = std::nullopt};
  const World world(std::move(probe));
  SpawnAreas spawns;
  try {
    spawns = choose_spawn_areas(world);
  } catch (const std::invalid_argument& e) {
    throw MapError(file, 0, 0, std::string("no playable area big enough for a game: ") + e.what());
  }
  const int step_limit = fitting_step_limit(world, spawns.seeker_centre);
  for (const Cell& c : spawns.hider)
    grid[static_cast<std::size_t>(c.row)][static_cast<std::size_t>(c.col)] = 'h';
  for (const Cell& c : spawns.seeker)
    grid[static_cast<std::size_t>(c.row)][static_cast<std::size_t>(c.col)] = 's';
  // Spots keep off the start centres by a quarter of the way between the two, and at least one
  // step more than the start areas reach: a spot a few steps from the hider's start is a strategy
  // over before it begins (no decision on the way to tell it from the others), and one by the
  // seeker's start is found at once.
  const int apart = world.distance(spawns.hider_centre, spawns.seeker_centre);
  const int keep_off = options.spot_keep_off.value_or(std::max(kSpawnRadius + 1, apart / 4));
  // A spot has room for a person: a square of free cells options.spot_clearance_m wide.
  if (!(options.spot_clearance_m >= 0 && options.spot_clearance_m <= 10)) {
    throw MapError(file, 0, 0,
                   "the spots' clearance (" + number_text(options.spot_clearance_m) +
                       " m) must be from 0 to 10 m");
  }
  const int clearance =
      std::max(1, static_cast<int>(std::ceil(options.spot_clearance_m / cell - 1e-9)));
  const auto spots = choose_hiding_spots(
      world, options.spot_count, {spawns.hider_centre, spawns.seeker_centre}, keep_off, clearance);
  if (static_cast<int>(spots.size()) < options.spot_count) {
    throw MapError(file, 0, 0,
                   "the playable region (" + std::to_string(world.node_count()) +
                       " cells) has room for only " + std::to_string(spots.size()) +
                       " hiding spots more than " + std::to_string(keep_off) +
                       " steps from both start centres" +
                       (clearance > 1 ? " and in a free square of " + std::to_string(clearance) +
                                            " x " + std::to_string(clearance) + " cells"
                                      : std::string()) +
                       ", not " + std::to_string(options.spot_count) +
                       "; ask for fewer (--spots), keep them nearer the starts (--spot-keep-off)" +
                       (clearance > 1 ? ", with less room (--spot-clearance)" : std::string()) +
                       " or use smaller cells");
  }

  // The file. Positions in metres let a researcher find a cell on the original map.
  const double x0 = info.origin_x + (c0 - 1 + 0.5) * cell;
  const double y0 = info.origin_y + (raster.rows - (r0 - 1) - 0.5) * cell;
  const bool rotated = info.origin_yaw != 0;
  std::ostringstream y;
  y << "# Imported with cdp-sim import-ros from the ROS map_server map " << yaml.filename().string()
    << ":\n"
    << "#   image " << info.image.filename().string() << ", " << occ.width << " x " << occ.height
    << " pixels of " << number_text(info.resolution) << " m, mode " << ros_map_mode_name(info.mode)
    << ", negate " << (info.negate ? 1 : 0) << ", occupied_thresh "
    << number_text(info.occupied_thresh) << (info.occupied_thresh_given ? " (given)" : "")
    << ", free_thresh " << number_text(info.free_thresh)
    << (info.free_thresh_given ? " (given)" : "") << ", origin [" << number_text(info.origin_x)
    << ", " << number_text(info.origin_y) << ", " << number_text(info.origin_yaw) << "]\n"
    << "#   cells of " << number_text(cell) << " m; kept " << out.region_cells
    << " free cells, dropped " << out.other_regions << " other free region"
    << (out.other_regions == 1 ? "" : "s") << " (" << out.dropped_cells << " cells); "
    << out.outside_regions << " of all the regions line a quarter of the image's edge (the outside)"
    << (out.kept_outside ? ", the one kept among them" : "") << "\n"
    << "name: " << name << "\n"
    << "description: >\n"
    << "  Imported from the ROS map_server map " << yaml.filename().string() << " (" << occ.width
    << " x " << occ.height << " pixels of " << number_text(info.resolution) << " m) with "
    << number_text(cell) << " m cells.\n  Cell [row, col] has its centre at x = " << metres_text(x0)
    << " + " << number_text(cell) << " col, y = " << metres_text(y0) << " - " << number_text(cell)
    << " row "
    << (rotated ? "along the axes of the map's origin (rotated by its yaw)" : "in the map frame")
    << ".\n"
    << "  The map has no labels: every blocked cell is wall, the start areas are far apart and "
       "the\n"
    << "  hiding spots were chosen where few cells see them. Move them or add objects by hand.\n"
    << "cell_size: " << number_text(cell) << "\n"
    << "# " << kCrossingsPerGame
    << " times the steps from the seeker's start to the farthest cell, at least the paper's 100\n"
    << "step_limit: " << step_limit << "\n"
    << "connectivity: 8\n"
    << "field_of_view:\n"
    << "  angle: " << number_text(options.field_of_view.angle_degrees) << "\n"
    << "  range: " << number_text(options.field_of_view.range_cells) << "\n"
    << "legend:\n"
    << "  \".\": floor\n"
    << "  \"#\": wall\n"
    << "  \"h\": {spawn: hider}\n"
    << "  \"s\": {spawn: seeker}\n"
    << "grid: |\n";
  for (const auto& row : grid) y << "  " << row << "\n";
  y << "# Chosen by occlusion (the visibility score: how many playable cells see the spot within "
       "the\n"
    << "# view range) and spread apart; each name says where on the grid the spot is.\n"
    << "hiding_spots:\n";
  std::vector<std::string> names;
  for (const ChosenSpot& s : spots) {
    const std::string base = compass(s.cell, rows, cols);
    std::string spot_name = base;
    for (int k = 2; std::find(names.begin(), names.end(), spot_name) != names.end(); ++k) {
      spot_name = base + "-" + std::to_string(k);
    }
    names.push_back(spot_name);
    y << "  - name: " << spot_name << "\n"
      << "    cell: [" << s.cell.row << ", " << s.cell.col << "]  # seen from " << s.score
      << " cells\n";
    out.spot_scores.push_back(s.score);
  }
  out.yaml = y.str();
  Map map = parse_map(out.yaml, file);
  return RosImport{.occupancy = std::move(out.occupancy),
                   .map = std::move(map),
                   .yaml = std::move(out.yaml),
                   .region_cells = out.region_cells,
                   .other_regions = out.other_regions,
                   .dropped_cells = out.dropped_cells,
                   .outside_regions = out.outside_regions,
                   .kept_outside = out.kept_outside,
                   .pixels_per_cell_side = out.pixels_per_cell_side,
                   .spot_scores = std::move(out.spot_scores),
                   .cleaned = out.cleaned};
}

}  // namespace cdp
