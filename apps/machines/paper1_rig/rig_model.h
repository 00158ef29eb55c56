#pragma once
// The Paper 1 rig as a model for the validation workflow (apps/validate): a measured setting
// (belt_speed_m_per_min, head_angle_deg, base_height_mm, tuber_count, mean_tuber_mass_g) becomes
// a run of the base .prm with those Paper1 rig keys set; the run gives the scalar
// relative_throughput [%] (with its binomial standard error) and the samples omega_after_impact
// [rad/s]. The rig brings no candidate effects of its own: they are declared as data
// (inputs/validation/catalogue.prm, --candidate; validate/catalogue_file.h); any numeric key of
// the case can be one, with its value in the base file as the baseline.
#include "validate/validation.h"

#include <string>

namespace tuberflow::apps
{
/// ModelFactory for `tuberflow validate`: reads and checks the base case (InputError if it does
/// not enable the rig) and returns a callback running on `comm`.
validate::Model rig_model(const std::string& base_prm, MPI_Comm comm);
} // namespace tuberflow::apps
