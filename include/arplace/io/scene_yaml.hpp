#pragma once
/// @file scene_yaml.hpp
/// The `*.scene.yaml` file (docs/design.md §4).

#include "arplace/place/scene.hpp"

#include <filesystem>
#include <string>
#include <string_view>

namespace arplace::io {

/// Parses a scene from YAML text; `source` names the file in error messages. Strict: unknown or
/// duplicate fields, quoted numbers and more than one document are errors; optional fields take
/// the defaults of docs/scene-format.md. Ends with validateScene. Reads no other file: a `map`
/// keeps its file name, its cells stay empty (loadScene reads them).
/// @throws arplace::InvalidInput naming source, field (dotted path, e.g. "objects[0].covariance")
///         and problem, with the YAML line and column where known: not YAML, unknown version,
///         missing or ill-typed fields, wrong matrix sizes, non-finite numbers, covariances not
///         PSD, type beliefs not summing to 1, ... No yaml-cpp exception escapes.
Scene parseScene(std::string_view yaml, std::string_view source);
/// Reads and parses a scene file, and the map it names (`map.file`, relative to the scene file's
/// directory) with io::loadRosMap into scene.map->cells.
/// @throws arplace::InvalidInput; for the map: naming the scene, "map.file" and the map's own error
Scene loadScene(const std::filesystem::path& path);
/// loadScene of YAML text that was not read from `path` but stands for it (the Python module's
/// Scene.from_dict): `path` names it in error messages and is what `map.file` is resolved against.
/// @throws arplace::InvalidInput as loadScene
Scene parseSceneAt(std::string_view yaml, const std::filesystem::path& path);
/// YAML text of a scene that parseScene reads back to an equal scene (bit for bit: numbers in
/// their shortest round-trip form). Every field is written.
std::string sceneToYaml(const Scene& scene);

/// The map_server YAML the scene's `map.file` names, resolved relative to the directory of
/// `scenePath` as modelsDirectory resolves `models`. Requires scene.map.
std::filesystem::path mapFile(const Scene& scene, const std::filesystem::path& scenePath);

/// The directory named by the scene's `models` field ("../models" when empty), resolved relative
/// to the directory of `scenePath`; absolute paths are returned as they are. Not normalised
/// ("scenes/../models"), so symbolic links resolve as the file system does.
std::filesystem::path modelsDirectory(const Scene& scene, const std::filesystem::path& scenePath);

}  // namespace arplace::io
