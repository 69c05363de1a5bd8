#include "assembly/contact_set.hpp"

#include "solvers/error.hpp"

#include <string>

namespace delassus {

ContactSet::Update ContactSet::update(std::span<const ContactKey> keys) {
  for (std::size_t k = 1; k < keys.size(); ++k)
    if (!(keys[k - 1] < keys[k]))
      throw Error("contact set: key " + std::to_string(k) +
                  " is not after the previous one; keys must be sorted and unique");
  previous_.swap(contacts_);
  contacts_.clear();
  contacts_.reserve(keys.size());
  Update update;
  std::size_t old = 0;
  for (const ContactKey& key : keys) {
    while (old < previous_.size() && previous_[old].key < key) {
      ++old;
      ++update.removed;
    }
    if (old < previous_.size() && previous_[old].key == key) {
      contacts_.push_back(previous_[old++]);
      ++update.kept;
    } else {
      PersistentContact contact;
      contact.key = key;
      contact.id = next_id_++;
      contacts_.push_back(contact);
      ++update.added;
    }
  }
  update.removed += static_cast<int>(previous_.size() - old);
  return update;
}

void ContactSet::restore(std::vector<PersistentContact> contacts, std::uint64_t next_id) {
  for (std::size_t k = 0; k < contacts.size(); ++k) {
    if (k > 0 && !(contacts[k - 1].key < contacts[k].key))
      throw Error("contact set: restored contact " + std::to_string(k) +
                  " is not after the previous one; keys must be sorted and unique");
    if (contacts[k].id >= next_id)
      throw Error("contact set: restored contact " + std::to_string(k) + " has id " +
                  std::to_string(contacts[k].id) + ", not below the next id " +
                  std::to_string(next_id));
  }
  contacts_ = std::move(contacts);
  previous_.clear();
  next_id_ = next_id;
}

}  // namespace delassus
