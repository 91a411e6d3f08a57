#pragma once
/// @file ros_map.hpp
/// ROS map_server maps (docs/maps.md, docs/design.md §10): the YAML file and its PGM or PNG
/// image, read by the rules ROS 1 map_server and Nav2's nav2_map_server share; and any grid of
/// ARPlace written as such a map (saveRosMap), for a map server, RViz or Foxglove.

#include "arplace/geometry/pose.hpp"
#include "arplace/grid/grid.hpp"
#include "arplace/grid/occupancy_map.hpp"

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace arplace::io {

/// How image values become occupancies (map_server's `mode`).
enum class RosMapMode {
  Trinary,  ///< occupied (100), free (0) or unknown (-1)
  Scale,    ///< between the thresholds a linear occupancy 0..100
  Raw,      ///< the grey value itself when it is 0..100, else unknown
};

/// The fields of a map_server YAML file.
struct RosMapYaml {
  std::filesystem::path image;  ///< the image file, resolved against the YAML's directory
  double resolution = 0.05;     ///< [m/cell], > 0
  Pose2 origin;                 ///< lower-left corner of the bottom-left pixel [m, rad]
  bool negate = false;          ///< white is occupied, black free
  double occupiedThresh = 0.65; ///< in [0, 1]
  double freeThresh = 0.196;    ///< in [0, 1), below occupiedThresh
  RosMapMode mode = RosMapMode::Trinary;
};

/// The most cells (width x height) and pixels per side a map may have: 10^8 cells (100 MB as
/// occupancies; a 500 m x 500 m building at 5 cm) and 65,536 pixels per side.
inline constexpr std::int64_t kMaxRosMapCells = 100'000'000;
inline constexpr int kMaxRosMapSide = 65536;

/// Parses the YAML of a map: `image` (relative paths against `baseDir`), `resolution`, `origin`
/// [x, y, yaw], `negate` (0/1 or true/false), `occupied_thresh`, `free_thresh`, optional `mode`
/// (trinary, scale or raw in any case; default trinary). Unknown and duplicate keys are errors.
/// @throws InvalidInput "source: field: problem" for a missing or malformed field, a resolution
///         <= 0, a threshold outside [0, 1] or free_thresh >= occupied_thresh
RosMapYaml parseRosMapYaml(std::string_view yaml, std::string_view source, const std::filesystem::path& baseDir);

/// The pixels of a map image as map_server sees them, row 0 at the top as stored. A pixel's grey
/// value is the mean of its colour channels: `samples` holds their sum (exact), so shade =
/// sample / (channels * maxval).
struct GreyImage {
  int width = 0;
  int height = 0;
  int maxval = 255;                    ///< of one channel, 1..65535
  int channels = 1;                    ///< colour channels summed into a sample: 1 (grey) or 3 (RGB)
  std::vector<std::uint32_t> samples;  ///< width * height sums, row-major from the top row
  std::vector<std::uint16_t> alpha;    ///< empty, or width * height opacities 0 .. maxval (opaque)
};

/// Reads a PGM image, plain (P2) or raw (P5), 8 or 16 bits per sample (16-bit raw samples are big
/// endian), `#` comments in the header, the size within kMaxRosMapCells and kMaxRosMapSide.
/// @throws InvalidInput naming `source` for another format, a malformed header, a sample above
///         maxval or a truncated raster
GreyImage parsePgm(std::string_view bytes, std::string_view source);

/// Reads a PNG image with libpng: grey, grey + alpha, RGB, RGBA or palette, 1 to 16 bits,
/// interlaced or not. Palettes are resolved to their colours, grey below 8 bits is scaled to
/// 0..255, a tRNS chunk becomes an alpha channel; 16-bit samples keep their 16 bits (maxval
/// 65535). No gamma or colour-space correction is applied (map_server applies none). The size is
/// checked against kMaxRosMapSide and kMaxRosMapCells before the raster is decoded.
/// @throws InvalidInput naming `source` for a file that is not a PNG, a corrupt or truncated one
///         (libpng's message) or one above the limits
GreyImage parsePng(std::string_view bytes, std::string_view source);

/// parsePgm or parsePng by the file's first bytes ("P2"/"P5", or the PNG signature), whatever
/// its name. @throws InvalidInput naming `source` for any other format
GreyImage parseMapImage(std::string_view bytes, std::string_view source);

/// map_server's classification of an image: shade = sample / (channels maxval), occ = 1 - shade
/// (negate: shade); trinary: occ > occupied_thresh occupied, occ < free_thresh free, else
/// unknown; scale: the same, and between the thresholds rint(100 (occ - free) / (occupied -
/// free)); raw: round(255 shade) when 0..100, else unknown (negate does not apply, as in Nav2).
/// Alpha, as ROS 1 and Nav2 agree for the pixels map savers write: in trinary mode the opacity is
/// averaged in as a fourth channel beside R, G and B (grey counts as three equal channels), in
/// scale mode a pixel that is not opaque is unknown, raw mode ignores it. Rows are flipped so that
/// row 0 of the map is the image's bottom row.
OccupancyMap occupancyFromImage(const GreyImage& image, const RosMapYaml& yaml);

/// Reads the map YAML at `path` and its image (PGM or PNG, parseMapImage).
/// @throws InvalidInput naming the YAML or the image file and the field or the problem
OccupancyMap loadRosMap(const std::filesystem::path& path);

/// How the values of a grid become the grey levels of a map image: `lo` black (0), `hi` white
/// (255), linear between; `what` names the values in the YAML's comment ("probability of
/// success", "utility [s]").
struct GreyScale {
  double lo = 0.0;
  double hi = 1.0;
  std::string what = "probability of success";
};

/// The scale of a grid's finite values, min to max (max = min + 1 when they are equal, 0 to 1
/// when there are none).
GreyScale finiteRange(const Grid& grid, std::string what);

/// The grey level of `value`: round(255 (value - lo) / (hi - lo)) clamped to 0..255; NaN and -inf
/// are 0, +inf 255.
std::uint8_t greyLevel(double value, const GreyScale& scale);

/// Writes `grid` as a map_server map: the YAML at `yamlPath` and beside it its image, the path
/// with the extension replaced by ".pgm" (`image:` holds its file name only). The image is an
/// 8-bit raw PGM, row 0 the grid's top row, grey = greyLevel(value); the YAML says `mode: scale`,
/// `negate: 0`, `occupied_thresh: 1`, `free_thresh: 0`, so that map_server and Nav2 load the grey g
/// as occupancy rint(100 (1 - g / 255)) (a probability of success p as 100 (1 - p) within 1; and
/// white, p = 1, as free), `origin` the grid's lower-left corner to the nanometre with yaw 0, `resolution` the
/// grid's; a comment line states `scale`. Keys in Nav2's order. Each file is written atomically
/// (io/atomic_file.hpp), the image first.
/// @throws InvalidInput naming the file that cannot be written, or `yamlPath` when it is `-` or
///         ends in ".pgm" (the image would replace it)
void saveRosMap(const Grid& grid, const std::filesystem::path& yamlPath, const GreyScale& scale = {});

/// Writes an occupancy map as map_saver does (trinary): `yamlPath` and its image beside it (the
/// extension replaced by ".pgm"), an 8-bit raw PGM with 254 for free cells (value <= 25), 0 for
/// occupied ones (>= 65), 205 for unknown and the values between; the YAML with `mode: trinary`,
/// the map's resolution and origin (yaw included), `negate: 0`, `occupied_thresh: 0.65`,
/// `free_thresh: 0.196`, under which every ROS loader reads the three greys back as they were
/// meant. Each file atomically, the image first.
/// @throws InvalidInput as saveRosMap; PreconditionError for a map validateOccupancyMap refuses
void saveOccupancyMap(const OccupancyMap& map, const std::filesystem::path& yamlPath);

}  // namespace arplace::io
