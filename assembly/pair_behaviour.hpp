#pragma once
// What a pair of phases does at its contacts (assembly/interaction_table.hpp gives each pair one):
// per contact and per step, the interaction law and μ of the step's contact problem, chosen from
// the contact's gap and its internal variables; after the converged solve, the new internal
// variables from the contact's velocity u = W r + q.
//
// Internal variables, as in LMGC90 (src/Core/shared/mod_tact_behav.f90: each law documents the
// meaning of `internal`): every persistent contact carries kMaxInternalVariables numbers
// (PersistentContact::internal, assembly/contact_set.hpp), zero when it enters the set, copied
// from step to step and into checkpoints; the behaviour of its pair says what they mean, and only
// it writes them. A behaviour uses the first internal_variables() of them; one that delegates to
// another (a bond that becomes a cohesive contact when it breaks) hands it the rest.
//
// A bonded contact (bonded() true) stays in the contact set at any distance, so its law is never
// cut off by the alert distance, and counts in StepRecord::bonds; a bonded contact that update()
// leaves unbonded counts in StepRecord::broken. MoreauJeanStepper::create_bonds bonds the pairs
// within a distance whose behaviour forms_bonds().
//
// Implementations: assembly/cohesive_zone_bond.hpp (the cohesive zone model of bonded pairs),
// assembly/cohesive_contact.hpp (the cohesive contact of the third body). A new behaviour is one
// such file; the stepper and the checkpoint stay as they are.

#include "assembly/body_state.hpp"
#include "assembly/contact_set.hpp"
#include "assembly/delassus_assembly.hpp"
#include "laws/interaction_law.hpp"

#include <Eigen/Core>

#include <memory>
#include <optional>
#include <span>
#include <string_view>

namespace delassus {

// One contact as the stepper sees it in a step.
struct ContactStep {
  double gap = 0.0;        // g* at the predicted configuration q + (1 − θ) h v, m
  double time_step = 0.0;  // h, s
  double theta = 0.0;      // θ of the Moreau–Jean scheme
  const ContactJacobian* jacobian = nullptr;                // the contact's row of H
  std::span<const DiscVector> velocities;                   // v of every body at the step's start
  std::shared_ptr<const InteractionLaw>* shared = nullptr;  // the pair's slot, see shared_law

  // u⁻ = H v: the relative velocity (n, t) at the start of the step.
  Eigen::Vector2d start_velocity() const;
  // The law in the pair's shared slot, made by `make` at the first contact of the step that
  // asks: one law object for all the contacts of a pair that have the same law in a step.
  template <typename Make>
  std::shared_ptr<const InteractionLaw> shared_law(Make make) const {
    if (!*shared) *shared = make();
    return *shared;
  }
};

// The law of one contact for one step.
struct LawChoice {
  std::shared_ptr<const InteractionLaw> law;  // null: Signorini–Coulomb
  double friction = 0.0;                      // μ passed with the law (it checks it)
  bool updates_state = false;                 // call update() after the solve
};

class PairBehaviour {
 public:
  virtual ~PairBehaviour() = default;
  virtual std::string_view name() const = 0;

  // How many of PersistentContact::internal it uses (≤ kMaxInternalVariables).
  virtual int internal_variables() const { return 0; }
  // Throws std::invalid_argument naming the first parameter out of range.
  virtual void validate() const {}

  // The law of a contact with internal variables `state` in this step; nullopt: Signorini–
  // Coulomb with the pair's friction (PairInteraction::friction).
  virtual std::optional<LawChoice> choose(const ContactStep& contact,
                                          std::span<const double> state) const = 0;
  // After a converged solve, for a contact whose choice had updates_state: `law` is the one
  // choose() gave, `velocity` the contact's u = W r + q.
  virtual void update(const ContactStep& contact, const InteractionLaw& law,
                      const Eigen::Vector2d& velocity, std::span<double> state) const;

  // Whether the contact is held by a bond (kept at any distance, counted as a bond).
  virtual bool bonded(std::span<const double> state) const;
  // Whether create_bonds bonds this pair, and the bond of a contact at gap `gap` with area S.
  virtual bool forms_bonds() const { return false; }
  virtual void bond(double gap, double area, std::span<double> state) const;
  // Whether `state` is one this behaviour can have made (finite values in their ranges): a
  // restored checkpoint is checked with it.
  virtual bool admissible(std::span<const double> state) const;
};

}  // namespace delassus
