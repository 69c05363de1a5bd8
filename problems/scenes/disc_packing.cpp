#include "problems/scenes/disc_packing.hpp"

#include "assembly/cell_list.hpp"
#include "solvers/error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>
#include <random>
#include <sstream>
#include <string>
#include <tuple>

namespace delassus {

namespace {

constexpr double kHalfPi = 0.5 * std::numbers::pi;

void check_parameters(const DiscPackingParameters& p) {
  const auto positive = [](double value) { return std::isfinite(value) && value > 0.0; };
  const auto non_negative = [](double value) { return std::isfinite(value) && value >= 0.0; };
  const auto fail = [](const std::string& what) { throw Error("disc packing parameter " + what); };
  if (p.discs < 1) fail("discs = " + std::to_string(p.discs) + " must be at least 1");
  if (!positive(p.mean_radius)) fail("mean_radius must be positive");
  if (!(non_negative(p.polydispersity) && p.polydispersity < 1.0))
    fail("polydispersity = " + std::to_string(p.polydispersity) + " must be in [0, 1)");
  if (!positive(p.density)) fail("density must be positive");
  if (!positive(p.depth)) fail("depth must be positive");
  if (!non_negative(p.friction)) fail("friction must be finite and >= 0");
  if (!positive(p.time_step)) fail("time_step must be positive");
  if (!non_negative(p.gravity)) fail("gravity must be finite and >= 0");
  if (!non_negative(p.top_load)) fail("top_load must be finite and >= 0");
  if (!non_negative(p.alert_distance)) fail("alert_distance must be finite and >= 0");
  if (!(std::isfinite(p.box_width) && p.box_width >= 1.0 + p.polydispersity))
    fail("box_width = " + std::to_string(p.box_width) +
         " mean diameters must hold the largest disc (>= 1 + polydispersity)");
  if (p.periodic) {
    // The stepper's cell list needs 3 cells of (max diameter + alert distance) across L.
    const double period = 2.0 * p.box_width;  // in R̄
    const double cell = 2.0 * (1.0 + p.polydispersity) + p.alert_distance;
    if (std::floor(period / cell) < 3.0)
      fail("box_width = " + std::to_string(p.box_width) +
           " mean diameters is too short a period: a periodic packing needs >= 3 (1 + "
           "polydispersity) + 1.5 alert_distance = " +
           std::to_string(1.5 * cell) + " (3 cells of max diameter + alert distance)");
  }
}

// Uniform in [0, 1) from the top 53 bits: std::mt19937_64's output is fixed by the standard,
// std::uniform_real_distribution's is not, so this keeps packings equal across libraries.
class UniformStream {
 public:
  explicit UniformStream(std::uint64_t seed) : engine_(seed) {}
  double next() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }

 private:
  std::mt19937_64 engine_;
};

// A placed disc as an obstacle: disc k at its image x_k + image · L (image 0 in a box).
struct Obstacle {
  int disc = -1;  // −1: none (the floor, or still falling)
  int image = 0;
  bool operator==(const Obstacle&) const = default;
};

// Placed discs, binned in vertical columns so a falling or rolling disc only looks at its
// neighbourhood. (A generation-time helper, not the scene's cell list.) When periodic, the
// columns tile [0, L) (each at least a max diameter wide) and a query range that crosses the
// seam visits the columns beyond it at the image that lies in the range, so the moving disc
// keeps one continuous abscissa and meets its neighbours across the seam where they are.
class Deposition {
 public:
  Deposition(double width, double max_radius, std::size_t capacity, bool periodic)
      : width_(width),
        max_radius_(max_radius),
        periodic_(periodic),
        column_width_(periodic ? width / std::max(1.0, std::floor(width / (2.0 * max_radius)))
                               : 2.0 * max_radius),
        columns_(
            static_cast<std::size_t>(std::max(1.0, periodic ? std::round(width / column_width_)
                                                            : std::ceil(width / column_width_)))) {
    centres_.reserve(capacity);
    radii_.reserve(capacity);
  }

  const std::vector<Eigen::Vector2d>& centres() const { return centres_; }

  // Drops a disc of radius r at abscissa x, lets it come to rest, and places it there.
  void drop(double x, double r) {
    Eigen::Vector2d p(x, top_ + 2.0 * r);
    Obstacle support;  // the disc rolled on; none while falling
    Obstacle left;     // the disc just rolled off, which a vertical fall only grazes
    constexpr int kMaxMoves = 10000;
    for (int move = 0; move < kMaxMoves; ++move) {
      if (support.disc < 0) {
        support = fall(p, r, left);
        if (support.disc < 0) return place(p, r);  // on the floor
        continue;
      }
      const Roll roll = roll_on(support, p, r);
      p = roll.point;
      switch (roll.end) {
        case RollEnd::floor:
        case RollEnd::wall:
          return place(p, r);
        case RollEnd::fall_off:
          left = support;
          support = Obstacle{};
          break;
        case RollEnd::disc: {
          // Entering the second disc while moving towards +s means the upward vertical lies in
          // the cone of the two normals iff the second centre is ahead of or below the disc's.
          const double s = p.x() >= centre(support).x() ? 1.0 : -1.0;
          if (s * (p.x() - centre(roll.disc).x()) <= 0.0) return place(p, r);
          support = roll.disc;
          break;
        }
      }
    }
    throw Error("disc packing: disc " + std::to_string(centres_.size()) +
                " did not come to rest after " + std::to_string(kMaxMoves) + " moves");
  }

 private:
  enum class RollEnd { fall_off, floor, wall, disc };
  struct Roll {
    RollEnd end;
    Eigen::Vector2d point;
    Obstacle disc;  // the disc touched, for RollEnd::disc
  };

  // The centre of an obstacle at its image (in a box, the centre itself, bit for bit).
  Eigen::Vector2d centre(const Obstacle& obstacle) const {
    if (!periodic_) return centres_[obstacle.disc];
    return centres_[obstacle.disc] + Eigen::Vector2d(obstacle.image * width_, 0.0);
  }

  // Calls visit(obstacle) for every placed disc whose centre abscissa (at the image visited)
  // may lie in [low, high].
  template <typename Visit>
  void for_each_near(double low, double high, Visit visit) const {
    const auto columns = static_cast<long>(columns_.size());
    if (periodic_) {
      const auto first = static_cast<long>(std::floor(low / column_width_));
      const auto last = static_cast<long>(std::floor(high / column_width_));
      for (long c = first; c <= last; ++c) {
        const long wrapped = ((c % columns) + columns) % columns;
        const auto image = static_cast<int>((c - wrapped) / columns);
        for (const int k : columns_[wrapped]) visit(Obstacle{k, image});
      }
      return;
    }
    const auto column = [this, columns](double x) {
      return std::clamp(static_cast<long>(std::floor(x / column_width_)), 0L, columns - 1);
    };
    for (long c = column(low); c <= column(high); ++c)
      for (const int k : columns_[c]) visit(Obstacle{k, 0});
  }

  // Falls vertically from p (never past the floor); returns the disc it lands on, or −1 for
  // the floor. Obstacles touching p within rounding count as hit, so none is tunnelled through.
  Obstacle fall(Eigen::Vector2d& p, double r, const Obstacle& ignored) const {
    const double tolerance = 1e-9 * r;
    double landing = r;
    Obstacle hit;
    for_each_near(p.x() - r - max_radius_, p.x() + r + max_radius_, [&](const Obstacle& k) {
      if (k == ignored) return;
      const Eigen::Vector2d c = centre(k);
      const double dx = p.x() - c.x();
      const double reach = r + radii_[k.disc];
      if (dx * dx >= reach * reach) return;
      const double y = c.y() + std::sqrt(reach * reach - dx * dx);
      if (y <= p.y() + tolerance && y > landing) {
        landing = y;
        hit = k;
      }
    });
    p.y() = landing;
    return hit;
  }

  // Rolls from p on disc j, away from its top (towards s = sign(p_x − x_j)), to the first event.
  // The centre follows x_j + D (s sin φ, cos φ), D = r + R_j, φ from φ0 up to π/2.
  Roll roll_on(const Obstacle& j, const Eigen::Vector2d& p, double r) const {
    const Eigen::Vector2d c = centre(j);
    const double reach = r + radii_[j.disc];
    const double s = p.x() >= c.x() ? 1.0 : -1.0;
    const double phi0 = std::atan2(s * (p.x() - c.x()), p.y() - c.y());
    if (phi0 >= kHalfPi) return {RollEnd::fall_off, p, {}};  // already level with the centre
    constexpr double kAngleTolerance = 1e-12;
    const double earliest = phi0 - kAngleTolerance;
    Roll best{RollEnd::fall_off, Eigen::Vector2d(c.x() + s * reach, c.y()), {}};
    double best_phi = kHalfPi;

    if (r >= c.y()) {  // the arc reaches down to y = r
      const double phi = std::acos(std::min(1.0, (r - c.y()) / reach));
      if (phi >= earliest && phi < best_phi) {
        best_phi = phi;
        const double dy = r - c.y();
        best = {RollEnd::floor,
                Eigen::Vector2d(c.x() + s * std::sqrt(std::max(0.0, reach * reach - dy * dy)), r),
                {}};
      }
    }
    if (!periodic_) {
      const double wall_x = s > 0.0 ? width_ - r : r;
      const double sine = s * (wall_x - c.x()) / reach;
      if (sine <= 1.0) {
        const double phi = std::asin(std::max(-1.0, sine));
        if (phi >= earliest && phi < best_phi) {
          best_phi = phi;
          const double dx = wall_x - c.x();
          best = {
              RollEnd::wall,
              Eigen::Vector2d(wall_x, c.y() + std::sqrt(std::max(0.0, reach * reach - dx * dx))),
              {}};
        }
      }
    }
    const double span = reach + r + max_radius_;
    for_each_near(c.x() - span, c.x() + span, [&](const Obstacle& k) {
      if (k == j) return;
      const Eigen::Vector2d centre_k = centre(k);
      const Eigen::Vector2d to_k = centre_k - c;
      const double distance = to_k.norm();
      const double other_reach = r + radii_[k.disc];
      if (distance >= reach + other_reach || distance <= std::abs(reach - other_reach)) return;
      // Intersections of the circles |x − c| = D and |x − x_k| = r + R_k.
      const double along =
          (reach * reach - other_reach * other_reach + distance * distance) / (2.0 * distance);
      const double across = std::sqrt(std::max(0.0, reach * reach - along * along));
      const Eigen::Vector2d e = to_k / distance;
      const Eigen::Vector2d e_perp(-e.y(), e.x());
      for (const double side : {-1.0, 1.0}) {
        const Eigen::Vector2d q = c + along * e + side * across * e_perp;
        const double phi = std::atan2(s * (q.x() - c.x()), q.y() - c.y());
        if (phi < earliest || phi >= best_phi) continue;
        // Only where the motion enters disc k; where it leaves k (the disc just rolled off),
        // it is no obstacle.
        const Eigen::Vector2d motion(s * std::cos(phi), -std::sin(phi));
        if (motion.dot(q - centre_k) >= 0.0) continue;
        best_phi = phi;
        best = {RollEnd::disc, q, k};
      }
    });
    return best;
  }

  void place(Eigen::Vector2d p, double r) {
    if (periodic_) {
      p.x() -= width_ * std::floor(p.x() / width_);
      if (!(p.x() < width_)) p.x() = 0.0;  // rounding can give exactly L
    }
    const auto index = static_cast<int>(centres_.size());
    centres_.push_back(p);
    radii_.push_back(r);
    const auto last = static_cast<long>(columns_.size()) - 1;
    const long c = std::clamp(static_cast<long>(std::floor(p.x() / column_width_)), 0L, last);
    columns_[c].push_back(index);
    top_ = std::max(top_, p.y() + r);
  }

  double width_;
  double max_radius_;
  bool periodic_;
  double column_width_;
  std::vector<std::vector<int>> columns_;
  std::vector<Eigen::Vector2d> centres_;
  std::vector<double> radii_;
  double top_ = 0.0;
};

// Orders contacts by body a, walls before discs, then body b and image.
void sort_contacts(std::vector<PackingContact>& contacts) {
  std::sort(contacts.begin(), contacts.end(), [](const PackingContact& a, const PackingContact& b) {
    return std::make_tuple(a.disc, !a.against_wall, a.other, a.image) <
           std::make_tuple(b.disc, !b.against_wall, b.other, b.image);
  });
}

// Every pair with a gap below the alert distance of a periodic packing: the cell list of the
// stepper (minimum image), kept to the strict "below" of the box variant.
std::vector<PackingContact> detect_periodic_contacts(const DiscPacking& packing) {
  const auto count = static_cast<int>(packing.discs.size());
  std::vector<double> radii(packing.discs.size());
  for (int k = 0; k < count; ++k) radii[k] = packing.discs[k].radius;
  std::vector<PackingContact> contacts;
  for (int i = 0; i < count; ++i)
    for (int w = 0; w < static_cast<int>(packing.walls.size()); ++w) {
      const Wall& wall = packing.walls[w];
      if ((packing.centres[i] - wall.point).dot(wall.normal) - radii[i] < packing.alert_distance)
        contacts.push_back({i, w, true, 0});
    }
  CellList cells;
  std::vector<DiscPair> pairs;
  cells.find_pairs(packing.centres, radii, packing.alert_distance, packing.period, pairs);
  for (const DiscPair& pair : pairs) {
    // The cell list sees b at x_b + s L from a; seen from b (the later deposited, body a of
    // the contact), a is at x_a − s L.
    Eigen::Vector2d branch = packing.centres[pair.b] - packing.centres[pair.a];
    branch.x() += pair.image * *packing.period;
    if (branch.norm() - radii[pair.a] - radii[pair.b] < packing.alert_distance)
      contacts.push_back({pair.b, pair.a, false, -pair.image});
  }
  sort_contacts(contacts);
  return contacts;
}

// Every pair with a gap below `alert`, by sort and sweep along x.
std::vector<PackingContact> detect_contacts(const DiscPacking& packing) {
  const auto count = static_cast<int>(packing.discs.size());
  const double alert = packing.alert_distance;
  double max_radius = 0.0;
  for (const Disc& disc : packing.discs) max_radius = std::max(max_radius, disc.radius);
  std::vector<int> order(count);
  for (int i = 0; i < count; ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](int i, int j) {
    return std::tie(packing.centres[i].x(), i) < std::tie(packing.centres[j].x(), j);
  });

  std::vector<PackingContact> contacts;
  for (int i = 0; i < count; ++i) {
    const Eigen::Vector2d& x = packing.centres[i];
    const double r = packing.discs[i].radius;
    for (int w = 0; w < static_cast<int>(packing.walls.size()); ++w) {
      const Wall& wall = packing.walls[w];
      if ((x - wall.point).dot(wall.normal) - r < alert) contacts.push_back({i, w, true, 0});
    }
  }
  for (int u = 0; u < count; ++u) {
    const int i = order[u];
    const double reach = packing.discs[i].radius + max_radius + alert;
    for (int v = u + 1; v < count; ++v) {
      const int j = order[v];
      if (packing.centres[j].x() - packing.centres[i].x() > reach) break;
      const double gap = (packing.centres[i] - packing.centres[j]).norm() -
                         packing.discs[i].radius - packing.discs[j].radius;
      if (gap < alert) contacts.push_back({std::max(i, j), std::min(i, j), false, 0});
    }
  }
  sort_contacts(contacts);
  return contacts;
}

}  // namespace

DiscPacking generate_disc_packing(const DiscPackingParameters& parameters) {
  check_parameters(parameters);
  const double mean = parameters.mean_radius;
  const double spread = parameters.polydispersity * mean;
  DiscPacking packing;
  packing.box_width = parameters.box_width * 2.0 * mean;
  packing.alert_distance = parameters.alert_distance * mean;
  packing.walls = {Wall{Eigen::Vector2d::Zero(), Eigen::Vector2d::UnitY()}};
  if (parameters.periodic)
    packing.period = packing.box_width;
  else
    packing.walls.insert(
        packing.walls.end(),
        {Wall{Eigen::Vector2d::Zero(), Eigen::Vector2d::UnitX()},
         Wall{Eigen::Vector2d(packing.box_width, 0.0), -Eigen::Vector2d::UnitX()}});

  UniformStream uniform(parameters.seed);
  Deposition deposition(packing.box_width, mean + spread,
                        static_cast<std::size_t>(parameters.discs), parameters.periodic);
  packing.discs.reserve(static_cast<std::size_t>(parameters.discs));
  for (int k = 0; k < parameters.discs; ++k) {
    const double radius = mean + spread * (2.0 * uniform.next() - 1.0);
    const double u = uniform.next();
    const double x = parameters.periodic ? packing.box_width * u
                                         : radius + (packing.box_width - 2.0 * radius) * u;
    deposition.drop(x, radius);
    packing.discs.push_back(make_disc(radius, parameters.density, parameters.depth));
  }
  packing.centres = deposition.centres();
  packing.contacts =
      parameters.periodic ? detect_periodic_contacts(packing) : detect_contacts(packing);
  return packing;
}

std::vector<ContactKinematics> packing_contact_kinematics(const DiscPacking& packing) {
  std::vector<ContactKinematics> kinematics;
  kinematics.reserve(packing.contacts.size());
  for (const PackingContact& contact : packing.contacts) {
    const Eigen::Vector2d& x = packing.centres[contact.disc];
    const double r = packing.discs[contact.disc].radius;
    if (contact.against_wall) {
      kinematics.push_back(disc_wall_kinematics(x, r, packing.walls[contact.other]));
      continue;
    }
    // Across the seam b is taken at its image, so the frame and b's lever arm are those of
    // the minimum-image pair (as in the stepper, assembly/moreau_jean.cpp).
    Eigen::Vector2d other = packing.centres[contact.other];
    if (packing.period) other.x() += contact.image * *packing.period;
    kinematics.push_back(disc_disc_kinematics(x, r, other, packing.discs[contact.other].radius));
  }
  return kinematics;
}

std::vector<ContactJacobian> packing_contact_jacobians(
    const DiscPacking& packing, const std::vector<ContactKinematics>& kinematics) {
  if (kinematics.size() != packing.contacts.size())
    throw Error("the packing has " + std::to_string(packing.contacts.size()) +
                " contacts; kinematics were given for " + std::to_string(kinematics.size()));
  std::vector<ContactJacobian> jacobians(packing.contacts.size());
  for (std::size_t alpha = 0; alpha < jacobians.size(); ++alpha) {
    const PackingContact& contact = packing.contacts[alpha];
    jacobians[alpha].body_a = contact.disc;
    jacobians[alpha].body_b = contact.against_wall ? kFixedBody : contact.other;
    jacobians[alpha].block_a = kinematics[alpha].block_a;
    jacobians[alpha].block_b = kinematics[alpha].block_b;
  }
  return jacobians;
}

std::vector<int> packing_top_layer(const DiscPacking& packing,
                                   const DiscPackingParameters& parameters) {
  const double step = 0.5 * parameters.mean_radius;
  const auto samples = static_cast<int>(std::ceil(packing.box_width / step));
  std::vector<int> layer;
  for (int i = 0; i < samples; ++i) {
    const double x = std::min((i + 0.5) * step, packing.box_width);
    double highest = -std::numeric_limits<double>::infinity();
    int top = -1;
    for (std::size_t k = 0; k < packing.discs.size(); ++k) {
      double dx = x - packing.centres[k].x();
      if (packing.period) dx -= *packing.period * std::round(dx / *packing.period);
      const double r = packing.discs[k].radius;
      if (dx * dx >= r * r) continue;
      const double y = packing.centres[k].y() + std::sqrt(r * r - dx * dx);
      if (y > highest) {
        highest = y;
        top = static_cast<int>(k);
      }
    }
    if (top >= 0) layer.push_back(top);
  }
  std::sort(layer.begin(), layer.end());
  layer.erase(std::unique(layer.begin(), layer.end()), layer.end());
  return layer;
}

std::vector<DiscVector> packing_external_forces(const DiscPacking& packing,
                                                const DiscPackingParameters& parameters) {
  std::vector<DiscVector> forces(packing.discs.size(), DiscVector::Zero());
  double weight = 0.0;
  for (std::size_t k = 0; k < packing.discs.size(); ++k) {
    forces[k].y() = -packing.discs[k].mass * parameters.gravity;
    weight += packing.discs[k].mass * parameters.gravity;
  }
  const std::vector<int> layer = packing_top_layer(packing, parameters);
  if (!layer.empty()) {
    const double share = parameters.top_load * weight / static_cast<double>(layer.size());
    for (const int k : layer) forces[k].y() -= share;
  }
  return forces;
}

std::vector<DiscVector> packing_free_velocities(const DiscPacking& packing,
                                                const DiscPackingParameters& parameters) {
  std::vector<DiscVector> velocities = packing_external_forces(packing, parameters);
  for (std::size_t k = 0; k < velocities.size(); ++k)
    velocities[k] =
        parameters.time_step * packing.discs[k].inverse_mass().cwiseProduct(velocities[k]);
  return velocities;
}

ContactProblem assemble_packing_problem(const DiscPacking& packing,
                                        const DiscPackingParameters& parameters) {
  check_parameters(parameters);
  const std::vector<ContactKinematics> kinematics = packing_contact_kinematics(packing);
  const std::vector<ContactJacobian> jacobians = packing_contact_jacobians(packing, kinematics);
  std::vector<DiscVector> inverse_masses;
  inverse_masses.reserve(packing.discs.size());
  for (const Disc& disc : packing.discs) inverse_masses.push_back(disc.inverse_mass());
  std::vector<double> gaps;
  gaps.reserve(kinematics.size());
  for (const ContactKinematics& contact : kinematics) gaps.push_back(contact.gap);

  OwnedMat delassus = assemble_delassus(inverse_masses, jacobians);
  OwnedVec free_velocity = assemble_contact_free_velocity(
      jacobians, gaps, packing_free_velocities(packing, parameters), parameters.time_step);
  ContactProblem problem(2, std::move(delassus), std::move(free_velocity),
                         std::vector<double>(jacobians.size(), parameters.friction));

  std::size_t wall_contacts = 0;
  for (const PackingContact& contact : packing.contacts) wall_contacts += contact.against_wall;
  const std::size_t loaded = packing_top_layer(packing, parameters).size();
  std::ostringstream title, description;
  title << "2D disc packing: " << packing.discs.size() << " discs, " << packing.contacts.size()
        << " contacts (seed " << parameters.seed << ")";
  description << "Sequential deposition (drop and roll) of " << packing.discs.size()
              << " discs of radius " << parameters.mean_radius << " m +/- "
              << 100.0 * parameters.polydispersity << " % (uniform), depth " << parameters.depth
              << " m, density " << parameters.density << " kg/m^3, "
              << (packing.period ? "periodic in x of period " : "in a box of width ")
              << packing.box_width
              << (packing.period ? " m (floor only). " : " m (floor and two side walls). ")
              << "At rest, under gravity " << parameters.gravity
              << " m/s^2 and an extra downward load of " << parameters.top_load
              << " packing weights shared by the " << loaded << " discs of the top layer. "
              << packing.contacts.size() << " contacts (" << wall_contacts
              << " with walls) within an alert distance of " << packing.alert_distance
              << " m; mu = " << parameters.friction
              << "; one Moreau-Jean step h = " << parameters.time_step
              << " s. SI units: r in N s, u in m/s.";
  problem.title = title.str();
  problem.description = description.str();
  problem.math_info =
      "u = W r + q, W = H M^-1 H^T, q = H v_free + max(g,0)/h e_n, v_free = v + h M^-1 F_ext; "
      "2D Signorini-Coulomb per contact, (n, t) with n from body b to body a, t = (-n_y, n_x)";
  return problem;
}

ContactProblem make_disc_packing_problem(const DiscPackingParameters& parameters) {
  return assemble_packing_problem(generate_disc_packing(parameters), parameters);
}

BodyState packing_body_state(const DiscPacking& packing, double gravity, bool top_down) {
  std::vector<int> order(packing.discs.size());
  std::iota(order.begin(), order.end(), 0);
  if (top_down)
    std::stable_sort(order.begin(), order.end(),
                     [&](int i, int j) { return packing.centres[i].y() > packing.centres[j].y(); });
  BodyState state;
  state.gravity = {0.0, -gravity};
  for (const int k : order) state.add_disc(packing.discs[k], packing.centres[k]);
  return state;
}

}  // namespace delassus
