#pragma once
// The persistent contact set (DESIGN.md data flow: "persistent contact set (id, pair, law,
// internal state)"): the contacts of a scene from one step to the next. A contact is keyed by
// its pair — contactor a and contactor b at a periodic image, or contactor a and wall b (a
// contactor is a disc of a body: body_state.hpp; a plain disc is one) — and keeps its id and
// its internal state for as long as detection reports the pair within the alert distance; a
// pair that leaves and comes back is a new contact with a new id.
//
// The internal state is what the next step starts from: the last impulse r (the warm start of
// the solver), the number of steps the contact has lived, and its internal variables (a bond's
// β, δ, S: assembly/cohesive_zone_bond.hpp). A bonded pair stays in the set at any distance until
// its bond breaks (the stepper keeps its key), so a bond is never cut off by the alert distance.
//
// Keys are kept sorted (disc–disc pairs before disc–wall ones, then by a, b, image), so the
// order of contacts — hence W's block rows — depends only on which pairs are in the set, and an
// unchanged set gives the same W pattern.

#include <Eigen/Core>

#include <array>
#include <compare>
#include <cstdint>
#include <span>
#include <vector>

namespace delassus {

struct ContactKey {
  bool against_wall = false;  // b is wall index `b`, not a disc
  int a = 0;                  // a contactor
  int b = 0;                  // a contactor (a < b) or a wall
  int image = 0;              // periodic image of contactor b: x_b + image · L e_x; 0 at a wall
  auto operator<=>(const ContactKey&) const = default;
};

// The internal variables of a contact: numbers whose meaning the behaviour of its pair of phases
// documents (assembly/pair_behaviour.hpp), zero when the contact enters the set.
inline constexpr int kMaxInternalVariables = 8;
using InternalVariables = std::array<double, kMaxInternalVariables>;

struct PersistentContact {
  ContactKey key;
  std::uint64_t id = 0;                               // unique over the set's life
  Eigen::Vector2d impulse = Eigen::Vector2d::Zero();  // r = (r_n, r_t) of the last step
  int age = 0;                                        // steps solved with this contact
  InternalVariables internal{};
};

class ContactSet {
 public:
  struct Update {
    int kept = 0;
    int added = 0;
    int removed = 0;
    bool changed() const { return added != 0 || removed != 0; }
  };

  // Replaces the set by the contacts of `keys` (strictly increasing, Error otherwise): a key
  // already present keeps its entry (id, impulse, age), a new key gets a new id and r = 0.
  // Linear in the sizes (one merge of two sorted sequences).
  Update update(std::span<const ContactKey> keys);

  // Replaces the set by `contacts` (a checkpoint's, assembly/moreau_jean.hpp StepperSnapshot),
  // with `next_id` the id the next new contact gets. Throws Error unless the keys are strictly
  // increasing and every id is below `next_id` (so no id is ever given twice).
  void restore(std::vector<PersistentContact> contacts, std::uint64_t next_id);

  std::span<PersistentContact> contacts() { return contacts_; }
  std::span<const PersistentContact> contacts() const { return contacts_; }
  int size() const { return static_cast<int>(contacts_.size()); }
  std::uint64_t next_id() const { return next_id_; }

 private:
  std::vector<PersistentContact> contacts_;
  std::vector<PersistentContact> previous_;  // workspace of update
  std::uint64_t next_id_ = 0;
};

}  // namespace delassus
