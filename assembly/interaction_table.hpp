#pragma once
// The interaction laws of a scene, chosen per pair of phases (DESIGN.md "persistent contact set
// (id, pair, law, internal state)"; paper §2.2 and Table 1): every contactor and every wall has
// a phase (an index: matrix, inclusion, upper body, …), and an unordered pair of phases gets
//   - friction: μ of Signorini–Coulomb between them (laws/signorini_coulomb_2d.hpp), for the
//     contacts its behaviour leaves to Signorini–Coulomb;
//   - behaviour (optional): what the pair does at its contacts (assembly/pair_behaviour.hpp):
//     e.g. a cohesive zone bond (assembly/cohesive_zone_bond.hpp), a cohesive contact
//     (assembly/cohesive_contact.hpp), or a bond that leaves a cohesive contact when it breaks.
// Pairs not set get the default entry (Signorini–Coulomb with the default μ, no behaviour).
//
// The bond's area S (DESIGN.md, law 3): LMGC90's 2D choice, the effective radius
// R_a R_b / (R_a + R_b), times the out-of-plane depth t; against a wall (R_b → ∞) it is R_a t.

#include "assembly/pair_behaviour.hpp"
// The behaviours of this project, for the scenes that build tables from them.
#include "assembly/cohesive_contact.hpp"
#include "assembly/cohesive_zone_bond.hpp"

#include <memory>
#include <vector>

namespace delassus {

struct PairInteraction {
  double friction = 0.0;
  std::shared_ptr<const PairBehaviour> behaviour;  // null: Signorini–Coulomb everywhere
};

class InteractionTable {
 public:
  // `phases` phases (0 .. phases − 1), every pair set to `default_pair`; `depth` is t for bond
  // areas. Throws Error for phases < 1 or a depth that is not positive and finite.
  InteractionTable(int phases, double depth, PairInteraction default_pair = {});

  int phases() const { return phases_; }
  double depth() const { return depth_; }

  // Sets the pair (a, b) = (b, a). Throws Error for a phase out of range, parameters the
  // behaviour refuses (naming the pair and the parameter) or a behaviour with more internal
  // variables than a contact has.
  void set(int phase_a, int phase_b, const PairInteraction& interaction);
  const PairInteraction& get(int phase_a, int phase_b) const {
    return pairs_[index(phase_a, phase_b)];
  }
  // The pair's index in 0 .. phases² − 1 (for per-pair caches).
  int index(int phase_a, int phase_b) const { return phase_a * phases_ + phase_b; }

  // S = t R_a R_b / (R_a + R_b); `radius_b` = 0 means a wall (S = t R_a).
  double bond_area(double radius_a, double radius_b) const;

 private:
  int phases_;
  double depth_;
  std::vector<PairInteraction> pairs_;  // phases × phases, symmetric
};

}  // namespace delassus
