#include "assembly/cell_list.hpp"

#include "solvers/error.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace delassus {

namespace {

double surface_distance(const Eigen::Vector2d& centre_a, double radius_a,
                        const Eigen::Vector2d& centre_b, double radius_b, int image,
                        std::optional<double> period) {
  Eigen::Vector2d branch = centre_a - centre_b;
  if (period) branch.x() -= image * *period;
  return branch.norm() - radius_a - radius_b;
}

void check_input(std::span<const Eigen::Vector2d> centres, std::span<const double> radii,
                 double alert_distance, std::optional<double> period) {
  if (centres.size() != radii.size())
    throw Error("cell list: " + std::to_string(centres.size()) + " centres but " +
                std::to_string(radii.size()) + " radii");
  if (!(alert_distance >= 0.0) || !std::isfinite(alert_distance))
    throw Error("cell list: the alert distance " + std::to_string(alert_distance) +
                " must be finite and >= 0");
  if (period && (!(*period > 0.0) || !std::isfinite(*period)))
    throw Error("cell list: the period " + std::to_string(*period) + " must be positive");
  for (std::size_t k = 0; k < centres.size(); ++k)
    if (!centres[k].allFinite() || !(radii[k] > 0.0) || !std::isfinite(radii[k]))
      throw Error("cell list: disc " + std::to_string(k) +
                  " has a non-finite centre or a radius that is not positive");
}

}  // namespace

void CellList::find_pairs(std::span<const Eigen::Vector2d> centres, std::span<const double> radii,
                          double alert_distance, std::optional<double> period,
                          std::vector<DiscPair>& pairs) {
  check_input(centres, radii, alert_distance, period);
  pairs.clear();
  if (centres.empty()) return;
  const Grid grid = choose_grid(centres, radii, alert_distance, period);
  bin_discs(centres, grid, period);
  for (int a = 0; a < static_cast<int>(centres.size()); ++a)
    add_partners(a, centres, radii, alert_distance, period, pairs);
}

CellList::Grid CellList::choose_grid(std::span<const Eigen::Vector2d> centres,
                                     std::span<const double> radii, double alert_distance,
                                     std::optional<double> period) {
  const auto count = static_cast<long>(centres.size());
  double max_radius = 0.0;
  Eigen::Vector2d low = centres[0], high = centres[0];
  for (long k = 0; k < count; ++k) {
    max_radius = std::max(max_radius, radii[k]);
    low = low.cwiseMin(centres[k]);
    high = high.cwiseMax(centres[k]);
  }
  const double minimum_cell = 2.0 * max_radius + alert_distance;
  double cell = minimum_cell;
  const double span_y = high.y() - low.y();
  const double span_x = period ? *period : high.x() - low.x();
  const long max_cells = kCellsPerDisc * count + kExtraCells;
  for (;;) {
    const long nx = period ? static_cast<long>(std::floor(*period / cell))
                           : static_cast<long>(std::floor(span_x / cell)) + 1;
    const long ny = static_cast<long>(std::floor(span_y / cell)) + 1;
    if (period && nx < kMinPeriodicCells) {
      if (cell == minimum_cell)
        throw Error("cell list: the period L = " + std::to_string(*period) +
                    " is shorter than 3 cells of max diameter + alert distance = " +
                    std::to_string(minimum_cell));
      // Enlarging for sparsity must not drop below 3 cells across the period.
      cells_x_ = kMinPeriodicCells;
      cells_y_ = static_cast<int>(std::floor(span_y / cell)) + 1;
      break;
    }
    if (nx * ny <= max_cells) {
      cells_x_ = static_cast<int>(nx);
      cells_y_ = static_cast<int>(ny);
      break;
    }
    // A little over the ratio, so that the next try fits rather than missing by rounding.
    cell *= std::sqrt(static_cast<double>(nx * ny) / static_cast<double>(max_cells)) *
            kEnlargementMargin;
  }
  return {low, cell, period ? *period / cells_x_ : cell};
}

void CellList::bin_discs(std::span<const Eigen::Vector2d> centres, const Grid& grid,
                         std::optional<double> period) {
  // Binned abscissa: x modulo L when periodic, so the grid spans [0, L).
  const auto binned_x = [&](double x) {
    if (!period) return x - grid.low.x();
    const double wrapped = x - *period * std::floor(x / *period);
    return wrapped < *period ? wrapped : 0.0;  // rounding can give exactly L
  };
  // Counting sort of the discs into cells.
  const int count = static_cast<int>(centres.size());
  const int cells = cells_x_ * cells_y_;
  cell_of_.resize(count);
  cell_start_.assign(static_cast<std::size_t>(cells) + 1, 0);
  for (int k = 0; k < count; ++k) {
    const int ix =
        std::min(cells_x_ - 1, static_cast<int>(binned_x(centres[k].x()) / grid.width_x));
    const int iy =
        std::min(cells_y_ - 1, static_cast<int>((centres[k].y() - grid.low.y()) / grid.cell));
    cell_of_[k] = iy * cells_x_ + ix;
    ++cell_start_[cell_of_[k] + 1];
  }
  for (int c = 0; c < cells; ++c) cell_start_[c + 1] += cell_start_[c];
  members_.resize(count);
  next_.assign(cell_start_.begin(), cell_start_.end() - 1);
  for (int k = 0; k < count; ++k) members_[next_[cell_of_[k]]++] = k;
}

void CellList::add_partners(int a, std::span<const Eigen::Vector2d> centres,
                            std::span<const double> radii, double alert_distance,
                            std::optional<double> period, std::vector<DiscPair>& pairs) {
  partners_.clear();
  const int ix = cell_of_[a] % cells_x_;
  const int iy = cell_of_[a] / cells_x_;
  for (int dy = -1; dy <= 1; ++dy) {
    const int jy = iy + dy;
    if (jy < 0 || jy >= cells_y_) continue;
    for (int dx = -1; dx <= 1; ++dx) {
      int jx = ix + dx;
      if (period)
        jx = (jx + cells_x_) % cells_x_;
      else if (jx < 0 || jx >= cells_x_)
        continue;
      const int neighbour = jy * cells_x_ + jx;
      for (int m = cell_start_[neighbour]; m < cell_start_[neighbour + 1]; ++m) {
        const int b = members_[m];
        if (b <= a) continue;
        const int image = minimum_image(centres[a].x(), centres[b].x(), period);
        if (surface_distance(centres[a], radii[a], centres[b], radii[b], image, period) <=
            alert_distance)
          partners_.push_back({a, b, image});
      }
    }
  }
  std::sort(partners_.begin(), partners_.end(),
            [](const DiscPair& x, const DiscPair& y) { return x.b < y.b; });
  pairs.insert(pairs.end(), partners_.begin(), partners_.end());
}

std::vector<DiscPair> brute_force_pairs(std::span<const Eigen::Vector2d> centres,
                                        std::span<const double> radii, double alert_distance,
                                        std::optional<double> period) {
  check_input(centres, radii, alert_distance, period);
  std::vector<DiscPair> pairs;
  const int count = static_cast<int>(centres.size());
  for (int a = 0; a < count; ++a)
    for (int b = a + 1; b < count; ++b)
      // Every image next to the minimum one, so that a second image within reach (which the
      // cell list rules out by its 3-cell minimum) would show up as a difference.
      for (int offset = period ? -1 : 0; offset <= (period ? 1 : 0); ++offset) {
        const int shift = offset + minimum_image(centres[a].x(), centres[b].x(), period);
        if (surface_distance(centres[a], radii[a], centres[b], radii[b], shift, period) <=
            alert_distance)
          pairs.push_back({a, b, shift});
      }
  return pairs;
}

}  // namespace delassus
