#include "case/domain_spec.h"

#include <string>

namespace tuberflow::apps
{
void DomainSpec::declare_parameters(prm::ParameterHandler& prm)
{
  prm.enter_subsection("Domain");
  declare_vec(prm, "lower corner", "-1, -1, -1", "Lower corner of the simulation box [m]");
  declare_vec(prm, "upper corner", "1, 1, 1", "Upper corner of the simulation box [m]");
  prm.declare_entry("periodic", "false, false, false",
                    prm::Patterns::List(prm::Patterns::Bool(), 3, 3),
                    "Periodic in x, y, z. Particles leaving a non-periodic side are removed.");
  prm.leave_subsection();
}

dem::DomainParameters DomainSpec::parse_parameters(Section& s)
{
  dem::DomainParameters d;
  s.enter("Domain");
  d.lower = s.vec("lower corner");
  d.upper = s.vec("upper corner");
  const auto p = prm::split_string_list(s.text("periodic"));
  for (int k = 0; k < 3; ++k)
    d.periodic[k] = p[k] == "true";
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
