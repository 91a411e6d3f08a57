#pragma once
/// @file atomic_file.hpp
/// The one writer and the one reader of whole files that every saver and loader uses. Writing:
/// readers never see half a file (a temporary file in the target's directory, flushed, renamed
/// over the target). Reading: only regular files, at most kMaxInputFileBytes.

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace arplace::io {

/// The largest file readFile accepts [bytes], 256 MiB: far above the largest shipped input (the
/// 1.1 MB data/*.csv.gz, 4.3 MB decompressed) and small enough to hold in memory.
inline constexpr std::uintmax_t kMaxInputFileBytes = std::uintmax_t{256} << 20;

/// The path that means standard output for writeFileAtomically (and standard input nowhere).
inline constexpr std::string_view kStdoutPath = "-";

/// Writes `content` to `path` so that `path` afterwards either holds all of it or was not
/// changed:
/// - `-` (kStdoutPath): standard output, written and flushed (nothing else is atomic there);
/// - a regular file or a new name: an unnamed file (O_TMPFILE) in its directory, with the mode of
///   the file it replaces, written, fsync'ed, linked as "<target>.tmp.<pid>.<counter>" and
///   renamed over the target, then fsync of the directory: a process killed while writing leaves
///   no file behind. Where the file system has no unnamed files (or /proc is missing to link one)
///   the temporary file is named from the start, created exclusively; it is removed on any
///   failure;
/// - a symbolic link (a chain of them): the same for the file it finally names (created when
///   missing); the link itself is never replaced;
/// - an existing device, FIFO or socket (/dev/null, /dev/stdout on a terminal or pipe): written
///   straight into, every write and the close checked; a FIFO without a reader is an error, not
///   a wait.
/// Safe against concurrent writers of the same path (the last rename wins).
/// @throws arplace::InvalidInput "path: cannot write: <why>" ("- (stdout): cannot write: <why>")
void writeFileAtomically(const std::filesystem::path& path, std::string_view content);

/// A fresh name beside `target` for a file that will be renamed or linked over it:
/// "<target>.tmp.<pid>.<counter>", unique within the process and among live processes.
std::string temporaryPathBeside(const std::filesystem::path& target);

/// Makes a rename or link into the directory of `file` durable: fsync of that directory ("." for
/// a bare name). Best effort: a directory that cannot be opened or synced is ignored, since the
/// data itself is already written.
void syncDirectoryOf(const std::filesystem::path& file);

/// Reads a whole regular file (binary, exactly its bytes). A FIFO, device or directory is refused
/// without being read (opening never blocks); so is a file larger than `limit` bytes, also one
/// that grows past it while being read, and a path holding a NUL byte.
/// @throws arplace::InvalidInput "path: cannot read: <strerror>", "path: cannot read: not a regular
///         file (a FIFO)", "path: cannot read: file too large: N bytes (limit L bytes)"
std::string readFile(const std::filesystem::path& path, std::uintmax_t limit = kMaxInputFileBytes);

/// Creates the output directory `dir` (and its parents) when missing; `field` names the option or
/// argument that gave it in errors. @throws InvalidInput "DIR: FIELD: cannot create the directory:
/// <why>" (also when `dir` exists but is not a directory)
void createOutputDirectory(const std::filesystem::path& dir, std::string_view field);

}  // namespace arplace::io
