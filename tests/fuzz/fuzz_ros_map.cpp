// libFuzzer target for ROS map_server maps (io/ros_map.hpp, docs/maps.md): an input that starts
// with 'P' or 0x89 is an image (PGM or PNG, parseMapImage), classified in every mode; any other
// input is a map YAML.
//
// Any input must either be read or throw arplace::InvalidInput (an arplace::Error); any other
// exception escaping, a hang, a memory blow-up, a crash or a sanitizer report is a bug. An accepted
// YAML has a resolution > 0 and thresholds 0 <= free < occupied <= 1; an accepted image holds
// width x height samples of 1 or 3 channels, none above channels x maxval, and no alpha or one
// per pixel, none above maxval; every occupancy is -1 or 0..100.
#include "arplace/base/error.hpp"
#include "arplace/io/ros_map.hpp"

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace arplace::io;
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  if (!bytes.empty() && (bytes.front() == 'P' || bytes.front() == '\x89')) {
    GreyImage image;
    try {
      image = parseMapImage(bytes, "fuzz.image");
    } catch (const arplace::Error&) {
      return 0;
    }
    if (image.width < 1 || image.height < 1 || image.maxval < 1 || image.maxval > 65535) std::abort();
    const std::size_t count = static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height);
    if (image.samples.size() != count || (image.channels != 1 && image.channels != 3)) std::abort();
    if (!image.alpha.empty() && image.alpha.size() != count) std::abort();
    for (const std::uint32_t v : image.samples)
      if (v > static_cast<std::uint32_t>(image.channels * image.maxval)) std::abort();
    for (const std::uint16_t a : image.alpha)
      if (a > image.maxval) std::abort();
    RosMapYaml yaml;
    for (const RosMapMode mode : {RosMapMode::Trinary, RosMapMode::Scale, RosMapMode::Raw}) {
      for (const bool negate : {false, true}) {
        yaml.mode = mode;
        yaml.negate = negate;
        const arplace::OccupancyMap map = occupancyFromImage(image, yaml);
        if (map.cells.size() != image.samples.size()) std::abort();
        for (const std::int8_t c : map.cells)
          if (c < -1 || c > 100) std::abort();
      }
    }
    return 0;
  }
  RosMapYaml yaml;
  try {
    yaml = parseRosMapYaml(bytes, "fuzz.yaml", "/maps");
  } catch (const arplace::Error&) {
    return 0;
  }
  if (!(yaml.resolution > 0.0) || !(yaml.freeThresh >= 0.0) || !(yaml.freeThresh < yaml.occupiedThresh) ||
      !(yaml.occupiedThresh <= 1.0) || yaml.image.empty())
    std::abort();
  return 0;
}
