#include "problems/scenes/wear/wear_options.hpp"

#include "problems/options/option_block.hpp"

namespace delassus {

PetscErrorCode wear_options(PetscOptionItems* PetscOptionsObject, WearParameters* wear) {
  PetscFunctionBeginUser;
  const struct {
    const char* name;
    const char* help;
    double* value;
  } reals[] = {
      {"-wear_length", "wear: sample length L, um", &wear->length},
      {"-wear_height", "wear: sample height H, um", &wear->height},
      {"-wear_radius", "wear: mean disc radius, um", &wear->mean_radius},
      {"-wear_polydispersity", "wear: radii uniform in R (1 -/+ p)", &wear->polydispersity},
      {"-wear_density", "wear: density, ng/um^3 (2.5e-3 = 2500 kg/m^3)", &wear->density},
      {"-wear_depth", "wear: out-of-plane depth t, um", &wear->depth},
      {"-wear_inclusion_fraction", "wear: area fraction of inclusions", &wear->inclusion_fraction},
      {"-wear_inclusion_width", "wear: width of an inclusion band, um", &wear->inclusion_width},
      {"-wear_pressure", "wear: normal pressure P, MPa (F = P L t on the upper body)",
       &wear->pressure},
      {"-wear_speed", "wear: sliding velocity V of the lower body, m/s", &wear->speed},
      {"-wear_speed_ramp", "wear: V is reached linearly over this time, us (0: at once)",
       &wear->speed_ramp},
      {"-wear_matrix_stiffness", "wear: CZM C matrix-matrix, MPa/um", &wear->matrix_stiffness},
      {"-wear_inclusion_stiffness", "wear: CZM C inclusion-inclusion, MPa/um",
       &wear->inclusion_stiffness},
      {"-wear_interface_stiffness", "wear: CZM C matrix-inclusion, MPa/um",
       &wear->interface_stiffness},
      {"-wear_upper_stiffness", "wear: CZM C sample-upper body, MPa/um", &wear->upper_stiffness},
      {"-wear_energy", "wear: CZM decohesion energy w, J/m^2", &wear->energy},
      {"-wear_cutoff", "wear: adhesion below which a bond breaks", &wear->cutoff},
      {"-wear_cohesion", "wear: cohesion gamma between debris, uN", &wear->cohesion},
      {"-wear_lower_cohesion", "wear: cohesion gamma sample-lower body, uN", &wear->lower_cohesion},
      {"-wear_lower_radius_ratio", "wear: radius of the lower body's discs over the mean radius",
       &wear->lower_radius_ratio},
      {"-wear_upper_radius_ratio", "wear: radius of the upper body's discs over the mean radius",
       &wear->upper_radius_ratio},
      {"-wear_cohesion_distance", "wear: attraction distance d_w, um", &wear->cohesion_distance},
      {"-wear_friction", "wear: friction coefficient mu of unbonded contacts (paper: 0)",
       &wear->friction},
      {"-wear_bond_friction", "wear: friction coefficient mu of the bonds' Coulomb part (paper: 0)",
       &wear->bond_friction},
      {"-wear_bonding_distance", "wear: pairs closer than this are bonded at t = 0, um",
       &wear->bonding_distance},
  };
  for (const auto& option : reals)
    PetscCall(real_option(PetscOptionsObject, option.name, option.help, option.value));
  PetscCall(string_option(PetscOptionsObject, "-wear_czm_length_unit",
                          "wear: length unit of the CZM's C and w: um (C MPa/um, w J/m^2) or mm "
                          "(C MPa/mm, w N/mm: Table 1 in N, mm, MPa)",
                          &wear->czm_length_unit));
  PetscCall(int_option(PetscOptionsObject, "-wear_geometry",
                       "wear: 0 homogeneous, 1 mixed, 2 short, 3 long inclusions",
                       &wear->geometry));
  PetscCall(
      int_option(PetscOptionsObject, "-wear_seed", "wear: seed of the deposition", &wear->seed));
  PetscCall(int_option(PetscOptionsObject, "-wear_settle_steps",
                       "wear: steps of compaction under F before bonding (0: bond as deposited)",
                       &wear->settle_steps));
  PetscCall(real_option(PetscOptionsObject, "-wear_settle_dt",
                        "wear: time step of the compaction, us", &wear->settle_time_step));
  PetscFunctionReturn(0);
}

}  // namespace delassus
