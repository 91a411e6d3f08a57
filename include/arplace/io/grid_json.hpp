#pragma once
/// @file grid_json.hpp
/// The `query --grid` layout (DESIGN.md §6): a ROS nav_msgs/OccupancyGrid with float data.

#include "arplace/grid/grid.hpp"

#include <filesystem>
#include <string>
#include <string_view>

namespace arplace::io {

/// {"frame", "origin": [x, y], "resolution", "width", "height", "data": [...]} with data row-major
/// from cell (0, 0), rows along +x, successive rows +y.
std::string gridToJson(const Grid& grid, std::string_view frame = "world");
/// Parses that layout. @throws arplace::InvalidInput naming source and field
Grid gridFromJson(std::string_view json, std::string_view source);
/// Writes gridToJson atomically.
void saveGrid(const Grid& grid, const std::filesystem::path& path, std::string_view frame = "world");

}  // namespace arplace::io
