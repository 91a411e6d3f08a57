#pragma once
/// @file gsm_json.hpp
/// The `*.gsm.json` model file (DESIGN.md §3): strict parsing and atomic writing.

#include "arplace/gsm/model.hpp"

#include <filesystem>
#include <string>
#include <string_view>

namespace arplace::io {

/// Parses a model from JSON text. `source` names the file in error messages.
/// @throws arplace::ModelError naming source and field: not JSON, wrong "format" or "version",
///         missing fields, wrong lengths, non-finite numbers, invalid model (validate()).
GeneralizedSuccessModel parseModel(std::string_view json, std::string_view source);
/// Reads and parses a model file. @throws arplace::ModelError (also when unreadable)
GeneralizedSuccessModel loadModel(const std::filesystem::path& path);
/// JSON text of a model (numbers with round-trip precision).
std::string modelToJson(const GeneralizedSuccessModel& model);
/// Writes a model file atomically.
void saveModel(const GeneralizedSuccessModel& model, const std::filesystem::path& path);

}  // namespace arplace::io
