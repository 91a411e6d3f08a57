#include "arplace/sim/capability_map_file.hpp"

#include "arplace/io/atomic_file.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstring>

namespace arplace::io {
namespace {

constexpr char kMagic[8] = {'A', 'R', 'P', 'L', 'C', 'M', 'A', 'P'};
constexpr std::uint32_t kVersion = 1;
constexpr std::size_t kMaxHeader = 1 << 20;

void putU32(std::string& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xffu));
}
void putU64(std::string& out, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xffu));
}
std::uint64_t getLe(std::string_view bytes, std::size_t at, int n) {
  std::uint64_t v = 0;
  for (int i = 0; i < n; ++i) v |= static_cast<std::uint64_t>(static_cast<unsigned char>(bytes[at + static_cast<std::size_t>(i)])) << (8 * i);
  return v;
}
std::uint64_t fnv1a(std::string_view bytes) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ull;
  }
  return h;
}

using nlohmann::json;

const json& field(const json& j, const char* name, std::string_view source) {
  auto it = j.find(name);
  if (it == j.end()) throw ModelError(source, std::string("header.") + name, "missing");
  return *it;
}
double number(const json& j, const char* name, std::string_view source) {
  const json& v = field(j, name, source);
  if (!v.is_number()) throw ModelError(source, std::string("header.") + name, "not a number: " + v.dump());
  const double d = v.get<double>();
  if (!std::isfinite(d)) throw ModelError(source, std::string("header.") + name, "not finite");
  return d;
}
long long integer(const json& j, const char* name, std::string_view source, long long lo, long long hi) {
  const json& v = field(j, name, source);
  if (!v.is_number_integer()) throw ModelError(source, std::string("header.") + name, "not an integer: " + v.dump());
  const long long i = v.is_number_unsigned() ? static_cast<long long>(std::min<std::uint64_t>(v.get<std::uint64_t>(), 1ull << 62))
                                             : v.get<long long>();
  if (i < lo || i > hi)
    throw ModelError(source, std::string("header.") + name,
                     "out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]: " + std::to_string(i));
  return i;
}
std::string text(const json& j, const char* name, std::string_view source) {
  const json& v = field(j, name, source);
  if (!v.is_string()) throw ModelError(source, std::string("header.") + name, "not a string: " + v.dump());
  return v.get<std::string>();
}

}  // namespace

std::string serializeCapabilityMap(const CapabilityMap& map) {
  const CapabilityMapHeader& h = map.header();
  std::size_t reachable = 0;
  for (std::uint8_t b : map.samples()) reachable += b != 0 ? 1 : 0;
  json j = {{"format", "arplace-capability-map"},
            {"version", kVersion},
            {"robot", h.robot},
            {"arm", h.arm},
            {"side", std::string(toString(h.side))},
            {"kinematics_hash", h.kinematicsHash},
            {"frame", "base"},
            {"voxel_size", h.voxelSize},
            {"origin", {h.origin.x(), h.origin.y(), h.origin.z()}},
            {"dims", {h.dims[0], h.dims[1], h.dims[2]}},
            {"directions", h.directions},
            {"direction_sampling", "saff-kuijlaars"},
            {"rolls", h.rolls},
            {"roll_free", h.rollFree},
            {"seed", h.seed},
            {"restarts", h.restarts},
            {"max_iterations", h.maxIterations},
            {"position_tolerance", h.positionTolerance},
            {"orientation_tolerance", h.orientationTolerance},
            {"samples", map.samples().size()},
            {"reachable", reachable}};
  const std::string header = j.dump();
  std::string out(kMagic, sizeof kMagic);
  putU32(out, kVersion);
  putU32(out, static_cast<std::uint32_t>(header.size()));
  out += header;
  std::string payload((map.samples().size() + 7) / 8, '\0');
  for (std::size_t s = 0; s < map.samples().size(); ++s)
    if (map.samples()[s] != 0) payload[s / 8] = static_cast<char>(static_cast<unsigned char>(payload[s / 8]) | (1u << (s % 8)));
  out += payload;
  putU64(out, fnv1a(payload));
  return out;
}

namespace {

// The magic, the version and the JSON header of a map file; its length in `headerLength` [bytes].
json readHeaderJson(std::string_view bytes, std::string_view source, std::size_t& headerLength) {
  if (bytes.size() < 16 || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0)
    throw ModelError(source, "", "not a capability map file (no ARPLCMAP magic)");
  const auto version = static_cast<std::uint32_t>(getLe(bytes, 8, 4));
  if (version != kVersion)
    throw ModelError(source, "version", "unsupported format version " + std::to_string(version) + " (expected 1)");
  headerLength = static_cast<std::size_t>(getLe(bytes, 12, 4));
  if (headerLength > kMaxHeader || 16 + headerLength > bytes.size())
    throw ModelError(source, "header", "length " + std::to_string(headerLength) + " runs past the end of the file");
  json j;
  try {
    j = json::parse(bytes.substr(16, headerLength));
  } catch (const json::exception& e) {
    throw ModelError(source, "header", std::string("not valid JSON: ") + e.what());
  }
  if (!j.is_object()) throw ModelError(source, "header", "not a JSON object");
  if (text(j, "format", source) != "arplace-capability-map")
    throw ModelError(source, "header.format", "expected 'arplace-capability-map', got '" + text(j, "format", source) + "'");
  if (static_cast<std::uint32_t>(integer(j, "version", source, 0, 1 << 30)) != kVersion) throw ModelError(source, "header.version", "expected 1");
  if (text(j, "frame", source) != "base") throw ModelError(source, "header.frame", "expected 'base'");
  if (text(j, "direction_sampling", source) != "saff-kuijlaars")
    throw ModelError(source, "header.direction_sampling", "expected 'saff-kuijlaars'");
  return j;
}

// header.origin and header.dims: three finite numbers, three integers in [1, kCapabilityMapMaxDim].
void readGrid(const json& j, std::string_view source, CapabilityMapHeader& h) {
  for (const char* name : {"origin", "dims"}) {
    const json& v = field(j, name, source);
    if (!v.is_array() || v.size() != 3) throw ModelError(source, std::string("header.") + name, "expected 3 numbers");
  }
  for (std::size_t i = 0; i < 3; ++i) {
    const json& o = j["origin"][i];
    const json& d = j["dims"][i];
    std::string at = "[";  // (built step by step: GCC 12's -Wrestrict misfires on "[" + to_string + "]")
    at += std::to_string(i);
    at += ']';
    if (!o.is_number() || !std::isfinite(o.get<double>())) throw ModelError(source, "header.origin" + at, "not a finite number");
    if (!d.is_number_integer() || d.get<long long>() < 1 || d.get<long long>() > kCapabilityMapMaxDim)
      throw ModelError(source, "header.dims" + at, "not an integer in [1, " + std::to_string(kCapabilityMapMaxDim) + "]: " + d.dump());
    h.origin[static_cast<Eigen::Index>(i)] = o.get<double>();
    h.dims[i] = static_cast<int>(d.get<long long>());
  }
}

// The map's header from the JSON header, validated (validateCapabilityMapHeader).
CapabilityMapHeader headerFromJson(const json& j, std::string_view source) {
  CapabilityMapHeader h;
  h.robot = text(j, "robot", source);
  h.arm = text(j, "arm", source);
  const std::string side = text(j, "side", source);
  const std::optional<Arm> arm = armFromString(side);
  if (!arm) throw ModelError(source, "header.side", "expected 'right' or 'left', got '" + side + "'");
  h.side = *arm;
  h.kinematicsHash = text(j, "kinematics_hash", source);
  h.voxelSize = number(j, "voxel_size", source);
  readGrid(j, source, h);
  h.directions = static_cast<int>(integer(j, "directions", source, 1, kCapabilityMapMaxDirections));
  h.rolls = static_cast<int>(integer(j, "rolls", source, 1, kCapabilityMapMaxRolls));
  const json& rollFree = field(j, "roll_free", source);
  if (!rollFree.is_boolean()) throw ModelError(source, "header.roll_free", "not a boolean");
  h.rollFree = rollFree.get<bool>();
  const json& seed = field(j, "seed", source);
  if (!seed.is_number_unsigned() && !(seed.is_number_integer() && seed.get<long long>() >= 0))
    throw ModelError(source, "header.seed", "not a non-negative integer");
  h.seed = seed.get<std::uint64_t>();
  h.restarts = static_cast<int>(integer(j, "restarts", source, 0, 1 << 20));
  h.maxIterations = static_cast<int>(integer(j, "max_iterations", source, 1, 1 << 20));
  h.positionTolerance = number(j, "position_tolerance", source);
  h.orientationTolerance = number(j, "orientation_tolerance", source);
  const std::string problem = validateCapabilityMapHeader(h);
  if (!problem.empty()) {
    const std::size_t colon = problem.find(':');
    throw ModelError(source, "header." + problem.substr(0, colon), problem.substr(colon + 2));
  }
  return h;
}

// The sample flags after the header, checked against the file size, the checksum and the header's
// sample and reachable counts.
std::vector<std::uint8_t> readSamples(std::string_view bytes, std::size_t headerLength, const json& j,
                                      const CapabilityMapHeader& h, std::string_view source) {
  const std::size_t samples = h.sampleCount();
  if (static_cast<std::uint64_t>(integer(j, "samples", source, 0, 1ll << 40)) != samples)
    throw ModelError(source, "header.samples", "does not match dims x directions x rolls = " + std::to_string(samples));
  const std::size_t payloadLength = (samples + 7) / 8;
  const std::size_t expected = 16 + headerLength + payloadLength + 8;
  if (bytes.size() != expected)
    throw ModelError(source, "samples", "file is " + std::to_string(bytes.size()) + " bytes, expected " +
                                            std::to_string(expected) + " (truncated or trailing data)");
  const std::string_view payload = bytes.substr(16 + headerLength, payloadLength);
  if (getLe(bytes, 16 + headerLength + payloadLength, 8) != fnv1a(payload))
    throw ModelError(source, "checksum", "the samples do not match their checksum (corrupt file)");
  if (samples % 8 != 0) {
    const auto last = static_cast<unsigned char>(payload.back());
    if ((last >> (samples % 8)) != 0) throw ModelError(source, "samples", "unused bits of the last byte are not zero");
  }
  std::vector<std::uint8_t> flags(samples, 0);
  std::size_t reachable = 0;
  for (std::size_t s = 0; s < samples; ++s) {
    flags[s] = static_cast<std::uint8_t>((static_cast<unsigned char>(payload[s / 8]) >> (s % 8)) & 1u);
    reachable += flags[s];
  }
  if (static_cast<std::uint64_t>(integer(j, "reachable", source, 0, 1ll << 40)) != reachable)
    throw ModelError(source, "header.reachable", "does not match the number of reachable samples (" + std::to_string(reachable) + ")");
  return flags;
}

}  // namespace

CapabilityMap parseCapabilityMap(std::string_view bytes, std::string_view source) {
  std::size_t headerLength = 0;
  const json j = readHeaderJson(bytes, source, headerLength);
  CapabilityMapHeader h = headerFromJson(j, source);
  std::vector<std::uint8_t> flags = readSamples(bytes, headerLength, j, h, source);
  return CapabilityMap(std::move(h), std::move(flags));
}

void saveCapabilityMap(const CapabilityMap& map, const std::filesystem::path& path) {
  writeFileAtomically(path, serializeCapabilityMap(map));
}

CapabilityMap loadCapabilityMap(const std::filesystem::path& path) {
  return parseCapabilityMap(readFile(path), path.string());
}

std::string capabilityMapHeaderJson(const CapabilityMap& map) {
  const CapabilityMapHeader& h = map.header();
  const nlohmann::json j = {{"robot", h.robot},
                            {"arm", h.arm},
                            {"kinematics_hash", h.kinematicsHash},
                            {"voxel_size", h.voxelSize},
                            {"origin", {h.origin.x(), h.origin.y(), h.origin.z()}},
                            {"dims", {h.dims[0], h.dims[1], h.dims[2]}},
                            {"directions", h.directions},
                            {"rolls", h.rolls},
                            {"roll_free", h.rollFree},
                            {"seed", h.seed},
                            {"restarts", h.restarts},
                            {"max_iterations", h.maxIterations},
                            {"samples", h.sampleCount()},
                            {"reachable_fraction", map.reachableFraction()}};
  return j.dump(2) + "\n";
}

std::string capabilityAnswerJson(const CapabilityAnswer& a) {
  const CapabilityLookup& l = a.nearest;
  const nlohmann::json j = {
      {"tool_in_base", {a.toolInBase.x(), a.toolInBase.y(), a.toolInBase.z()}},
      {"reachable", a.reachable},
      {"nearest",
       {{"inside", l.inside}, {"reachable", l.reachable}, {"voxel", l.voxel}, {"direction", l.direction},
        {"roll", l.roll}, {"position_error", l.positionError}, {"direction_error", l.directionError}}},
      {"score", a.score.score},
      {"index", a.score.index}};
  return j.dump(2) + "\n";
}

}  // namespace arplace::io
