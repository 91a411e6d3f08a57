#pragma once
/// @file capability_map_file.hpp
/// Capability map files (`*.capmap`, docs/capability-map.md): a compact binary file with a JSON
/// header naming the robot, the arm, the kinematics hash, the voxel size, the grid bounds, the
/// direction sampling and the IK settings, then one bit per (voxel, direction, roll) sample and a
/// checksum. Layout (little-endian):
///
///   bytes 0..7   magic "ARPLCMAP"
///   bytes 8..11  u32 format version (1)
///   bytes 12..15 u32 length H of the JSON header
///   H bytes      JSON header (UTF-8)
///   P bytes      the samples, P = ceil(samples / 8); sample s is bit (s % 8) of byte s / 8; unused
///                bits of the last byte are zero
///   8 bytes      u64 FNV-1a 64 of the P sample bytes

#include "arplace/sim/capability_map.hpp"

#include <filesystem>
#include <string>
#include <string_view>

namespace arplace::io {

/// The file's bytes for a map.
std::string serializeCapabilityMap(const CapabilityMap& map);

/// Parses and validates a map file's bytes (magic, version, header fields, lengths, padding,
/// checksum, the header's reachable count).
/// @throws arplace::ModelError "source: field: problem" for a corrupt or incompatible file
CapabilityMap parseCapabilityMap(std::string_view bytes, std::string_view source);

/// Writes a map atomically (io/atomic_file.hpp). @throws arplace::Error when it cannot be written
void saveCapabilityMap(const CapabilityMap& map, const std::filesystem::path& path);

/// @throws arplace::InvalidInput when the file cannot be read, arplace::ModelError when it is invalid
CapabilityMap loadCapabilityMap(const std::filesystem::path& path);

/// The header as JSON (`capmap info --json`, the Python module): {"robot", "arm",
/// "kinematics_hash", "voxel_size", "origin": [x, y, z], "dims": [nx, ny, nz], "directions",
/// "rolls", "roll_free", "seed", "restarts", "max_iterations", "samples", "reachable_fraction"}.
std::string capabilityMapHeaderJson(const CapabilityMap& map);
/// A query's answer as JSON (`capmap query --json`): {"tool_in_base": [x, y, z], "reachable",
/// "nearest": {"inside", "reachable", "voxel", "direction", "roll", "position_error",
/// "direction_error"}, "score", "index"}.
std::string capabilityAnswerJson(const CapabilityAnswer& answer);

}  // namespace arplace::io
