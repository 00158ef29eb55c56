#include "dem/contact_law.h"

#include <stdexcept>

namespace tuberflow::dem
{
ContactModel make_contact_model(NormalModel normal, RollingModel rolling, bool adaptive,
                                const ContactOptions& o)
{
  if (adaptive)
  {
    if (normal != NormalModel::hertz || !o.beta_table)
      throw std::invalid_argument("the adaptive contact model needs the Hertz normal law");
    switch (rolling)
    {
      case RollingModel::none: return ContactLaw<HertzNormal, NoRolling, true>{o};
      case RollingModel::constant_torque: return ContactLaw<HertzNormal, ConstantTorqueRolling, true>{o};
      case RollingModel::epsd: return ContactLaw<HertzNormal, EpsdRolling, true>{o};
    }
  }
  if (normal == NormalModel::hertz)
  {
    switch (rolling)
    {
      case RollingModel::none: return ContactLaw<HertzNormal, NoRolling>{o};
      case RollingModel::constant_torque: return ContactLaw<HertzNormal, ConstantTorqueRolling>{o};
      case RollingModel::epsd: return ContactLaw<HertzNormal, EpsdRolling>{o};
    }
  }
  switch (rolling)
  {
    case RollingModel::none: return ContactLaw<LinearNormal, NoRolling>{o};
    case RollingModel::constant_torque: return ContactLaw<LinearNormal, ConstantTorqueRolling>{o};
    case RollingModel::epsd: break;
  }
  return ContactLaw<LinearNormal, EpsdRolling>{o};
}

int history_size(const ContactModel& m)
{
  return std::visit([](const auto& law) { return std::decay_t<decltype(law)>::history_size; }, m);
}
} // namespace tuberflow::dem
