#include "analytic_model.h"

#include "util/input_error.h"
#include "validate/measurement_csv.h"
#include "validate/prm_fragment.h"
#include "validate/random.h"

#include <algorithm>
#include <charconv>
#include <cmath>

namespace tuberflow::validate::analytic
{
namespace
{
// Coefficients of the formulas in analytic_model.h, in order of appearance.
constexpr double z0 = 0.4, speed_gain = 0.9, angle_gain = 1.1;
constexpr double speed_mid = 40.0, speed_half_range = 20.0; // m/min
constexpr double angle_mid = 22.5, angle_half_step = 2.5;   // deg
constexpr double rolling_gain = 6.0, spread_gain = 2.0, compliance_gain = 2.5;
constexpr double crowding_count = 140.0, crowding_scale = 20.0;
constexpr double gravity = 9.81;                     // m/s^2
constexpr double metres_per_minute = 1.0 / 60.0;     // -> m/s
constexpr double omega_ref = 14.0, mass_ref = 140.0; // rad/s, g
constexpr double omega_speed_gain = 0.08, impact_speed_ref = 4.6;
constexpr double omega_rolling_gain = 4.0, restitution_speed_ref = 3.0;
constexpr double omega_damping_gain = 0.6;
constexpr double omega_crowding_gain = 0.25, crowding_mass = 145.0, crowding_mass_scale = 25.0;
constexpr double omega_cv = 0.22, omega_spread_gain = 0.8;
constexpr double sphere_rolling_gain = 0.8, sphere_spin_gain = 0.3;
/// Keeps the binomial standard error positive at 0 % and 100 %.
constexpr double min_proportion = 0.5;

double number(const std::string& key, const std::string& text, const std::string& where)
{
  double v;
  const auto [p, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || p != text.data() + text.size() || !std::isfinite(v))
    throw InputError(where + ": " + key + " = '" + text + "' is not a finite number");
  return v;
}

void check(const std::string& key, double v, const std::string& where)
{
  const bool ok = key == seed_key              ? v >= 0 && v == std::floor(v)
                  : key == runs_key            ? v >= 1 && v == std::floor(v)
                  : key == sample_fraction_key ? v > 0 && v <= 10
                  : key == crowding_key        ? std::isfinite(v)
                  : key == shape_key           ? v == 0 || v == 1
                                               : v >= 0;
  if (!ok)
    throw InputError(where + ": " + key + " = " + format_number(v) +
                     (key == seed_key              ? " must be a whole number >= 0"
                      : key == runs_key            ? " must be a whole number >= 1"
                      : key == sample_fraction_key ? " must lie in (0, 10]"
                      : key == shape_key           ? " must be option 0 (clump) or 1 (sphere)"
                                                   : " must be >= 0"));
}

std::uint64_t setting_hash(std::uint64_t seed, const Setting& s)
{
  std::uint64_t h = mix64(seed ^ 0x616e616c79746963ULL); // "analytic"
  for (const auto& [name, v] : s.variables)
    h = hash_combine(h, hash_double(v));
  return h;
}
} // namespace

Parameters default_parameters()
{
  return {{seed_key, 1},     {runs_key, 40},      {sample_fraction_key, 0.25},
          {crowding_key, 0}, {rolling_key, 0},    {restitution_key, 0},
          {spread_key, 0},   {compliance_key, 0}, {damping_key, 0},
          {shape_key, 0}};
}

Parameters read_parameters(const std::string& prm_path)
{
  Parameters p = default_parameters();
  for (const auto& [key, text] : read_prm_values(prm_path))
  {
    if (!p.count(key))
    {
      std::string known;
      for (const auto& [k, v] : p)
        known += (known.empty() ? "" : ", ") + k;
      throw InputError(prm_path + ": unknown key '" + key +
                       "' for the analytic model; known: " + known);
    }
    const double v =
        key == shape_key ? option_number(key, shape_options, text) : number(key, text, prm_path);
    check(key, v, prm_path);
    p[key] = v;
  }
  return p;
}

std::vector<ModelOutput> evaluate(const Parameters& base, const std::vector<Setting>& settings,
                                  const Overrides& overrides)
{
  Parameters p = base;
  for (const auto& [key, v] : overrides)
  {
    if (!p.count(key))
      throw InputError("override '" + key + "' is not a parameter of the analytic model");
    check(key, v, "override");
    p[key] = v;
  }
  const auto seed = static_cast<std::uint64_t>(p.at(seed_key));
  const double runs = p.at(runs_key), fraction = p.at(sample_fraction_key);
  const double c_r = p.at(rolling_key), s_e = p.at(restitution_key), s_m = p.at(spread_key);
  const double k_c = p.at(compliance_key), d_c = p.at(damping_key), q = p.at(crowding_key);
  const double S = p.at(shape_key);

  std::vector<ModelOutput> out;
  out.reserve(settings.size());
  for (const Setting& s : settings)
  {
    const double v = s.get("belt_speed_m_per_min"), a = s.get("head_angle_deg");
    const double H = s.get("base_height_mm") / 1000, N = s.get("tuber_count");
    const double m = s.get("mean_tuber_mass_g");
    if (!(v > 0 && H > 0 && N >= 1 && m > 0))
      throw InputError("analytic model: setting (" + s.label() +
                       ") needs belt speed, base height, tuber count and mass > 0");
    const double xv = (v - speed_mid) / speed_half_range, xa = (a - angle_mid) / angle_half_step;
    const double vb = v * metres_per_minute;
    const double z = z0 + speed_gain * xv - angle_gain * xa +
                     rolling_gain * c_r * (a / angle_mid) * (a / angle_mid) -
                     spread_gain * s_m * s_m - compliance_gain * k_c * (v / 60) * (v / 60) -
                     q * (N - crowding_count) / crowding_scale -
                     sphere_rolling_gain * S * (a / angle_mid) * (a / angle_mid);
    const double T = 100 / (1 + std::exp(-z));

    Random rng(setting_hash(seed, s));
    const double tubers = N * runs;
    const double se_true = 100 * std::sqrt(T / 100 * (1 - T / 100) / tubers);
    const double T_sim = std::clamp(T + se_true * rng.normal(), 0.0, 100.0);
    const double p_sim =
        std::clamp(T_sim / 100, min_proportion / tubers, 1 - min_proportion / tubers);
    ModelOutput o;
    o.scalars["relative_throughput"] = {T_sim, 100 * std::sqrt(p_sim * (1 - p_sim) / tubers)};

    if (a <= omega_max_head_angle)
    {
      const double v_imp = std::sqrt(2 * gravity * H + vb * vb);
      const double w0 = omega_ref * std::cbrt(mass_ref / m) * (1 + omega_speed_gain * xv) * v_imp /
                        impact_speed_ref;
      const double w = w0 / (1 + omega_rolling_gain * c_r) *
                       (1 - s_e * (v_imp - restitution_speed_ref)) *
                       (1 - omega_damping_gain * d_c * v / 60) *
                       (1 + omega_crowding_gain * q * (m - crowding_mass) / crowding_mass_scale) *
                       (1 + sphere_spin_gain * S);
      const double sd = std::abs(w) * std::hypot(omega_cv, omega_spread_gain * s_m);
      const auto n = static_cast<std::size_t>(std::max(2.0, std::round(fraction * tubers)));
      std::vector<double>& list = o.samples["omega_after_impact"];
      list.reserve(n);
      for (std::size_t i = 0; i < n; ++i)
        list.push_back(std::max(0.0, w + sd * rng.normal()));
    }
    out.push_back(std::move(o));
  }
  return out;
}

EffectCatalogue catalogue()
{
  return {
      {"rolling_resistance",
       "rolling resistance of tubers on steel (constant directional torque)",
       {{rolling_key, 0.0, 0.0, 0.2, 0.01}}, ""},
      {"velocity_dependent_restitution",
       "restitution falling with impact speed, e(v) = e0 (1 - s (v - 3 m/s))",
       {{restitution_key, 0.0, 0.0, 0.2, 0.01}}, ""},
      {"mass_spread",
       "spread of tuber mass and size (relative standard deviation)",
       {{spread_key, 0.0, 0.0, 0.6, 0.05}}, ""},
      {"belt_compliance",
       "compliant belt (FEM): compliance and damping ratio",
       {{compliance_key, 0.0, 0.0, 1.0, 0.05}, {damping_key, 0.0, 0.0, 1.0, 0.05}}, ""},
  };
}

Model make_model(const std::string& prm_path)
{
  const Parameters base = read_parameters(prm_path);
  Model m;
  m.evaluate = [base](const std::vector<Setting>& s, const Overrides& o)
  { return evaluate(base, s, o); };
  m.catalogue = catalogue();
  m.base_value = [base](const std::string& key)
  {
    const auto it = base.find(key);
    if (it == base.end())
      throw InputError("not a parameter of the analytic model");
    return it->second;
  };
  m.check_value = [base](const std::string& key, double v)
  {
    if (!base.count(key))
      throw InputError("not a parameter of the analytic model");
    check(key, v, "the analytic model");
  };
  m.choices = [](const std::string& key)
  { return key == shape_key ? shape_options : std::vector<std::string>{}; };
  return m;
}

ModelFactory factory()
{
  return [](const std::string& prm, MPI_Comm) { return make_model(prm); };
}
} // namespace tuberflow::validate::analytic
