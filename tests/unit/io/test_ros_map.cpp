// ROS map_server maps (io/ros_map.hpp, docs/maps.md): the YAML fields and their errors, PGM images
// plain and raw, 8 and 16 bits, PNG images of every colour type (written by tests/support's own
// encoder, not libpng), and map_server's classification of grey values, alpha and row order.
#include "arplace/io/ros_map.hpp"

#include "arplace/base/error.hpp"
#include "arplace/io/atomic_file.hpp"
#include "support/errors.hpp"
#include "support/png_bytes.hpp"
#include "support/run_cli.hpp"
#include "support/text.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <string>

namespace arplace::io {
namespace ros_map_test {  // named: the unity build puts several test files in one unit

namespace fs = std::filesystem;
using arplace::test::messageOf;
using arplace::test::replacedOnce;

const std::string kYaml =
    "image: office.pgm\n"
    "resolution: 0.05\n"
    "origin: [-10.0, -5.5, 0.0]\n"
    "negate: 0\n"
    "occupied_thresh: 0.65\n"
    "free_thresh: 0.196\n";

std::string yamlError(const std::string& text) {
  return messageOf([&] { parseRosMapYaml(text, "m.yaml", "/maps"); });
}

// A raw 8-bit PGM of the given rows (top row first).
std::string pgm8(int width, const std::vector<int>& samples) {
  std::string out = "P5\n" + std::to_string(width) + " " + std::to_string(samples.size() / width) + "\n255\n";
  for (int v : samples) out.push_back(static_cast<char>(v));
  return out;
}

TEST(RosMapYaml, ReadsTheFieldsAndResolvesTheImageAgainstTheYamlsDirectory) {
  const RosMapYaml m = parseRosMapYaml(kYaml, "m.yaml", "/maps");
  EXPECT_EQ(m.image, fs::path("/maps/office.pgm"));
  EXPECT_EQ(m.resolution, 0.05);
  EXPECT_EQ(m.origin.x, -10.0);
  EXPECT_EQ(m.origin.y, -5.5);
  EXPECT_FALSE(m.negate);
  EXPECT_EQ(m.occupiedThresh, 0.65);
  EXPECT_EQ(m.freeThresh, 0.196);
  EXPECT_EQ(m.mode, RosMapMode::Trinary);
  EXPECT_EQ(parseRosMapYaml(replacedOnce(kYaml, "office.pgm", "/abs/o.pgm"), "m.yaml", "/maps").image, fs::path("/abs/o.pgm"));
  // negate as ROS 1 (an integer) or Nav2 (also a boolean) writes it; mode in any case.
  EXPECT_TRUE(parseRosMapYaml(replacedOnce(kYaml, "negate: 0", "negate: 1"), "m.yaml", "/").negate);
  EXPECT_TRUE(parseRosMapYaml(replacedOnce(kYaml, "negate: 0", "negate: true"), "m.yaml", "/").negate);
  EXPECT_FALSE(parseRosMapYaml(replacedOnce(kYaml, "negate: 0", "negate: False"), "m.yaml", "/").negate);
  EXPECT_EQ(parseRosMapYaml(kYaml + "mode: Scale\n", "m.yaml", "/").mode, RosMapMode::Scale);
  EXPECT_EQ(parseRosMapYaml(kYaml + "mode: raw\n", "m.yaml", "/").mode, RosMapMode::Raw);
}

TEST(RosMapYaml, ErrorsNameTheFileTheFieldAndTheValue) {
  const struct {
    std::string yaml;
    std::string expected;
  } cases[] = {
      {replacedOnce(kYaml, "image: office.pgm\n", ""), "m.yaml: image: missing field"},
      {replacedOnce(kYaml, "resolution: 0.05", "resolution: 0"), "m.yaml: resolution: must be > 0"},
      {replacedOnce(kYaml, "resolution: 0.05", "resolution: .nan"), "m.yaml: resolution"},
      {replacedOnce(kYaml, "[-10.0, -5.5, 0.0]", "[-10.0, -5.5]"), "m.yaml: origin: expected [x, y, yaw]"},
      {replacedOnce(kYaml, "negate: 0", "negate: maybe"), "m.yaml: negate: expected 0, 1, true or false, got 'maybe'"},
      {replacedOnce(kYaml, "occupied_thresh: 0.65", "occupied_thresh: 1.5"), "m.yaml: occupied_thresh: must be in [0, 1]"},
      {replacedOnce(kYaml, "free_thresh: 0.196", "free_thresh: 0.7"), "m.yaml: free_thresh: must be below occupied_thresh 0.65"},
      {kYaml + "mode: fuzzy\n", "m.yaml: mode: expected trinary, scale or raw, got 'fuzzy'"},
      {kYaml + "colour: red\n", "m.yaml: colour: unknown field"},
      {kYaml + "negate: 1\n", "m.yaml: negate: duplicate field"},
      {replacedOnce(kYaml, "image: office.pgm", "image: \"of\\0fice.pgm\""), "m.yaml: image: the path contains a NUL byte"},
      {"", "m.yaml: empty document"},
  };
  for (const auto& c : cases) {
    const std::string message = yamlError(c.yaml);
    EXPECT_NE(message.find(c.expected), std::string::npos) << "got: " << message << "\nexpected: " << c.expected;
  }
}

TEST(Pgm, ReadsPlainAndRawImagesOfEightAndSixteenBits) {
  const GreyImage plain = parsePgm("P2\n# made by hand\n3 2\n# a comment in the header\n255\n0 128 255\n10 20 30\n", "a.pgm");
  EXPECT_EQ(plain.width, 3);
  EXPECT_EQ(plain.height, 2);
  EXPECT_EQ(plain.maxval, 255);
  EXPECT_EQ(plain.samples, (std::vector<std::uint32_t>{0, 128, 255, 10, 20, 30}));
  // Raw: exactly one whitespace byte after maxval, so a first sample of 10 (a newline) is data.
  const GreyImage raw = parsePgm(pgm8(2, {10, 32, 0, 255}), "b.pgm");
  EXPECT_EQ(raw.samples, (std::vector<std::uint32_t>{10, 32, 0, 255}));
  std::string wide = "P5 2 1 65535\n";
  for (int v : {0x12, 0x34, 0xff, 0xfe}) wide.push_back(static_cast<char>(v));
  const GreyImage sixteen = parsePgm(wide, "c.pgm");
  EXPECT_EQ(sixteen.maxval, 65535);
  EXPECT_EQ(sixteen.samples, (std::vector<std::uint32_t>{0x1234, 0xfffe}));  // big endian
}

TEST(Pgm, MalformedImagesAreRefusedNamingTheFile) {
  const struct {
    std::string bytes;
    std::string expected;
  } cases[] = {
      {"P6\n1 1\n255\n\x01\x02\x03", "x.pgm: not a PGM image (expected the magic number P2 or P5)"},
      {"", "x.pgm: not a PGM image"},
      {"P5\n2 2\n255\n\x01\x02\x03", "x.pgm: truncated raster: 3 bytes for 4 pixels of 1 byte(s)"},
      {"P2\n2 1\n100\n5 101\n", "x.pgm: sample 101 above maxval 100 at pixel 1, row 0"},
      {"P2\n2 2\n255\n1 2 3\n", "x.pgm: ends before its samples"},
      {"P5\n0 4\n255\n", "x.pgm: empty image (0 x 4 pixels)"},
      {"P5\n70000 1\n255\n", "x.pgm: width above 65536"},
      {"P5\n20000 20000\n255\n", "x.pgm: 20000 x 20000 pixels, more than the limit of 100000000"},
      {"P5\n2 1\n65536\n", "x.pgm: maxval above 65535"},
      {"P5\n2 x\n255\n", "x.pgm: expected a number for its height"},
      {"P5\n1 1\n255", "x.pgm: expected one whitespace byte after maxval"},
  };
  for (const auto& c : cases) {
    const std::string message = messageOf([&] { parsePgm(c.bytes, "x.pgm"); });
    EXPECT_NE(message.find(c.expected), std::string::npos) << "got: " << message << "\nexpected: " << c.expected;
  }
}

TEST(RosMapOccupancy, MapServersSavedValuesReadBackAsFreeOccupiedUnknown) {
  // map_saver writes 254 free, 0 occupied, 205 unknown; with free_thresh 0.196 (what it writes)
  // 205 stays unknown (occ = 50/255 = 0.19608 > 0.196), with Nav2's 0.25 it reads as free.
  const RosMapYaml yaml = parseRosMapYaml(kYaml, "m.yaml", "/");
  const OccupancyMap m = occupancyFromImage(parsePgm(pgm8(3, {254, 0, 205}), "a.pgm"), yaml);
  EXPECT_EQ(m.width, 3);
  EXPECT_EQ(m.height, 1);
  EXPECT_EQ(m.at(0, 0), 0);
  EXPECT_EQ(m.at(1, 0), 100);
  EXPECT_EQ(m.at(2, 0), OccupancyMap::kUnknownCell);
  RosMapYaml nav2 = yaml;
  nav2.freeThresh = 0.25;
  EXPECT_EQ(occupancyFromImage(parsePgm(pgm8(1, {205}), "a.pgm"), nav2).at(0, 0), 0);
}

TEST(RosMapOccupancy, RowZeroOfTheMapIsTheImagesBottomRow) {
  // Image rows top first: the black (occupied) pixel at the top left is cell (0, height - 1).
  const RosMapYaml yaml = parseRosMapYaml(kYaml, "m.yaml", "/");
  const OccupancyMap m = occupancyFromImage(parsePgm(pgm8(2, {0, 254, 254, 254, 254, 254}), "a.pgm"), yaml);
  ASSERT_EQ(m.height, 3);
  EXPECT_EQ(m.at(0, 2), 100);
  for (const auto& [ix, iy] : {std::pair{1, 2}, {0, 1}, {1, 1}, {0, 0}, {1, 0}}) EXPECT_EQ(m.at(ix, iy), 0);
  EXPECT_EQ(m.origin.x, -10.0);
  EXPECT_EQ(m.resolution, 0.05);
}

TEST(RosMapOccupancy, NegateScaleRawAndGreyWalls) {
  RosMapYaml yaml = parseRosMapYaml(kYaml, "m.yaml", "/");
  const GreyImage image = parsePgm(pgm8(5, {0, 255, 128, 100, 50}), "a.pgm");
  // Trinary: 128 (occ 0.498) and 100 (occ 0.608), grey walls of a GIMP edit, are unknown; 50
  // (occ 0.804) is occupied.
  OccupancyMap m = occupancyFromImage(image, yaml);
  EXPECT_EQ(m.cells, (std::vector<std::int8_t>{100, 0, -1, -1, 100}));
  yaml.negate = true;  // white is occupied, the thresholds keep their meaning
  m = occupancyFromImage(image, yaml);
  EXPECT_EQ(m.cells, (std::vector<std::int8_t>{0, 100, -1, -1, -1}));  // 50: occ 0.19608, not below 0.196
  yaml.negate = false;
  yaml.mode = RosMapMode::Scale;  // rint(100 (occ - 0.196) / 0.454): 66.53, 90.71
  m = occupancyFromImage(image, yaml);
  EXPECT_EQ(m.cells, (std::vector<std::int8_t>{100, 0, 67, 91, 100}));
  yaml.mode = RosMapMode::Raw;  // the grey value when 0..100
  m = occupancyFromImage(image, yaml);
  EXPECT_EQ(m.cells, (std::vector<std::int8_t>{0, -1, -1, 100, 50}));
}

TEST(RosMapOccupancy, SixteenBitImagesReadAsTheirEightBitScale) {
  const RosMapYaml yaml = parseRosMapYaml(kYaml + "mode: scale\n", "m.yaml", "/");
  std::vector<int> eight;
  std::string wide = "P5\n256 1\n65535\n";
  for (int v = 0; v < 256; ++v) {
    eight.push_back(v);
    wide.push_back(static_cast<char>(v));  // 257 v: the same shade
    wide.push_back(static_cast<char>(v));
  }
  EXPECT_EQ(occupancyFromImage(parsePgm(wide, "w.pgm"), yaml).cells,
            occupancyFromImage(parsePgm(pgm8(256, eight), "e.pgm"), yaml).cells);
}


// ---- PNG ----

using arplace::test::PngSpec;
using arplace::test::pngBytes;

std::string bytesOf(std::initializer_list<int> values) {
  std::string out;
  for (int v : values) out.push_back(static_cast<char>(v));
  return out;
}

std::vector<std::int8_t> cellsOf(const std::string& png, const RosMapYaml& yaml) {
  return occupancyFromImage(parsePng(png, "m.png"), yaml).cells;
}

TEST(Png, GreyImagesOfEveryDepthReadAsThePgmOfTheSameShades) {
  const RosMapYaml yaml = parseRosMapYaml(kYaml, "m.yaml", "/");
  const GreyImage grey = parsePng(arplace::test::greyPng(3, {254, 0, 205, 10, 20, 30}), "m.png");
  EXPECT_EQ(grey.width, 3);
  EXPECT_EQ(grey.height, 2);
  EXPECT_EQ(grey.maxval, 255);
  EXPECT_EQ(grey.channels, 1);
  EXPECT_TRUE(grey.alpha.empty());
  EXPECT_EQ(grey.samples, (std::vector<std::uint32_t>{254, 0, 205, 10, 20, 30}));
  EXPECT_EQ(occupancyFromImage(grey, yaml).cells,
            occupancyFromImage(parsePgm(pgm8(3, {254, 0, 205, 10, 20, 30}), "m.pgm"), yaml).cells);
  // 16 bits keep their 16 bits (big endian in the file).
  PngSpec wide{.width = 2, .height = 1, .bitDepth = 16, .colourType = 0, .palette = {}, .trns = {}};
  const GreyImage sixteen = parsePng(pngBytes(wide, {bytesOf({0x12, 0x34, 0xff, 0xfe})}), "m.png");
  EXPECT_EQ(sixteen.maxval, 65535);
  EXPECT_EQ(sixteen.samples, (std::vector<std::uint32_t>{0x1234, 0xfffe}));
  // 1 bit per pixel (black, white, white, black) is scaled to 0 / 255.
  PngSpec bits{.width = 4, .height = 1, .bitDepth = 1, .colourType = 0, .palette = {}, .trns = {}};
  EXPECT_EQ(cellsOf(pngBytes(bits, {bytesOf({0x60})}), yaml), (std::vector<std::int8_t>{100, 0, 0, 100}));
}

TEST(Png, ColourIsTheMeanOfTheChannelsAndPalettesAreResolved) {
  const RosMapYaml yaml = parseRosMapYaml(kYaml, "m.yaml", "/");
  // Pure red: shade 1/3, occ 0.667 > 0.65, occupied; pure yellow: occ 0.333, unknown; near white free.
  PngSpec rgb{.width = 3, .height = 1, .bitDepth = 8, .colourType = 2, .palette = {}, .trns = {}};
  const GreyImage image = parsePng(pngBytes(rgb, {bytesOf({255, 0, 0, 255, 255, 0, 254, 254, 254})}), "m.png");
  EXPECT_EQ(image.channels, 3);
  EXPECT_EQ(image.samples, (std::vector<std::uint32_t>{255, 510, 762}));
  EXPECT_EQ(occupancyFromImage(image, yaml).cells, (std::vector<std::int8_t>{100, -1, 0}));
  // A palette's indices stand for their colours (ROS 1 would read the index as the grey value).
  PngSpec indexed{.width = 3, .height = 1, .bitDepth = 8, .colourType = 3,
                  .palette = {254, 254, 254, 0, 0, 0, 205, 205, 205}, .trns = {}};
  EXPECT_EQ(cellsOf(pngBytes(indexed, {bytesOf({1, 0, 2})}), yaml), (std::vector<std::int8_t>{100, 0, -1}));
}

TEST(Png, AlphaCountsAsMapServerCountsIt) {
  RosMapYaml yaml = parseRosMapYaml(kYaml, "m.yaml", "/");
  // RGBA: opaque white, transparent white, transparent black, half-transparent white.
  PngSpec rgba{.width = 4, .height = 1, .bitDepth = 8, .colourType = 6, .palette = {}, .trns = {}};
  const std::string png =
      pngBytes(rgba, {bytesOf({255, 255, 255, 255, 255, 255, 255, 0, 0, 0, 0, 0, 255, 255, 255, 128})});
  // Trinary: the opacity is a fourth channel of the mean: transparent white has occ 0.25
  // (unknown), transparent black occ 1 (occupied), half-transparent white occ 0.125 (free).
  EXPECT_EQ(cellsOf(png, yaml), (std::vector<std::int8_t>{0, -1, 100, 0}));
  // Scale: a pixel that is not opaque is unknown.
  yaml.mode = RosMapMode::Scale;
  EXPECT_EQ(cellsOf(png, yaml), (std::vector<std::int8_t>{0, -1, -1, -1}));
  // Raw: alpha is ignored (white 255 is above 100: unknown; black is 0).
  yaml.mode = RosMapMode::Raw;
  EXPECT_EQ(cellsOf(png, yaml), (std::vector<std::int8_t>{-1, -1, 0, -1}));
  // Grey + alpha: grey counts three times, as R, G and B (opaque black: occ 0.75, occupied;
  // transparent white: occ 0.25, unknown); a tRNS chunk that makes grey 0 transparent.
  yaml.mode = RosMapMode::Trinary;
  PngSpec greyAlpha{.width = 2, .height = 1, .bitDepth = 8, .colourType = 4, .palette = {}, .trns = {}};
  EXPECT_EQ(cellsOf(pngBytes(greyAlpha, {bytesOf({0, 255, 255, 0})}), yaml), (std::vector<std::int8_t>{100, -1}));
  PngSpec keyed{.width = 2, .height = 1, .bitDepth = 8, .colourType = 0, .palette = {}, .trns = {0, 0}};
  const GreyImage withKey = parsePng(pngBytes(keyed, {bytesOf({0, 255})}), "m.png");
  EXPECT_EQ(withKey.alpha, (std::vector<std::uint16_t>{0, 255}));
}

TEST(Png, InterlacedImagesReadAsTheirPlainTwin) {
  // Adam7 for a 3 x 3 grey image: passes 1 (0,0), 4 (2,0), 5 (0,2), (2,2), 6 (1,0), (1,2), 7
  // row 1; passes 2 and 3 are empty.
  const std::vector<int> v = {0, 50, 100, 150, 200, 250, 254, 1, 205};
  std::string file = arplace::test::greyPng(3, v);
  // Rebuild IHDR and IDAT by hand: interlace byte 1 and the passes' rows.
  PngSpec spec{.width = 3, .height = 3, .bitDepth = 8, .colourType = 0, .palette = {}, .trns = {}};
  const std::vector<std::string> passes = {bytesOf({v[0]}),       bytesOf({v[2]}), bytesOf({v[6], v[8]}),
                                           bytesOf({v[1]}),     bytesOf({v[7]}), bytesOf({v[3], v[4], v[5]})};
  std::string interlaced = pngBytes(spec, passes);
  // pngBytes wrote interlace 0 in IHDR: byte 28 of the file (8 signature + 8 chunk head + 12).
  interlaced[8 + 8 + 12] = 1;
  // Fix IHDR's CRC (bytes 29..32) for the changed byte.
  const std::string body = interlaced.substr(12, 17);
  const auto crc = static_cast<std::uint32_t>(crc32(0, reinterpret_cast<const Bytef*>(body.data()), 17));
  for (int i = 0; i < 4; ++i) interlaced[29 + i] = static_cast<char>((crc >> (24 - 8 * i)) & 0xffu);
  EXPECT_EQ(parsePng(interlaced, "i.png").samples, parsePng(file, "p.png").samples);
}

TEST(Png, MalformedAndOversizedFilesAreRefusedNamingTheFile) {
  const std::string good = arplace::test::greyPng(2, {0, 255});
  std::string badCrc = good;
  badCrc[30] = static_cast<char>(badCrc[30] ^ 0x55);
  PngSpec huge{.width = 70000, .height = 1, .bitDepth = 8, .colourType = 0, .palette = {}, .trns = {}};
  PngSpec many{.width = 20000, .height = 20000, .bitDepth = 8, .colourType = 0, .palette = {}, .trns = {}};
  const struct {
    std::string bytes;
    std::string expected;
  } cases[] = {
      {"GIF89a", "x.png: not a PNG image (no PNG signature)"},
      {good.substr(0, 40), "x.png: not a readable PNG image ("},
      {badCrc, "x.png: not a readable PNG image (header: IHDR: CRC error)"},
      {pngBytes(huge, {}), "x.png: not a readable PNG image (header: Invalid IHDR data; Image width exceeds user limit in IHDR)"},
      {pngBytes(many, {}), "x.png: 20000 x 20000 pixels, more than the limit of 100000000"},
      {good.substr(0, good.size() - 20), "x.png: not a readable PNG image (raster"},
  };
  for (const auto& c : cases) {
    const std::string message = messageOf([&] { parsePng(c.bytes, "x.png"); });
    EXPECT_NE(message.find(c.expected), std::string::npos) << "got: " << message << "\nexpected: " << c.expected;
  }
}

// ---- writing ----

TEST(RosMapWriter, AProbabilityGridRoundTripsWithinOneGreyLevel) {
  const fs::path dir = arplace::test::freshTestDir("arplace_ros_map_out");
  GridGeometry g;
  g.origin = Vector2(-1.25, 0.5);
  g.resolution = 0.05;
  g.width = 7;
  g.height = 5;
  Grid p(g);
  for (int iy = 0; iy < g.height; ++iy)
    for (int ix = 0; ix < g.width; ++ix) p.at(ix, iy) = static_cast<float>((ix * 5 + iy * 3) % 11) / 10.0f;
  p.at(0, 4) = 1.0f;  // top-left: the image's first pixel, white
  saveRosMap(p, dir / "arplace.yaml");
  const std::string yaml = arplace::io::readFile(dir / "arplace.yaml");
  EXPECT_NE(yaml.find("image: arplace.pgm\nmode: scale\nresolution: 0.05\norigin: [-1.25, 0.5, 0]\nnegate: 0\n"
                      "occupied_thresh: 1\nfree_thresh: 0\n"),
            std::string::npos)
      << yaml;
  const GreyImage image = parsePgm(arplace::io::readFile(dir / "arplace.pgm"), "arplace.pgm");
  EXPECT_EQ(image.samples.front(), 255u);
  const OccupancyMap m = loadRosMap(dir / "arplace.yaml");
  ASSERT_EQ(m.width, g.width);
  ASSERT_EQ(m.height, g.height);
  EXPECT_EQ(m.resolution, 0.05);
  EXPECT_EQ(m.origin.x, -1.25);
  EXPECT_EQ(m.origin.y, 0.5);
  for (int iy = 0; iy < g.height; ++iy) {
    for (int ix = 0; ix < g.width; ++ix) {
      // The grey of the pixel, and the occupancy map_server makes of it: 100 (1 - p) within one
      // grey level (100 / 255) and the rounding to an integer.
      const double grey = image.samples[static_cast<std::size_t>(g.height - 1 - iy) * g.width + ix] / 255.0;
      EXPECT_LE(std::abs(grey - p.at(ix, iy)), 0.5 / 255.0 + 1e-7);
      EXPECT_LE(std::abs(m.at(ix, iy) - 100.0 * (1.0 - p.at(ix, iy))), 0.5 + 50.0 / 255.0 + 1e-6);
    }
  }
  fs::remove_all(dir);
}

TEST(RosMapWriter, ScalesNonFiniteValuesAndRefusesPathsItCannotWrite) {
  GridGeometry g;
  g.width = 5;
  g.height = 1;
  Grid u(g);
  const float inf = std::numeric_limits<float>::infinity();
  u.at(0, 0) = -inf;
  u.at(1, 0) = -2.0f;
  u.at(2, 0) = 8.0f;
  u.at(3, 0) = inf;
  u.at(4, 0) = std::numeric_limits<float>::quiet_NaN();
  const GreyScale range = finiteRange(u, "utility [s]");
  EXPECT_EQ(range.lo, -2.0);
  EXPECT_EQ(range.hi, 8.0);
  EXPECT_EQ(greyLevel(-inf, range), 0);
  EXPECT_EQ(greyLevel(3.0, range), 128);  // 127.5 rounds up
  EXPECT_EQ(greyLevel(8.0, range), 255);
  EXPECT_EQ(greyLevel(inf, range), 255);
  EXPECT_EQ(greyLevel(std::nan(""), range), 0);
  Grid constant(g, 4.0f);
  EXPECT_EQ(finiteRange(constant, "x").hi, 5.0);
  EXPECT_NE(messageOf([&] { saveRosMap(u, "-", range); }).find("cannot go to standard output"), std::string::npos);
  EXPECT_NE(messageOf([&] { saveRosMap(u, "map.pgm", range); }).find("map.pgm: the map's YAML cannot end in .pgm"),
            std::string::npos);
  EXPECT_NE(messageOf([&] { saveRosMap(u, "/nonexistent-dir/m.yaml", range); }).find("/nonexistent-dir/m.pgm: cannot write"),
            std::string::npos);
}

TEST(RosMapWriter, AnOccupancyMapIsWrittenAsMapSaverWritesIt) {
  const fs::path dir = arplace::test::freshTestDir("arplace_ros_map_saver");
  OccupancyMap m;
  m.width = 7;
  m.height = 1;
  m.resolution = 0.1;
  m.origin = Pose2{2.5, -3.0, 0.25};
  m.cells = {-1, 0, 25, 26, 64, 65, 100};
  saveOccupancyMap(m, dir / "saved.yaml");
  EXPECT_EQ(arplace::io::readFile(dir / "saved.yaml"),
            "image: saved.pgm\nmode: trinary\nresolution: 0.1\norigin: [2.5, -3, 0.25]\nnegate: 0\n"
            "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  EXPECT_EQ(parsePgm(arplace::io::readFile(dir / "saved.pgm"), "saved.pgm").samples,
            (std::vector<std::uint32_t>{205, 254, 254, 205, 205, 0, 0}));
  const OccupancyMap back = loadRosMap(dir / "saved.yaml");
  EXPECT_EQ(back.cells, (std::vector<std::int8_t>{-1, 0, 0, -1, -1, 100, 100}));
  EXPECT_EQ(back.origin.yaw, 0.25);
  fs::remove_all(dir);
}

TEST(RosMapFiles, LoadsAMapAndItsImageAndNamesTheFileThatFails) {
  const fs::path dir = arplace::test::freshTestDir("arplace_ros_map");
  std::ofstream(dir / "office.yaml") << kYaml;
  std::ofstream(dir / "office.pgm", std::ios::binary) << pgm8(2, {0, 254});
  const OccupancyMap m = loadRosMap(dir / "office.yaml");
  EXPECT_EQ(m.width, 2);
  EXPECT_EQ(m.at(0, 0), 100);
  fs::remove(dir / "office.pgm");
  EXPECT_NE(messageOf([&] { loadRosMap(dir / "office.yaml"); }).find((dir / "office.pgm").string() + ": cannot read"),
            std::string::npos);
  // The format is the file's, whatever its name: a PNG, a PGM called .png, and a JPEG.
  std::ofstream(dir / "png.yaml") << replacedOnce(kYaml, "office.pgm", "office.png");
  std::ofstream(dir / "office.png", std::ios::binary) << arplace::test::greyPng(2, {254, 0});
  EXPECT_EQ(loadRosMap(dir / "png.yaml").cells, (std::vector<std::int8_t>{0, 100}));
  std::ofstream(dir / "office.png", std::ios::binary) << pgm8(2, {0, 254});
  EXPECT_EQ(loadRosMap(dir / "png.yaml").cells, (std::vector<std::int8_t>{100, 0}));
  std::ofstream(dir / "office.png", std::ios::binary) << std::string("\xff\xd8\xff\xe0 JFIF", 10);
  EXPECT_NE(messageOf([&] { loadRosMap(dir / "png.yaml"); })
                .find((dir / "office.png").string() + ": not a PGM (P2, P5) or PNG image"),
            std::string::npos);
  fs::remove_all(dir);
}

}  // namespace ros_map_test
}  // namespace arplace::io
