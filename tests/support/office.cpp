#include "support/office.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace arplace::test {
namespace {

constexpr double kResolution = 0.05;
constexpr double kOrigin = -1.0;
constexpr int kCells = 1040;  // 52 m
constexpr double kWall = 0.1;
constexpr double kDoor = 1.0;

struct Painter {
  OccupancyMap map;
  // Sets every cell whose centre lies in [x0, x1] x [y0, y1] [m] to `value`.
  void fill(double x0, double y0, double x1, double y1, std::int8_t value) {
    const auto first = [](double v) { return std::max(0, static_cast<int>(std::ceil((v - kOrigin) / kResolution - 0.5))); };
    const auto last = [](double v) {
      return std::min(kCells - 1, static_cast<int>(std::floor((v - kOrigin) / kResolution - 0.5)));
    };
    for (int iy = first(y0); iy <= last(y1); ++iy)
      for (int ix = first(x0); ix <= last(x1); ++ix)
        map.cells[static_cast<std::size_t>(iy) * kCells + static_cast<std::size_t>(ix)] = value;
  }
};

struct Span {
  double lo, hi;
};

}  // namespace

OccupancyMap syntheticOffice() {
  Painter p;
  p.map.width = kCells;
  p.map.height = kCells;
  p.map.resolution = kResolution;
  p.map.origin = Pose2{kOrigin, kOrigin, 0.0};
  p.map.cells.assign(static_cast<std::size_t>(kCells) * kCells, OccupancyMap::kUnknownCell);
  // The building: outer wall 0.2 m, free inside.
  p.fill(0.0, 0.0, 50.0, 50.0, 100);
  p.fill(0.2, 0.2, 49.8, 49.8, 0);
  // Blocks between the corridors (y: 11..13, 24..26, 37..39; x: 11.5..13.5, 24..26, 36.5..38.5).
  const std::vector<Span> xs{{0.2, 11.5}, {13.5, 24.0}, {26.0, 36.5}, {38.5, 49.8}};
  const std::vector<Span> ys{{0.2, 11.0}, {13.0, 24.0}, {26.0, 37.0}, {39.0, 49.8}};
  for (std::size_t bx = 0; bx < xs.size(); ++bx) {
    for (std::size_t by = 0; by < ys.size(); ++by) {
      const Span x = xs[bx], y = ys[by];
      // The block's walls on its corridor sides (the outer wall is there already).
      p.fill(x.lo, y.lo, x.lo + kWall, y.hi, 100);
      p.fill(x.hi - kWall, y.lo, x.hi, y.hi, 100);
      p.fill(x.lo, y.lo, x.hi, y.lo + kWall, 100);
      p.fill(x.lo, y.hi - kWall, x.hi, y.hi, 100);
      // Rows: the outer blocks one row opening to the corridor, the middle ones two.
      std::vector<std::pair<Span, bool>> rows;  // the row, whether its door is on its top side
      if (by == 0) {
        rows = {{y, true}};
      } else if (by + 1 == ys.size()) {
        rows = {{y, false}};
      } else {
        const double mid = (by == 1) ? 18.5 : std::round((y.lo + y.hi) / 2.0 * 10.0) / 10.0;
        p.fill(x.lo, mid - kWall / 2.0, x.hi, mid + kWall / 2.0, 100);
        rows = {{{y.lo, mid}, false}, {{mid, y.hi}, true}};
      }
      for (const auto& [row, doorOnTop] : rows) {
        // Rooms about 5 m wide; the kitchen's row is split at x = 18.9.
        std::vector<double> cuts{x.lo};
        const bool kitchenRow = bx == 1 && by == 1 && doorOnTop;
        if (kitchenRow) {
          cuts.push_back(18.9);
        } else {
          const int rooms = std::max(1, static_cast<int>(std::lround((x.hi - x.lo) / 5.0)));
          for (int k = 1; k < rooms; ++k) cuts.push_back(x.lo + (x.hi - x.lo) * k / rooms);
        }
        cuts.push_back(x.hi);
        for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
          const double a = cuts[k], b = cuts[k + 1];
          if (k > 0) p.fill(a - kWall / 2.0, row.lo, a + kWall / 2.0, row.hi, 100);
          const bool kitchen = kitchenRow && k == 0;
          const double door = kitchen ? 16.7 : (a + b) / 2.0 - kDoor / 2.0;
          const double wallY = doorOnTop ? row.hi - kWall : row.lo;
          p.fill(door, wallY - 0.01, door + kDoor, wallY + kWall + 0.01, 0);
          if (!kitchen) {
            // A desk in the room's half away from the door.
            const double cx = (a + b) / 2.0, cy = doorOnTop ? row.lo + 2.0 : row.hi - 2.0;
            p.fill(cx - 0.8, cy - 0.4, cx + 0.8, cy + 0.4, 100);
          }
        }
      }
    }
  }
  return p.map;
}

}  // namespace arplace::test
