#pragma once
// Scenes by name: -scene picks one of these (problems/scenes/register_scenes.cpp lists them).

#include "problems/scenes/scene.hpp"

#include <string>
#include <vector>

namespace delassus {

// All registered scenes, in registration order.
const std::vector<SceneRegistration>& registered_scenes();

// The registration of that name; throws Error "option -scene: value 'x' is not allowed; must be
// drop, …" listing the registered names if there is none.
const SceneRegistration& find_scene(const std::string& name);

// "drop, incline, … or wear": the registered names, for messages.
std::string scene_names();

// One line per scene, "  NAME  description": for -help and the top-level usage.
std::string scene_catalogue(const char* indent);

// Reads the scene's options (SceneOption) in an options block of prefix NAME_, so that
// -NAME_… set them and -help lists them under the scene's description.
PetscErrorCode read_scene_options(const SceneRegistration& registration, Scene& scene);

}  // namespace delassus
