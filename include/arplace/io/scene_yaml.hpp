#pragma once
/// @file scene_yaml.hpp
/// The `*.scene.yaml` file (DESIGN.md §4).

#include "arplace/place/scene.hpp"

#include <filesystem>
#include <string>
#include <string_view>

namespace arplace::io {

/// Parses a scene from YAML text; `source` names the file in error messages.
/// @throws arplace::InvalidInput naming source, field (dotted path, e.g. "objects[0].covariance")
///         and problem: not YAML, unknown version, missing or ill-typed fields, wrong matrix
///         sizes, non-finite numbers, covariances not PSD, type beliefs not summing to 1, ...
Scene parseScene(std::string_view yaml, std::string_view source);
/// Reads and parses a scene file. @throws arplace::InvalidInput
Scene loadScene(const std::filesystem::path& path);
/// YAML text of a scene that parseScene reads back to an equal scene.
std::string sceneToYaml(const Scene& scene);

/// The directory named by the scene's `models` field, resolved relative to the scene file.
std::filesystem::path modelsDirectory(const Scene& scene, const std::filesystem::path& scenePath);

}  // namespace arplace::io
