#pragma once
/// @file atomic_file.hpp
/// Writing files so that readers never see half a file: write a temporary file in the same
/// directory, flush, then rename over the target.

#include <filesystem>
#include <string>
#include <string_view>

namespace arplace::io {

/// Writes `content` to `path` atomically: to "<path>.tmp.<pid>.<counter>" in the same directory
/// (created exclusively), fflush + fsync, rename over `path`, then fsync of the directory. On any
/// failure the temporary file is removed. Safe against concurrent writers of the same path (the
/// last rename wins; nobody sees a partial file).
/// @throws arplace::Error "path: <what failed>: <strerror>"
void writeFileAtomically(const std::filesystem::path& path, std::string_view content);

/// Reads a whole file (binary, exactly its bytes).
/// @throws arplace::InvalidInput(path, "", "cannot read: <strerror>") when it cannot be read
std::string readFile(const std::filesystem::path& path);

}  // namespace arplace::io
