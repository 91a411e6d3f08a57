#pragma once
/// @file experience_store.hpp
/// The experience store (docs/design.md §5): an SQLite database with table `experiences`, one row per
/// episode, unique per (grasp, arm, obj_dx, obj_dpsi, rob_dx, rob_dy, rob_dpsi, sim_seed); CSV with
/// the same columns for import and export:
/// `grasp, arm, obj_dx, obj_dpsi, rob_dx, rob_dy, rob_dpsi, outcome, reason, sim_seed, duration_s`.

#include "arplace/experience/experience.hpp"

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace arplace::io {

/// The column names, in file and table order.
inline constexpr const char* kExperienceColumns[] = {"grasp",   "arm",     "obj_dx", "obj_dpsi",
                                                     "rob_dx",  "rob_dy",  "rob_dpsi", "outcome",
                                                     "reason",  "sim_seed", "duration_s"};

/// Checks one row: grasp a non-empty name of [A-Za-z0-9_.-]; finite numbers; obj_dpsi and rob_dpsi
/// normalised to (-pi, pi]; duration_s >= 0; reason empty for a success and a non-empty name of
/// [A-Za-z0-9_.-] for a failure or an unreachable label.
/// @throws arplace::InvalidInput(source, field + ".<column>", problem with the value)
void checkExperience(const Experience& row, std::string_view source, std::string_view field);

/// How a store is opened: only to read an existing one, or also to insert (creating it if missing).
enum class StoreAccess { Read, ReadWrite };

/// An open store. Inserts are transactional: a batch is committed whole or not at all, so a killed
/// process never leaves half a batch; rows whose key exists are ignored (resumable gathering).
///
/// Schema: table `experiences` with the columns above (grasp, arm, outcome, reason TEXT; numbers
/// REAL; sim_seed INTEGER holding the 64 bits of the seed as a signed integer, i.e. seeds >= 2^63
/// read negative in plain SQL), all NOT NULL, and UNIQUE(grasp, arm, obj_dx, obj_dpsi, rob_dx,
/// rob_dy, rob_dpsi, sim_seed); a new store has a STRICT table (SQLite >= 3.37), PRAGMA
/// application_id 0x4152504C ("ARPL") and user_version 1. WAL journal with synchronous=NORMAL: a
/// committed batch survives the process being killed at any moment; a power cut may lose the last
/// committed batches but never corrupts the store (a rerun of a resumable gathering regathers them).
/// Busy timeout 60 s, so that several processes (shards) may write one file. -0.0 is stored as +0.0
/// (SQLite does not keep the sign of zero); every other double is kept bit for bit. Not
/// thread-safe: use one store object per thread.
///
/// A file that is not such a store is never modified: an existing file is opened read-only and
/// checked first, and the first insert reopens it for writing.
class ExperienceStore final : public ExperienceStorage {
 public:
  /// Opens the store at `path`; with ReadWrite, a missing file becomes a new, empty store (made
  /// atomically: of processes creating one store at once, one makes it and the others open it).
  /// A store in a directory this process cannot write is read if it has no -wal file with rows.
  /// @throws arplace::InvalidInput naming the path for a missing file (Read), a file that is not a
  ///         regular file, an empty file, a file that is not an SQLite database, one of another
  ///         application (application_id), a newer format (user_version), or a table `experiences`
  ///         with other columns, types or key
  /// `maxReadRows`: the most rows one read() returns (kMaxExperienceRows; smaller in tests).
  explicit ExperienceStore(const std::filesystem::path& path, StoreAccess access = StoreAccess::ReadWrite,
                           long maxReadRows = kMaxExperienceRows);
  ~ExperienceStore();
  ExperienceStore(ExperienceStore&&) noexcept;
  ExperienceStore& operator=(ExperienceStore&&) noexcept;

  /// Inserts a batch in one transaction (INSERT OR IGNORE); returns how many rows were new.
  /// @throws arplace::InvalidInput naming the store and the row (checkExperience) before anything
  /// is written, or when SQLite fails (the transaction is rolled back);
  /// arplace::PreconditionError when the store was opened with StoreAccess::Read
  int insert(const std::vector<Experience>& batch) override;
  /// True when a row with the same key exists.
  bool contains(const Experience& key) const;
  /// All rows, optionally only those of a grasp and arm, in a deterministic order.
  /// @throws arplace::InvalidInput naming the store, the row (`experiences[rowid=N].<column>`) and
  ///         the value for a value of the wrong type (text in a REAL column, 1.5 as sim_seed) or
  ///         one checkExperience refuses (NaN, infinity, an unnormalised angle), and before
  ///         reading for more than maxReadRows matching rows
  std::vector<Experience> read(const std::string& grasp = "", std::optional<Arm> arm = std::nullopt) const override;
  /// Number of rows.
  long count() const;
  /// The database file.
  const std::filesystem::path& path() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Limits on one CSV file (docs/gathering.md §2). Reading streams, so memory is the rows read and a
/// buffer, whatever the file holds; the largest accepted file reads in seconds.
struct CsvLimits {
  std::uint64_t maxBytes = std::uint64_t{1} << 29;  ///< the file and its text (decompressed) [bytes]
  std::size_t maxLineBytes = 4096;                  ///< one line, without its LF [bytes]
  std::size_t maxLines = 2'000'000;                 ///< lines: the header, the rows and empty lines
};

/// CSV with a header line of the column names. @throws arplace::InvalidInput naming file, line and
/// column for anything malformed, and naming the limit for a file beyond `limits` (checked as the
/// file is read: a gzip bomb stops at the first limit it passes).
///
/// Format: UTF-8, one row per line (LF or CRLF), fields separated by commas, no quoting (no field
/// may contain a comma, quote or line break); spaces and tabs around a field are ignored; the
/// header must list exactly the 11 columns of kExperienceColumns in that order; empty lines are
/// ignored. Numbers are decimal (C locale), sim_seed an unsigned 64-bit integer; every row must
/// pass checkExperience. A path ending in ".gz" is read as gzip-compressed CSV (io/gzip.hpp). Only
/// a regular file is read (a FIFO or device is refused).
std::vector<Experience> readExperienceCsv(const std::filesystem::path& path, const CsvLimits& limits = {});
/// True for a path that names CSV rather than an SQLite store: it ends in ".csv" or ".csv.gz"
/// (any letter case).
bool isExperienceCsvPath(const std::filesystem::path& path);
/// The experience of `path`, whichever form it has: CSV (isExperienceCsvPath, all rows) or an
/// SQLite store (its rows of `grasp` and `arm`; "" and nullopt: all), read-only.
/// @throws arplace::InvalidInput naming the path (field `field`) when it is not a regular file, and
///         as readExperienceCsv and ExperienceStore
std::vector<Experience> readExperience(const std::filesystem::path& path, const std::string& grasp,
                                       std::optional<Arm> arm, std::string_view field = "store");
/// The same as readExperienceCsv for text in memory; `source` names it in messages.
std::vector<Experience> parseExperienceCsv(std::string_view text, std::string_view source,
                                           const CsvLimits& limits = {});
/// Writes atomically; doubles in the shortest form that reads back to the same bits (exact round
/// trip); gzip-compressed (deterministically) when the path ends in ".gz".
/// @throws arplace::InvalidInput for a row that fails checkExperience (nothing is written)
void writeExperienceCsv(const std::vector<Experience>& rows, const std::filesystem::path& path);
/// The CSV text writeExperienceCsv writes.
std::string formatExperienceCsv(const std::vector<Experience>& rows);

}  // namespace arplace::io
