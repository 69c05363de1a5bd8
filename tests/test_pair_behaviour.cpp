// A pair behaviour defined here, outside assembly/ (assembly/pair_behaviour.hpp): the stepper
// gives it each contact's gap and internal variables, uses the law and μ it chooses, keeps its
// bonded contacts at any distance, and stores what update() writes; a snapshot carries the
// internal variables to a restored stepper.

#include "assembly/moreau_jean.hpp"
#include "assembly/pair_behaviour.hpp"

#include <catch2/catch.hpp>

#include <memory>

namespace {

using namespace delassus;

// Counts the steps a contact has been solved in internal[0] and its last normal velocity in
// internal[1]; holds it (bonded) for its first kHeldSteps steps; asks Signorini–Coulomb with
// μ = 0.25 of the stepper.
class CountingBehaviour final : public PairBehaviour {
 public:
  static constexpr int kHeldSteps = 3;
  std::string_view name() const override { return "counting"; }
  int internal_variables() const override { return 2; }
  std::optional<LawChoice> choose(const ContactStep&, std::span<const double>) const override {
    return LawChoice{nullptr, 0.25, true};
  }
  void update(const ContactStep&, const InteractionLaw&, const Eigen::Vector2d& velocity,
              std::span<double> state) const override {
    state[0] += 1.0;
    state[1] = velocity.x();
  }
  bool bonded(std::span<const double> state) const override { return state[0] < kHeldSteps; }
};

// A disc leaving the floor at 1 m/s, without gravity: out of the alert distance after a step.
MoreauJeanStepper leaving_disc() {
  BodyState state;
  const int disc = state.add_disc(make_disc(0.01, 1000.0, 0.01), {0.0, 0.01});
  state.kinds[disc] = {DofKind::free, DofKind::imposed_velocity, DofKind::blocked};
  state.imposed[disc] = DiscVector(0.0, 1.0, 0.0);
  state.gravity.setZero();
  auto table = std::make_shared<InteractionTable>(1, 0.01);
  table->set(0, 0, {0.5, std::make_shared<const CountingBehaviour>()});
  MoreauJeanOptions options;
  options.time_step = 1e-3;
  options.alert_distance = 1e-4;
  options.interactions = table;
  return MoreauJeanStepper(std::move(state), {Wall{}}, options);
}

TEST_CASE("a pair behaviour of its own holds, counts and lets go of its contacts",
          "[pair_behaviour]") {
  MoreauJeanStepper stepper = leaving_disc();
  ContactSolver solver;
  solver.set_type("nsgs");
  const StepRecord first = stepper.step(solver);
  REQUIRE(first.contacts == 1);
  CHECK(first.bonds == 1);
  CHECK(stepper.last_problem()->friction()[0] == 0.25);  // the behaviour's μ, not the pair's
  CHECK(stepper.contact_set().contacts()[0].internal[0] == 1.0);
  // The disc is 1 mm away after two steps, ten alert distances: held by the behaviour.
  stepper.step(solver);
  const StepRecord third = stepper.step(solver);
  REQUIRE(third.contacts == 1);
  CHECK(third.broken == 1);  // the third update ends its hold
  CHECK(third.bonds == 0);
  const PersistentContact contact = stepper.contact_set().contacts()[0];
  CHECK(contact.internal[0] == 3.0);
  CHECK(contact.internal[1] > 0.5);  // it leaves at about 1 m/s (plus the gap's shift)

  SECTION("a snapshot carries the internal variables") {
    MoreauJeanStepper restored = leaving_disc();
    restored.restore(stepper.snapshot());
    CHECK(restored.contact_set().contacts()[0].internal == contact.internal);
  }
  SECTION("unheld, the contact leaves the set with the alert distance") {
    CHECK(stepper.step(solver).contacts == 0);
  }
}

TEST_CASE("a behaviour with more internal variables than a contact has is refused",
          "[pair_behaviour]") {
  struct Greedy final : PairBehaviour {
    std::string_view name() const override { return "greedy"; }
    int internal_variables() const override { return kMaxInternalVariables + 1; }
    std::optional<LawChoice> choose(const ContactStep&, std::span<const double>) const override {
      return std::nullopt;
    }
  };
  InteractionTable table(1, 1.0);
  CHECK_THROWS_WITH(table.set(0, 0, {0.0, std::make_shared<const Greedy>()}),
                    Catch::Contains("interaction of phases (0, 0): greedy needs 9 internal "
                                    "variables; a contact has 8"));
}

}  // namespace
