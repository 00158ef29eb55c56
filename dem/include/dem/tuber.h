#pragma once
// The idealised potato tuber of Paper 1 (Table 1): six overlapping spheres on a line, with the
// measured length, tip radius, mean mass and density, scaled per tuber by its mass with the
// spread of Eq. 1 (geometric similarity: every length scales with (m / m_mean)^(1/3)).
#include "dem/rigid_body.h"

#include <cstdint>
#include <vector>

namespace tuberflow::dem
{
struct TuberModel
{
  double length = 0.0748;     ///< mean tuber length [m] (Table 1: 74.8 mm)
  double tip_radius = 0.0214; ///< radius of the two end spheres [m] (Table 1: 21.4 mm)
  double mean_mass = 0.1199;  ///< mu_m [kg] (Table 1: 119.9 g)
  double mass_std = 0.030;    ///< sigma_m [kg] (Table 1: 30.0 g)
  double density = 1080;      ///< [kg/m^3] (Table 1: 1.08 g/cm^3)
};

/// The mean tuber. Assumption (the paper's figure with the sphere values is not in the text):
/// six spheres with centres equally spaced on the long axis, the two end spheres of the tip radius
/// placed so that the overall length is `length`, the four inner spheres of one common radius
/// solved so that the clump's mass is `mean_mass`. Returned in its principal frame (long axis x).
/// Remembered per process for each (length, tip radius, mean mass, density).
ClumpShape mean_tuber(const TuberModel& model);

/// The clump scaled to mass m: lengths x s, mass x s^3, inertia x s^5, s = (m / m_0)^(1/3).
ClumpShape scale_to_mass(const ClumpShape& shape, double mass);

/// `count` tuber masses drawn from N(mean, std) truncated at +-2 std, then shifted so that their
/// mean is exactly `mean` (a potato set of Table 2 has a known count and average mass);
/// reproducible from `seed`.
std::vector<double> tuber_masses(int count, double mean, double std, std::uint64_t seed);
} // namespace tuberflow::dem
