#pragma once
// Heights of a bed of spheres (collective, rank-independent).
#include "dem/solver.h"

namespace tuberflow::apps
{
/// Bin width of the height histogram of height_quantile(), relative to the sphere radius [-].
constexpr double height_bin = 0.1;

/// The height below which the fraction `q` of the spheres of material `mat` have their tops
/// (histogram of x.z + R with bins of height_bin R up to `top`; exact counts) [m].
double height_quantile(const dem::DemSolver& s, int mat, double R, double top, double q);

/// The highest sphere top, max(x.z + R), over all particles [m].
double highest_top(const dem::DemSolver& s);
} // namespace tuberflow::apps
