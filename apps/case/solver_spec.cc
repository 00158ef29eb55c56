#include "case/solver_spec.h"

namespace tuberflow::apps
{
namespace
{
void declare_contact_model(prm::ParameterHandler& prm)
{
  namespace Patterns = prm::Patterns;
  prm.enter_subsection("Contact model");
  prm.declare_entry("normal force", "hertz", Patterns::Selection("hertz|linear"),
                    "hertz: Hertz-Mindlin (no slip) with Tsuji damping (EDEM); linear: linear "
                    "spring-dashpot (Cundall & Strack 1979).");
  prm.declare_entry("rolling resistance", "none", Patterns::Selection("none|constant torque|epsd"),
                    "none; constant torque (Ai et al. 2011 model A); epsd: elastic-plastic "
                    "spring-dashpot (Ai et al. 2011 model C).");
  prm.declare_entry("restitution mapping", "exact", Patterns::Selection("exact|edem"),
                    "How restitution sets the damping: exact (solved for the Hertz contact so the "
                    "rebound restitution equals the input) or edem (beta = ln e / sqrt(ln^2 e + "
                    "pi^2), a few percent off for Hertz).");
  prm.declare_entry("limit normal force", "true", Patterns::Bool(),
                    "Clamp the normal force at zero (no attraction near separation).");
  prm.declare_entry("linear normal stiffness", "", Required(Patterns::Double(0)),
                    "linear law: normal stiffness k_n [N/m] (> 0; required for the linear law)");
  prm.declare_entry("linear tangential stiffness ratio", "0.2857142857142857", Patterns::Double(0),
                    "linear law: k_t / k_n [-]; default 2/7, which gives the tangential "
                    "oscillation of a sphere the period of the normal one (Schaefer et al. 1996)");
  prm.declare_entry("EPSD damping ratio", "", Required(Patterns::Double(0, 1)),
                    "epsd: viscous damping ratio of the rolling dashpot [-] (required for epsd)");
  prm.leave_subsection();
}

void parse_contact_model(Section& s, dem::SolverParameters& sp, dem::RestitutionMapping& mapping)
{
  s.enter("Contact model");
  sp.normal_model =
      s.text("normal force") == "linear" ? dem::NormalModel::linear : dem::NormalModel::hertz;
  const std::string r = s.text("rolling resistance");
  sp.rolling_model = r == "none"   ? dem::RollingModel::none
                     : r == "epsd" ? dem::RollingModel::epsd
                                   : dem::RollingModel::constant_torque;
  mapping = s.text("restitution mapping") == "edem" ? dem::RestitutionMapping::edem
                                                    : dem::RestitutionMapping::exact;
  sp.contact.limit_normal_force = s.boolean("limit normal force");
  if (sp.normal_model == dem::NormalModel::linear)
  {
    sp.contact.linear_kn = s.positive("linear normal stiffness");
    sp.contact.linear_kt_ratio = s.real("linear tangential stiffness ratio");
  }
  if (sp.rolling_model == dem::RollingModel::epsd)
    sp.contact.epsd_damping_ratio = s.in_range("EPSD damping ratio", 0, 1, false, false);
  s.leave();
}
} // namespace

void SolverSpec::declare_parameters(prm::ParameterHandler& prm)
{
  namespace Patterns = prm::Patterns;
  prm.enter_subsection("Neighbour search");
  prm.declare_entry("skin", "0.001", Patterns::Double(0),
                    "Verlet skin [m] (> 0): lists are rebuilt when a particle moved skin/2.");
  prm.leave_subsection();

  prm.enter_subsection("Parallel");
  prm.declare_entry("balance interval", "1000", Patterns::Integer(0),
                    "Steps between load-balance checks (0: balance only at start).");
  prm.declare_entry("balance tolerance", "1.1", Patterns::Double(1),
                    "Rebalance when the largest rank load exceeds this multiple of the mean [-].");
  prm.declare_entry(
      "balance weight", "particles", Patterns::Selection("particles|contacts"),
      "Load measure: particle count, or 1 + contacts per particle (the force-loop cost).");
  prm.leave_subsection();

  declare_contact_model(prm);
}

void SolverSpec::parse_parameters(Section& s, dem::SolverParameters& sp,
                                  dem::RestitutionMapping& mapping)
{
  s.enter("Neighbour search");
  sp.skin = s.positive("skin");
  s.leave();

  s.enter("Parallel");
  sp.balance_interval = static_cast<int>(s.integer("balance interval"));
  sp.balance_tolerance = s.real("balance tolerance");
  sp.balance_weight = s.text("balance weight") == "contacts"
                          ? dem::SolverParameters::BalanceWeight::contacts
                          : dem::SolverParameters::BalanceWeight::particles;
  s.leave();

  parse_contact_model(s, sp, mapping);
}
} // namespace tuberflow::apps
