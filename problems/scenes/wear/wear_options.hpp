#pragma once
// The wear case's options (-wear_…), read inside the run command's options block so that
// `delassus run -help` lists them. Values are in the scene's units (µm, µs, ng:
// problems/scenes/wear/wear_scene.hpp); their ranges are checked when the scene is built.

#include "problems/scenes/wear/wear_scene.hpp"

#include <petscsys.h>

namespace delassus {

PetscErrorCode wear_options(PetscOptionItems* PetscOptionsObject, WearParameters* wear);

}  // namespace delassus
