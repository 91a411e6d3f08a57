#pragma once
/// @file experience_store.hpp
/// The experience store (DESIGN.md §5): an SQLite database with table `experiences`, one row per
/// episode, unique per (grasp, arm, obj_dx, obj_dpsi, rob_dx, rob_dy, rob_dpsi, sim_seed); CSV with
/// the same columns for import and export:
/// `grasp, arm, obj_dx, obj_dpsi, rob_dx, rob_dy, rob_dpsi, outcome, reason, sim_seed, duration_s`.

#include "arplace/experience/experience.hpp"

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace arplace::io {

/// An open store. Inserts are transactional: a batch is committed whole or not at all, so a killed
/// process never leaves half a batch; rows whose key exists are ignored (resumable gathering).
class ExperienceStore {
 public:
  /// Opens or creates the database. @throws arplace::InvalidInput naming the path
  explicit ExperienceStore(const std::filesystem::path& path);
  ~ExperienceStore();
  ExperienceStore(ExperienceStore&&) noexcept;
  ExperienceStore& operator=(ExperienceStore&&) noexcept;

  /// Inserts a batch in one transaction; returns how many rows were new.
  int insert(const std::vector<Experience>& batch);
  /// True when a row with the same key exists.
  bool contains(const Experience& key) const;
  /// All rows, optionally only those of a grasp and arm, in a deterministic order.
  std::vector<Experience> read(const std::string& grasp = "", std::optional<Arm> arm = std::nullopt) const;
  /// Number of rows.
  long count() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// CSV with a header line of the column names. @throws arplace::InvalidInput naming file, line and
/// column for anything malformed.
std::vector<Experience> readExperienceCsv(const std::filesystem::path& path);
/// Writes atomically; doubles with round-trip precision.
void writeExperienceCsv(const std::vector<Experience>& rows, const std::filesystem::path& path);

}  // namespace arplace::io
