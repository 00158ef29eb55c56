#pragma once
// Nuisance parameters: systematic errors of the measurement, not of the model. A miscalibrated
// scale (a video frame rate, a balance) multiplies every measured value of one observable by
// (1 + b). So that such an error is not named a physical effect, it can be a candidate like any
// other, with the workflow's own key
//
//   Nuisance/<observable>/scale bias            b [-], baseline 0 (no bias), b > -1
//   Nuisance/<observable>/scale bias on day <d> the same for the settings of day d only (the
//                                               data's day column, a per-day offset)
//
// (e.g. --candidate "video_scale,Nuisance/omega_after_impact/scale bias,-0.2,0.2,0.05"). The
// workflow, not the model, applies it: with_nuisance() wraps a model callback, takes these keys
// out of the overrides and scales the named observable of every output (value, standard error
// and every sample) by (1 + b). In `synth` the same key as --hidden gives data with that bias.
#include "validate/validation.h"

#include <string>
#include <vector>

namespace tuberflow::validate
{
/// "Nuisance/"; keys under it are the workflow's, never passed to the model.
extern const char* const nuisance_prefix;

/// True for a key of the nuisance family.
bool is_nuisance_key(const std::string& key);

/// The callback with the nuisance keys applied by the workflow. Throws InputError for a key of
/// the family that is neither "Nuisance/<observable>/scale bias" nor ".../scale bias on day <d>"
/// (the bias of one day: only the settings whose day_column value is d), a bias <= -1, an
/// observable the model does not produce, or a day no setting has.
ModelCallback with_nuisance(ModelCallback model, const std::string& day_column = "day");

/// The callback with the named setting variables removed before the model sees them: columns of
/// the measurement (the day of a test), not of the model.
ModelCallback without_variables(ModelCallback model, std::vector<std::string> names);

/// The model with nuisance keys resolvable as declared candidates (base value 0, any value
/// > -1 accepted); other keys go to the model's own base_value and check_value.
Model with_nuisance_keys(Model model);
} // namespace tuberflow::validate
