#pragma once
/// @file catalog_yaml.hpp
/// `models/catalog.yaml` (docs/design.md §4) and the model files it names.

#include "arplace/place/catalog.hpp"

#include <filesystem>
#include <functional>
#include <string>
#include <string_view>
#include <utility>

namespace arplace::io {

/// Parses catalog YAML text without loading models (models map left empty); model paths are
/// returned in `modelFiles` (when not null) as grasp -> arm -> path relative to the catalog.
/// Checks: robot_radius finite and > 0; every grasp names a right and/or left model file; every
/// type lists distinct grasps that exist; no unknown or duplicate fields (docs/scene-format.md).
/// @throws arplace::InvalidInput naming source and field
ModelCatalog parseCatalog(std::string_view yaml, std::string_view source,
                          std::map<std::string, std::map<Arm, std::string>>* modelFiles);

/// The model of a catalog entry (grasp, arm, the entry's text) and the name its errors give.
using CatalogModelSource = std::function<std::pair<GeneralizedSuccessModel, std::string>(
    const std::string& grasp, Arm arm, const std::string& entry)>;

/// parseCatalog of `yaml` with every model it names given by `modelFor`, each checked against its
/// entry: its grasp and arm must be the entry's (ModelError naming the model's name otherwise).
/// loadCatalog is this with the model files; the Python module's Catalog.from_dict gives models
/// held in memory. @throws as parseCatalog, ModelError, and whatever modelFor throws
ModelCatalog buildCatalog(std::string_view yaml, std::string_view source, const CatalogModelSource& modelFor);

/// Loads `dir/catalog.yaml` and every model it names (paths relative to dir); checks that each
/// model's grasp and arm match its catalog entry.
/// @throws arplace::InvalidInput for the catalog, arplace::ModelError for a model file
ModelCatalog loadCatalog(const std::filesystem::path& dir);

}  // namespace arplace::io
