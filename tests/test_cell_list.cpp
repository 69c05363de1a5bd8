// Contact detection: the cell list finds exactly the brute-force pairs (with and without a
// periodic x), refuses a period shorter than 3 cells; the persistent contact set keeps ids and
// impulses of pairs that stay, and gives new ids to pairs that come back.

#include "assembly/cell_list.hpp"
#include "assembly/contact_set.hpp"
#include "problems/scenes/disc_packing.hpp"
#include "solvers/error.hpp"

#include <catch2/catch.hpp>

#include <random>
#include <set>
#include <utility>
#include <vector>

using namespace delassus;

namespace {

struct RandomDiscs {
  std::vector<Eigen::Vector2d> centres;
  std::vector<double> radii;
};

// N discs of radii in [0.5, 1.5] scattered in [x0, x0 + width) × [0, height), overlaps allowed.
RandomDiscs random_discs(int count, double x0, double width, double height, unsigned seed) {
  std::mt19937 generator(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  RandomDiscs discs;
  for (int k = 0; k < count; ++k) {
    discs.centres.emplace_back(x0 + width * unit(generator), height * unit(generator));
    discs.radii.push_back(0.5 + unit(generator));
  }
  return discs;
}

}  // namespace

TEST_CASE("cell list pairs equal brute-force pairs on random discs", "[dynamics][cell_list]") {
  CellList cells;
  std::vector<DiscPair> pairs;
  for (unsigned seed = 1; seed <= 4; ++seed) {
    const RandomDiscs discs = random_discs(400, -3.0, 60.0, 60.0, seed);
    const double alert = 0.1 * seed;
    cells.find_pairs(discs.centres, discs.radii, alert, std::nullopt, pairs);
    const auto expected = brute_force_pairs(discs.centres, discs.radii, alert, std::nullopt);
    CHECK(expected.size() > 100);  // dense enough to test something
    CHECK(pairs == expected);
    CHECK(cells.cells_x() * cells.cells_y() > 50);  // a real grid, not one cell
  }
}

TEST_CASE("cell list with a periodic x finds pairs across the seam at their minimum image",
          "[dynamics][cell_list]") {
  CellList cells;
  std::vector<DiscPair> pairs;
  const double period = 50.0;
  for (unsigned seed = 1; seed <= 4; ++seed) {
    // Positions are not wrapped into [0, L): some lie one or two periods away.
    RandomDiscs discs = random_discs(400, 0.0, period, 50.0, seed);
    for (std::size_t k = 0; k < discs.centres.size(); k += 7)
      discs.centres[k].x() += period * static_cast<double>(static_cast<int>(k % 5) - 2);
    cells.find_pairs(discs.centres, discs.radii, 0.2, period, pairs);
    const auto expected = brute_force_pairs(discs.centres, discs.radii, 0.2, period);
    CHECK(pairs == expected);
    int across = 0;
    for (const DiscPair& pair : pairs) {
      const double dx =
          discs.centres[pair.a].x() - (discs.centres[pair.b].x() + pair.image * period);
      CHECK(std::abs(dx) <= 3.2);  // the branch vector is short: the minimum image
      const double wrapped_a =
          discs.centres[pair.a].x() - period * std::floor(discs.centres[pair.a].x() / period);
      const double wrapped_b =
          discs.centres[pair.b].x() - period * std::floor(discs.centres[pair.b].x() / period);
      across += std::abs(wrapped_a - wrapped_b) > period / 2;
    }
    CHECK(across > 0);  // some pairs straddle the seam
    // Without periodicity those straddling pairs are not found.
    cells.find_pairs(discs.centres, discs.radii, 0.2, std::nullopt, pairs);
    CHECK(pairs != expected);
  }
}

TEST_CASE("cell list refuses a period shorter than three cells", "[dynamics][cell_list]") {
  CellList cells;
  std::vector<DiscPair> pairs;
  const std::vector<Eigen::Vector2d> centres = {{0.0, 0.0}, {2.0, 0.0}};
  const std::vector<double> radii = {1.0, 1.0};
  CHECK_THROWS_WITH(cells.find_pairs(centres, radii, 0.1, 5.0, pairs),
                    Catch::Contains("shorter than 3 cells"));
  CHECK_NOTHROW(cells.find_pairs(centres, radii, 0.1, 6.5, pairs));
  // Two touching discs across the seam of L = 6.5: b's image at 5.0 − L = −1.5 is 2R from a.
  const std::vector<Eigen::Vector2d> seam = {{0.5, 0.0}, {5.0, 0.0}};
  cells.find_pairs(seam, radii, 0.1, 6.5, pairs);
  REQUIRE(pairs.size() == 1);
  CHECK(pairs[0] == DiscPair{0, 1, -1});
  CHECK_THROWS_WITH(cells.find_pairs(centres, radii, -1.0, std::nullopt, pairs),
                    Catch::Contains("alert distance"));
}

TEST_CASE("persistent contacts keep identity and impulse while the pair stays",
          "[dynamics][contact_set]") {
  ContactSet set;
  const ContactKey ab{false, 0, 1, 0}, ac{false, 0, 2, 0}, bc{false, 1, 2, 0},
      a_wall{true, 0, 0, 0};
  std::vector<ContactKey> first = {ab, ac, a_wall};
  ContactSet::Update update = set.update(first);
  CHECK(update.added == 3);
  CHECK(update.changed());
  const std::uint64_t id_ab = set.contacts()[0].id, id_wall = set.contacts()[2].id;
  set.contacts()[0].impulse = {1.5, -0.25};
  set.contacts()[2].impulse = {3.0, 0.0};

  // Same keys: nothing changes, identity and state stay.
  update = set.update(first);
  CHECK_FALSE(update.changed());
  CHECK(update.kept == 3);
  CHECK(set.contacts()[0].id == id_ab);
  CHECK(set.contacts()[0].impulse == Eigen::Vector2d(1.5, -0.25));

  // ac leaves, bc comes: ab and the wall contact keep theirs, bc starts from r = 0.
  std::vector<ContactKey> second = {ab, bc, a_wall};
  update = set.update(second);
  CHECK(update.kept == 2);
  CHECK(update.added == 1);
  CHECK(update.removed == 1);
  REQUIRE(set.size() == 3);
  CHECK(set.contacts()[0].id == id_ab);
  CHECK(set.contacts()[0].impulse == Eigen::Vector2d(1.5, -0.25));
  CHECK(set.contacts()[1].key == bc);
  CHECK(set.contacts()[1].impulse == Eigen::Vector2d::Zero());
  CHECK(set.contacts()[2].id == id_wall);
  CHECK(set.contacts()[2].impulse == Eigen::Vector2d(3.0, 0.0));

  // A pair that left and comes back is a new contact.
  update = set.update(first);
  CHECK(set.contacts()[1].key == ac);
  CHECK(set.contacts()[1].id > id_wall);

  // The same pair at another periodic image is another contact.
  std::vector<ContactKey> imaged = {ab, ContactKey{false, 0, 1, 1}};
  update = set.update(imaged);
  CHECK(set.contacts()[1].id != set.contacts()[0].id);

  std::vector<ContactKey> unsorted = {ac, ab};
  CHECK_THROWS_WITH(set.update(unsorted), Catch::Contains("sorted and unique"));
}

TEST_CASE("on a deposited packing the cell list finds the packing's own contacts",
          "[dynamics][cell_list]") {
  DiscPackingParameters parameters;
  parameters.discs = 300;
  parameters.box_width = 15.0;
  const DiscPacking packing = generate_disc_packing(parameters);
  std::vector<double> radii;
  for (const Disc& disc : packing.discs) radii.push_back(disc.radius);
  CellList cells;
  std::vector<DiscPair> pairs;
  cells.find_pairs(packing.centres, radii, packing.alert_distance, std::nullopt, pairs);
  std::set<std::pair<int, int>> found, expected;
  for (const DiscPair& pair : pairs) {
    CHECK(pair.image == 0);
    found.insert({pair.a, pair.b});
  }
  for (const PackingContact& contact : packing.contacts)
    if (!contact.against_wall)
      expected.insert(
          {std::min(contact.disc, contact.other), std::max(contact.disc, contact.other)});
  CHECK(expected.size() > 250);
  CHECK(found == expected);
}
