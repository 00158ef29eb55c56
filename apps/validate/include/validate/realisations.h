#pragma once
// Several realisations per setting: model noise below measurement noise.
//
// One run of a stochastic model (the DEM rig: one fill of 40 tubers) has a standard error that
// can exceed the measurement's (rig: 7.8 points of T_rel against 3.4 measured), so the model's own
// scatter dominates the error budget and hides effects. with_realisations() wraps a model
// callback: every call runs the model R times, with the realisation key (a placement seed) at
// V0, V0 + 1, ..., V0 + R - 1, and combines the runs per setting:
//   scalar:  value = mean of the R values, standard error = sqrt(sum se_r^2) / R
//            (the R runs are independent, each with the model's own standard error se_r);
//   samples: the R lists pooled (compare's standard errors follow from the pooled count).
// The seeds are the same for every parameter vector, so the baseline and every candidate run on
// the same R fills (common random numbers): a signature is then a difference of like with like,
// and the noise common to both cancels as far as the model's chaos allows. How far it cancels
// is measured, not assumed: the pooled output keeps its R runs (ModelOutput::realisations), and
// the scatter of a difference between two pooled runs is that of their paired per-realisation
// differences (compare.h: paired_difference_variance). diagnose uses it for the noise in its
// probe differences (diagnose.h: CandidateResult::signature_noise).
//   --realisations R,KEY      e.g. --realisations 4,Paper1 rig/seed
//   --realisations R,KEY,STEP the key at V0 + r STEP: a placement instead of a seed (the
//                             separator's agglomerate moved by 2 mm per realisation:
//                             3,Paper2 separator/agglomerate start,0.002)
// V0 is the base case's value of KEY (or its --set value). Costs R model runs per evaluation.
#include "validate/validation.h"

#include <string>

namespace tuberflow::validate
{
struct RealisationSpec
{
  int count = 1;    ///< R; 1 = the model as it is
  std::string key;  ///< the .prm key of the realisation (a seed)
  double start = 0; ///< V0
  double step = 1;  ///< realisation r sets the key to V0 + r step
  std::string origin; ///< the option text, for messages
};

/// Parses "R,KEY[,STEP]" (R a whole number >= 1, STEP finite and non-zero, 1 if not given);
/// throws InputError naming the option.
RealisationSpec parse_realisations(const std::string& text);

/// The callback running every evaluation R times (see above). An override of the key in a call
/// is an InputError (the realisations own it). R = 1 returns the model unchanged.
ModelCallback with_realisations(ModelCallback model, const RealisationSpec& spec);
} // namespace tuberflow::validate
