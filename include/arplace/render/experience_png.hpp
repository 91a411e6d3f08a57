#pragma once
/// @file experience_png.hpp
/// Pictures and a summary of gathered experience, like the dissertation's Fig. 3.8 and 3.24: for
/// one object pose, a marker per base position in the relative feature space (success: green
/// square; executed failure: a dot coloured by its reason; labelled unreachable by a prefilter: a
/// white circle), the table edge, the object with its handle; and a markdown table of counts per
/// pose and reason. Conventions in docs/gathering.md.

#include "arplace/experience/experience.hpp"
#include "arplace/render/png.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace arplace::render {

/// The colour of a row's marker: success green (0.10, 0.60, 0.20); unreachable white (drawn with a
/// grey outline); failures by reason: controller_stuck red, object_hit orange, missed_grasp purple,
/// slipped blue, arm_collision brown, base_collision black, unreachable_ik grey, others magenta.
Colour experienceColour(const Experience& row);

struct ExperiencePictureOptions {
  std::string title;          ///< "" for none
  int pixelsPerMetre = 220;   ///< [px/m]
  double markerSpacing = 0.05;  ///< base-position spacing the markers are sized for [m]
  double tableDepth = 0.8;    ///< table drawn from dx = 0 to this [m]
  // Extra layers, in the same relative feature space [m] (Fig. 3.18 left: the human manipulation
  // places, the isobars around them, the base positions the robot did not try):
  std::vector<std::vector<Vector2>> regions;   ///< filled light grey under the markers, outlined above
  std::vector<std::vector<Vector2>> isolines;  ///< thin black closed outlines, clipped to the plot
  std::vector<Vector2> unexplored;             ///< small black points, inside the extent
  std::string unexploredLabel = "not executed";  ///< their legend entry (shown when there are any)
};

/// PNG bytes of one object pose's rows (all rows must share obj_dx and obj_dpsi). Axes: dx_rob to
/// the right (the table on the right, its edge at dx = 0), dy_rob upwards, metres; the extent
/// covers the rows, the object and the edge with a margin.
/// @throws PreconditionError for no rows or rows of several poses; arplace::Error if Cairo fails
std::string renderExperiencePng(const std::vector<Experience>& rows, const ExperiencePictureOptions& options = {});
/// renderExperiencePng written atomically. @throws arplace::Error naming the path
void writeExperiencePng(const std::vector<Experience>& rows, const std::filesystem::path& path,
                        const ExperiencePictureOptions& options = {});

/// What writeGatherReport wrote.
struct GatherReportFiles {
  std::vector<std::filesystem::path> pictures;  ///< one per object pose, pose_<k>.png, design order
  std::filesystem::path summary;                ///< summary.md
};

/// A gathering report in `dir` (created if missing): pose_<k>.png per object pose (k = 0, 1, ...
/// in the order of increasing obj_dx, then obj_dpsi) and summary.md with the counts per outcome and
/// reason overall and per pose, and a success-rate line per pose. `title` heads the summary.
/// @throws arplace::Error if a file cannot be written
GatherReportFiles writeGatherReport(const std::filesystem::path& dir, const std::vector<Experience>& rows,
                                    const std::string& title);

}  // namespace arplace::render
