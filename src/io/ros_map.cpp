#include "arplace/io/ros_map.hpp"

#include "arplace/base/error.hpp"
#include "arplace/base/text.hpp"
#include "arplace/io/atomic_file.hpp"
#include "arplace/io/strict_yaml.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <string>

namespace arplace::io {
namespace {

using yaml::MapView;
using yaml::Reader;

// map_server's negate: an integer (non-zero is true, as ROS 1 reads it) or a YAML boolean (as
// Nav2 also accepts).
bool parseNegate(const Reader& r, const YAML::Node& n) {
  if (n.IsScalar()) {
    const std::string s = lowercase(n.Scalar());
    if (s == "true" || s == "false") return r.boolean(n, "negate");
  }
  constexpr std::int64_t kBig = std::int64_t{1} << 53;
  try {
    return r.integer(n, "negate", -kBig, kBig) != 0;
  } catch (const InvalidInput&) {
    r.fail("negate", "expected 0, 1, true or false, got " + yaml::describe(n), n);
  }
}

double parseThreshold(const Reader& r, const YAML::Node& n, const std::string& field) {
  const double v = r.number(n, field);
  if (!(v >= 0.0 && v <= 1.0)) r.fail(field, "must be in [0, 1], got " + yaml::describe(n), n);
  return v;
}

RosMapMode parseMode(const Reader& r, const YAML::Node& n) {
  const std::string s = lowercase(r.string(n, "mode"));
  if (s == "trinary") return RosMapMode::Trinary;
  if (s == "scale") return RosMapMode::Scale;
  if (s == "raw") return RosMapMode::Raw;
  r.fail("mode", "expected trinary, scale or raw, got " + yaml::describe(n), n);
}

// The header tokens of a PGM: whitespace-separated, '#' starting a comment to the end of the line.
class PgmReader {
 public:
  PgmReader(std::string_view bytes, std::string_view source) : bytes_(bytes), source_(source) {}

  [[noreturn]] void fail(const std::string& problem) const { throw InvalidInput(source_, "", problem); }

  void skipSpaceAndComments() {
    while (pos_ < bytes_.size()) {
      const char c = bytes_[pos_];
      if (c == '#') {
        while (pos_ < bytes_.size() && bytes_[pos_] != '\n' && bytes_[pos_] != '\r') ++pos_;
      } else if (std::isspace(static_cast<unsigned char>(c))) {
        ++pos_;
      } else {
        return;
      }
    }
  }

  // A decimal number of the header or of a plain raster, at most `limit`.
  long number(const char* what, long limit) {
    skipSpaceAndComments();
    const std::size_t start = pos_;
    long v = 0;
    while (pos_ < bytes_.size() && std::isdigit(static_cast<unsigned char>(bytes_[pos_]))) {
      v = v * 10 + (bytes_[pos_] - '0');
      if (v > limit) fail(std::string(what) + " above " + std::to_string(limit));
      ++pos_;
    }
    if (pos_ == start)
      fail(pos_ >= bytes_.size() ? std::string("ends before its ") + what
                                 : std::string("expected a number for its ") + what);
    if (pos_ < bytes_.size() && !std::isspace(static_cast<unsigned char>(bytes_[pos_])) && bytes_[pos_] != '#')
      fail(std::string("expected a number for its ") + what);
    return v;
  }

  std::size_t& pos() { return pos_; }
  std::string_view bytes() const { return bytes_; }

 private:
  std::string_view bytes_;
  std::string_view source_;
  std::size_t pos_ = 0;
};

}  // namespace

RosMapYaml parseRosMapYaml(std::string_view text, std::string_view source, const std::filesystem::path& baseDir) {
  return yaml::parseDocument(text, source, "a map_server map: image, resolution, origin, ...",
                             [&](const Reader& r, const YAML::Node& root) {
    const MapView m(r, root, "",
                    {"image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh", "mode"});
    RosMapYaml out;
    const std::filesystem::path image = r.filePath(m.require("image"), "image");
    out.image = image.is_absolute() ? image : baseDir / image;
    out.resolution = r.positive(m.require("resolution"), "resolution");
    out.origin = r.pose(m.require("origin"), "origin");
    out.negate = parseNegate(r, m.require("negate"));
    out.occupiedThresh = parseThreshold(r, m.require("occupied_thresh"), "occupied_thresh");
    const YAML::Node free = m.require("free_thresh");
    out.freeThresh = parseThreshold(r, free, "free_thresh");
    if (!(out.freeThresh < out.occupiedThresh))
      r.fail("free_thresh", "must be below occupied_thresh " + yaml::formatNumber(out.occupiedThresh) + ", got " +
                                yaml::describe(free), free);
    if (auto v = m.get("mode")) out.mode = parseMode(r, *v);
    return out;
  });
}

GreyImage parsePgm(std::string_view bytes, std::string_view source) {
  PgmReader in(bytes, source);
  if (bytes.size() < 2 || bytes[0] != 'P' || (bytes[1] != '2' && bytes[1] != '5'))
    in.fail("not a PGM image (expected the magic number P2 or P5)");
  const bool plain = bytes[1] == '2';
  in.pos() = 2;
  GreyImage image;
  image.width = static_cast<int>(in.number("width", kMaxRosMapSide));
  image.height = static_cast<int>(in.number("height", kMaxRosMapSide));
  image.maxval = static_cast<int>(in.number("maxval", 65535));
  if (image.width < 1 || image.height < 1) in.fail("empty image (" + std::to_string(image.width) + " x " +
                                                   std::to_string(image.height) + " pixels)");
  if (image.maxval < 1) in.fail("maxval must be 1..65535, got 0");
  const std::int64_t count = std::int64_t{image.width} * image.height;
  if (count > kMaxRosMapCells)
    in.fail(std::to_string(image.width) + " x " + std::to_string(image.height) + " pixels, more than the limit of " +
            std::to_string(kMaxRosMapCells));
  const auto tooLarge = [&](long v, std::int64_t i) {
    in.fail("sample " + std::to_string(v) + " above maxval " + std::to_string(image.maxval) + " at pixel " +
            std::to_string(i % image.width) + ", row " + std::to_string(i / image.width));
  };
  if (plain) {
    image.samples.reserve(static_cast<std::size_t>(std::min<std::int64_t>(count, static_cast<std::int64_t>(bytes.size()))));
    for (std::int64_t i = 0; i < count; ++i) {
      const long v = in.number("samples", 65535);
      if (v > image.maxval) tooLarge(v, i);
      image.samples.push_back(static_cast<std::uint32_t>(v));
    }
    return image;
  }
  // Raw: exactly one whitespace byte after maxval, then the raster.
  std::size_t& pos = in.pos();
  if (pos >= bytes.size() || !std::isspace(static_cast<unsigned char>(bytes[pos])))
    in.fail("expected one whitespace byte after maxval");
  ++pos;
  const std::size_t bytesPerSample = image.maxval > 255 ? 2 : 1;
  const std::size_t need = static_cast<std::size_t>(count) * bytesPerSample;
  if (bytes.size() - pos < need)
    in.fail("truncated raster: " + std::to_string(bytes.size() - pos) + " bytes for " + std::to_string(count) +
            " pixels of " + std::to_string(bytesPerSample) + " byte(s)");
  image.samples.resize(static_cast<std::size_t>(count));
  const auto* raster = reinterpret_cast<const unsigned char*>(bytes.data() + pos);
  for (std::int64_t i = 0; i < count; ++i) {
    const std::size_t k = static_cast<std::size_t>(i) * bytesPerSample;
    const long v = bytesPerSample == 2 ? (long{raster[k]} << 8) | raster[k + 1] : long{raster[k]};
    if (v > image.maxval) tooLarge(v, i);
    image.samples[static_cast<std::size_t>(i)] = static_cast<std::uint32_t>(v);
  }
  return image;
}

OccupancyMap occupancyFromImage(const GreyImage& image, const RosMapYaml& yaml) {
  const std::size_t count = static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height);
  ARPLACE_REQUIRE(image.width > 0 && image.height > 0 && image.maxval > 0 &&
                      (image.channels == 1 || image.channels == 3) &&
                      image.samples.size() == count && (image.alpha.empty() || image.alpha.size() == count),
                  "image must hold width x height samples of 1 or 3 channels");
  OccupancyMap map;
  map.width = image.width;
  map.height = image.height;
  map.resolution = yaml.resolution;
  map.origin = yaml.origin;
  map.cells.resize(count);
  const bool hasAlpha = !image.alpha.empty();
  const double span = yaml.occupiedThresh - yaml.freeThresh;
  const double colourFull = static_cast<double>(image.channels) * image.maxval;
  for (int row = 0; row < image.height; ++row) {
    const std::size_t from = static_cast<std::size_t>(row) * static_cast<std::size_t>(image.width);
    const std::size_t to = static_cast<std::size_t>(image.height - 1 - row) * static_cast<std::size_t>(image.width);
    for (int col = 0; col < image.width; ++col) {
      const std::size_t i = from + static_cast<std::size_t>(col);
      const double sum = static_cast<double>(image.samples[i]);
      std::int8_t value = OccupancyMap::kUnknownCell;
      if (yaml.mode == RosMapMode::Raw) {
        const double grey = std::round(255.0 * sum / colourFull);
        if (grey <= 100.0) value = static_cast<std::int8_t>(grey);
      } else if (!(yaml.mode == RosMapMode::Scale && hasAlpha && image.alpha[i] < image.maxval)) {
        // trinary: the opacity is a fourth channel of the mean beside R, G and B (a grey pixel
        // counts as three equal channels)
        const double colour = sum / colourFull;
        const double shade = hasAlpha && yaml.mode == RosMapMode::Trinary
                                 ? (3.0 * colour + static_cast<double>(image.alpha[i]) / image.maxval) / 4.0
                                 : colour;
        const double occ = yaml.negate ? shade : 1.0 - shade;
        if (occ > yaml.occupiedThresh) {
          value = 100;
        } else if (occ < yaml.freeThresh) {
          value = 0;
        } else if (yaml.mode == RosMapMode::Scale) {
          value = static_cast<std::int8_t>(std::rint(100.0 * (occ - yaml.freeThresh) / span));
        }
      }
      map.cells[to + static_cast<std::size_t>(col)] = value;
    }
  }
  return map;
}

OccupancyMap loadRosMap(const std::filesystem::path& path) {
  const std::filesystem::path dir = path.parent_path().empty() ? std::filesystem::path(".") : path.parent_path();
  const RosMapYaml yaml = parseRosMapYaml(readFile(path), path.string(), dir);
  return occupancyFromImage(parseMapImage(readFile(yaml.image), yaml.image.string()), yaml);
}

GreyScale finiteRange(const Grid& grid, std::string what) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const float v : grid.data()) {
    if (!std::isfinite(v)) continue;
    lo = std::min(lo, static_cast<double>(v));
    hi = std::max(hi, static_cast<double>(v));
  }
  if (!(lo <= hi)) lo = 0.0, hi = 1.0;
  if (hi == lo) hi = lo + 1.0;
  return GreyScale{lo, hi, std::move(what)};
}

std::uint8_t greyLevel(double value, const GreyScale& scale) {
  if (std::isnan(value)) return 0;
  const double g = std::round(255.0 * (value - scale.lo) / (scale.hi - scale.lo));
  return static_cast<std::uint8_t>(std::clamp(std::isfinite(g) ? g : (g > 0.0 ? 255.0 : 0.0), 0.0, 255.0));
}

namespace {

// The image beside a map's YAML: the extension replaced by ".pgm".
std::filesystem::path imageBeside(const std::filesystem::path& yamlPath) {
  if (yamlPath == kStdoutPath)
    throw InvalidInput(yamlPath.string(), "", "a map is two files (YAML and PGM), it cannot go to standard output");
  std::filesystem::path image = yamlPath;
  image.replace_extension(".pgm");
  if (image == yamlPath)
    throw InvalidInput(yamlPath.string(), "", "the map's YAML cannot end in .pgm: its image would replace it");
  return image;
}

// An 8-bit raw PGM of width x height pixels, `grey(ix, iy)` for cell (ix, iy); row 0 of the image
// is the top row (iy = height - 1).
template <class F>
std::string rawPgm(int width, int height, const std::string& comment, F&& grey) {
  std::string pgm = "P5\n# CREATOR: arplace (" + comment + ")\n" + std::to_string(width) + " " +
                    std::to_string(height) + "\n255\n";
  const std::size_t header = pgm.size();
  pgm.resize(header + static_cast<std::size_t>(width) * static_cast<std::size_t>(height));
  for (int row = 0; row < height; ++row) {
    const int iy = height - 1 - row;
    for (int ix = 0; ix < width; ++ix)
      pgm[header + static_cast<std::size_t>(row) * static_cast<std::size_t>(width) + static_cast<std::size_t>(ix)] =
          static_cast<char>(grey(ix, iy));
  }
  return pgm;
}

// To the nanometre: the lattice's i * r (0.8500000000000001) reads as 0.85.
std::string nanometres(double v) { return yaml::formatNumber(std::round(v * 1e9) / 1e9 + 0.0); }

}  // namespace

void saveRosMap(const Grid& grid, const std::filesystem::path& yamlPath, const GreyScale& scale) {
  const std::filesystem::path image = imageBeside(yamlPath);
  ARPLACE_REQUIRE(grid.width() > 0 && grid.height() > 0, "a map needs at least one cell");
  ARPLACE_REQUIRE(std::isfinite(scale.lo) && std::isfinite(scale.hi) && scale.lo < scale.hi,
                  "grey scale must be finite with lo < hi");
  const GridGeometry& g = grid.geometry();
  const std::string pgm =
      rawPgm(g.width, g.height, scale.what, [&](int ix, int iy) { return greyLevel(grid.at(ix, iy), scale); });
  std::string yaml = "# ARPlace: " + scale.what + ", grey 0 (black) = " + yaml::formatNumber(scale.lo) +
                     " .. 255 (white) = " + yaml::formatNumber(scale.hi) +
                     " linearly; occupancy as loaded = rint(100 (1 - grey / 255))\n";
  yaml += "image: " + yaml::formatString(image.filename().string()) + "\n";
  yaml += "mode: scale\n";
  yaml += "resolution: " + yaml::formatNumber(g.resolution) + "\n";
  yaml += "origin: [" + nanometres(g.origin.x()) + ", " + nanometres(g.origin.y()) + ", 0]\n";
  yaml += "negate: 0\n";
  yaml += "occupied_thresh: 1\n";
  yaml += "free_thresh: 0\n";
  writeFileAtomically(image, pgm);
  writeFileAtomically(yamlPath, yaml);
}

void saveOccupancyMap(const OccupancyMap& map, const std::filesystem::path& yamlPath) {
  const std::filesystem::path image = imageBeside(yamlPath);
  try {
    validateOccupancyMap(map, yamlPath.string());
  } catch (const InvalidInput& e) {
    ARPLACE_REQUIRE(false, e.what());
  }
  const std::string pgm = rawPgm(map.width, map.height, "occupancy map", [&](int ix, int iy) {
    const int v = map.at(ix, iy);
    return static_cast<std::uint8_t>(v < 0 ? 205 : v <= 25 ? 254 : v >= 65 ? 0 : 205);
  });
  std::string yaml = "image: " + yaml::formatString(image.filename().string()) + "\n";
  yaml += "mode: trinary\n";
  yaml += "resolution: " + yaml::formatNumber(map.resolution) + "\n";
  yaml += "origin: [" + nanometres(map.origin.x) + ", " + nanometres(map.origin.y) + ", " +
          yaml::formatNumber(map.origin.yaw) + "]\n";
  yaml += "negate: 0\n";
  yaml += "occupied_thresh: 0.65\n";
  yaml += "free_thresh: 0.196\n";
  writeFileAtomically(image, pgm);
  writeFileAtomically(yamlPath, yaml);
}

}  // namespace arplace::io
