#include "case/domain_spec.h"

#include <string>

namespace tuberflow::apps
{
void DomainSpec::declare_parameters(prm::ParameterHandler& prm)
{
  prm.enter_subsection("Domain");
  declare_required_vec(prm, "lower corner",
                       "Lower corner of the simulation box [m] (a machine sets its own)");
  declare_required_vec(prm, "upper corner",
                       "Upper corner of the simulation box [m] (a machine sets its own)");
  prm.declare_entry("periodic", "false, false, false",
                    prm::Patterns::List(prm::Patterns::Bool(), 3, 3),
                    "Periodic in x, y, z. Particles leaving a non-periodic side are removed.");
  prm.leave_subsection();
}

dem::DomainParameters DomainSpec::parse_parameters(Section& s, bool& corners_set)
{
  dem::DomainParameters d;
  s.enter("Domain");
  const auto p = prm::split_string_list(s.text("periodic"));
  for (int k = 0; k < 3; ++k)
    d.periodic[k] = p[k] == "true";
  corners_set = !s.text("lower corner").empty() || !s.text("upper corner").empty();
  if (!corners_set)
  {
    s.leave();
    return d;
  }
  d.lower = s.vec("lower corner");
  d.upper = s.vec("upper corner");
  for (int k = 0; k < 3; ++k)
    if (!(d.upper[k] > d.lower[k]))
      throw InputError("Domain/upper corner must exceed Domain/lower corner in every direction "
                       "(axis " +
                       std::to_string(k) + ": " + std::to_string(d.lower[k]) + " .. " +
                       std::to_string(d.upper[k]) + ")");
  s.leave();
  return d;
}
} // namespace tuberflow::apps
