#pragma once
/// @file atomic_file.hpp
/// Writing files so that readers never see half a file: write a temporary file in the same
/// directory, flush, then rename over the target.

#include <filesystem>
#include <string>
#include <string_view>

namespace arplace::io {

/// Writes `content` to `path` atomically. @throws arplace::Error naming the path on failure
void writeFileAtomically(const std::filesystem::path& path, std::string_view content);

/// Reads a whole file. @throws arplace::InvalidInput naming the path when it cannot be read
std::string readFile(const std::filesystem::path& path);

}  // namespace arplace::io
