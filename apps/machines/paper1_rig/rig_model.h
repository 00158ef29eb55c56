#pragma once
// The Paper 1 rig as a model for the validation workflow (apps/validate): a measured setting
// (belt_speed_m_per_min, head_angle_deg, base_height_mm, tuber_count, mean_tuber_mass_g) becomes
// a run of the base .prm with those Paper1 rig keys set; the run gives the scalar
// relative_throughput [%] (with its binomial standard error) and the samples omega_after_impact
// [rad/s]. The catalogue lists the physical effects a user may switch on, each a .prm key with
// its value in the base file as the baseline.
#include "validate/validation.h"

#include <string>

namespace tuberflow::apps
{
/// ModelFactory for `tuberflow validate`: reads and checks the base case (InputError if it does
/// not enable the rig), builds the catalogue, and returns a callback running on `comm`.
validate::Model rig_model(const std::string& base_prm, MPI_Comm comm);
} // namespace tuberflow::apps
