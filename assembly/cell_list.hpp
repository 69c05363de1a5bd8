#pragma once
// Contact detection by cell lists (linked cells): the candidate pairs of discs whose surfaces
// are within the alert distance, in O(N) for a packing of bounded density.
//
// Cells are squares of side ≥ max diameter + alert distance, so a pair within the alert
// distance always lies in the same or adjacent cells (3 × 3 stencil). Each disc visits its
// stencil once and keeps the partners of higher index, so every pair is found once, and the
// output comes out sorted by (a, b) with only a per-disc sort of a handful of partners.
//
// Periodic boundary in x, of period L: discs are binned by x modulo L (positions themselves are
// never wrapped, so a pair's image stays the same while it moves), the stencil wraps around, and
// the branch vector of a pair is the minimum image x_a − (x_b + s L e_x), s = round((x_a − x_b)/L).
// That needs at least 3 cells across L (so the stencil never meets a cell twice and at most one
// image of b is within the alert distance of a); a shorter period is refused.
//
// The grid covers the discs' bounding box; a sparse scene (a disc far from the rest) would make
// it huge, so cells are enlarged until there are at most 4 N + 64 of them.

#include <Eigen/Core>

#include <cmath>
#include <optional>
#include <span>
#include <vector>

namespace delassus {

// Disc a and disc b (a < b), b taken at its image x_b + image · L e_x.
struct DiscPair {
  int a = 0;
  int b = 0;
  int image = 0;
  bool operator==(const DiscPair&) const = default;
};

class CellList {
 public:
  // The pairs (a < b) with ‖x_a − (x_b + s L e_x)‖ − R_a − R_b ≤ alert_distance, sorted by
  // (a, b). `period` is L when x is periodic. Throws Error for sizes that differ, a negative or
  // non-finite alert distance, non-finite positions, or a period shorter than 3 cells.
  void find_pairs(std::span<const Eigen::Vector2d> centres, std::span<const double> radii,
                  double alert_distance, std::optional<double> period,
                  std::vector<DiscPair>& pairs);

  // Cells of the last grid (for tests and the cost model).
  int cells_x() const { return cells_x_; }
  int cells_y() const { return cells_y_; }

 private:
  // The grid's corner (the discs' lowest x and y), its cells' height and width.
  struct Grid {
    Eigen::Vector2d low;
    double cell = 0.0;
    double width_x = 0.0;
  };
  // At most kCellsPerDisc N + kExtraCells cells; enlarged by kEnlargementMargin per try.
  static constexpr long kCellsPerDisc = 4;
  static constexpr long kExtraCells = 64;
  static constexpr double kEnlargementMargin = 1.01;
  static constexpr int kMinPeriodicCells = 3;

  // cells_x_, cells_y_ and the grid for these discs.
  Grid choose_grid(std::span<const Eigen::Vector2d> centres, std::span<const double> radii,
                   double alert_distance, std::optional<double> period);
  // cell_of_, cell_start_ and members_ (the discs of each cell, by counting sort).
  void bin_discs(std::span<const Eigen::Vector2d> centres, const Grid& grid,
                 std::optional<double> period);
  // The pairs (a, b > a) within the alert distance in a's 3 × 3 stencil, sorted by b.
  void add_partners(int a, std::span<const Eigen::Vector2d> centres, std::span<const double> radii,
                    double alert_distance, std::optional<double> period,
                    std::vector<DiscPair>& pairs);

  int cells_x_ = 0;
  int cells_y_ = 0;
  // Workspace kept between calls, so a step allocates nothing once sizes settle.
  std::vector<int> cell_of_;
  std::vector<int> cell_start_;
  std::vector<int> members_;
  std::vector<int> next_;
  std::vector<DiscPair> partners_;
};

// The same pairs by testing all N(N − 1)/2 of them (and images −1, 0, +1 when periodic): the
// reference of the tests. Keeps every image within reach, not only the minimum one.
std::vector<DiscPair> brute_force_pairs(std::span<const Eigen::Vector2d> centres,
                                        std::span<const double> radii, double alert_distance,
                                        std::optional<double> period);

// The minimum-image shift s of b relative to a for period L (0 when not periodic).
inline int minimum_image(double x_a, double x_b, std::optional<double> period) {
  if (!period) return 0;
  return static_cast<int>(std::lround((x_a - x_b) / *period));
}

}  // namespace delassus
