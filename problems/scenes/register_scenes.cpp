// The one place that lists the scenes of `delassus run`: adding a scene is its own file plus one
// DELASSUS_SCENE line here (the file defines `const SceneRegistration <name>_scene`).
#include "problems/options/option_block.hpp"
#include "problems/scenes/scene_registry.hpp"
#include "solvers/error.hpp"

#include <cstdio>

#define DELASSUS_SCENE(name)                     \
  [] {                                           \
    extern const SceneRegistration name##_scene; \
    return name##_scene;                         \
  }()

namespace delassus {

const std::vector<SceneRegistration>& registered_scenes() {
  // clang-format off
  static const std::vector<SceneRegistration> scenes = {
      DELASSUS_SCENE(drop),
      DELASSUS_SCENE(incline),
      DELASSUS_SCENE(column),
      DELASSUS_SCENE(chain),
      DELASSUS_SCENE(packing),
      DELASSUS_SCENE(bond),
      DELASSUS_SCENE(wear),
  };
  // clang-format on
  return scenes;
}

std::string scene_names() {
  const auto& scenes = registered_scenes();
  std::string names;
  for (std::size_t k = 0; k < scenes.size(); ++k) {
    if (k > 0) names += k + 1 == scenes.size() ? " or " : ", ";
    names += scenes[k].name;
  }
  return names;
}

const SceneRegistration& find_scene(const std::string& name) {
  for (const auto& registration : registered_scenes())
    if (name == registration.name) return registration;
  throw Error("option -scene: value '" + name + "' is not allowed; must be " + scene_names());
}

std::string scene_catalogue(const char* indent) {
  std::string lines;
  for (const auto& registration : registered_scenes()) {
    char line[256];
    std::snprintf(line, sizeof line, "%s%-8s %s\n", indent, registration.name,
                  registration.description);
    lines += line;
  }
  return lines;
}

namespace {

PetscErrorCode read_option(PetscOptionItems* PetscOptionsObject, const SceneOption& option) {
  PetscFunctionBeginUser;
  const std::string name = std::string("-") + option.name;
  if (double* const* real = std::get_if<double*>(&option.value)) {
    PetscCall(real_option(PetscOptionsObject, name.c_str(), option.help, *real));
  } else if (int* const* integer = std::get_if<int*>(&option.value)) {
    PetscCall(int_option(PetscOptionsObject, name.c_str(), option.help, *integer));
  } else if (std::string* const* word = std::get_if<std::string*>(&option.value)) {
    PetscCall(string_option(PetscOptionsObject, name.c_str(), option.help, *word));
  } else {
    PetscCall(
        bool_option(PetscOptionsObject, name.c_str(), option.help, std::get<bool*>(option.value)));
  }
  PetscFunctionReturn(0);
}

}  // namespace

PetscErrorCode read_scene_options(const SceneRegistration& registration, Scene& scene) {
  PetscFunctionBeginUser;
  const std::string prefix = std::string(registration.name) + "_";
  const std::string title =
      std::string("Scene ") + registration.name + ": " + registration.description;
  const std::vector<SceneOption> options = scene.options();
  PetscOptionsBegin(PETSC_COMM_WORLD, prefix.c_str(), title.c_str(), "run");
  for (const SceneOption& option : options) PetscCall(read_option(PetscOptionsObject, option));
  PetscOptionsEnd();
  PetscFunctionReturn(0);
}

}  // namespace delassus
