// `tuberflow restitution [e ...]`: the damping ratio beta for a requested restitution with the
// EDEM formula and with the exact Hertz map, and the restitution each produces with a Hertz spring.
#include "commands/commands.h"

#include "dem/restitution.h"

#include <iomanip>
#include <iostream>

namespace tuberflow::apps
{
int restitution_command(const Args& args, MPI_Comm comm)
{
  std::vector<double> es;
  for (const auto& a : args)
  {
    if (a == "--help")
      throw HelpRequested("usage: tuberflow restitution [e ...]\nPrints beta (EDEM, exact) and the "
                          "Hertz rebound restitution for each e in (0, 1].\n");
    double e;
    try
    {
      e = std::stod(a);
    }
    catch (const std::exception&)
    {
      throw InputError("restitution: '" + a + "' is not a number");
    }
    if (!(e > 0 && e <= 1))
      throw InputError("restitution: e = " + a + " is outside the allowed range (0, 1]");
    es.push_back(e);
  }
  if (es.empty())
    es = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 0.95};
  int rank;
  MPI_Comm_rank(comm, &rank);
  if (rank != 0)
    return 0;
  std::cout << "      e   beta_edem  e_out(edem)  rel.err   beta_exact  e_out(exact)\n";
  for (double e : es)
  {
    const double be = dem::beta_edem(e), bx = dem::beta_exact_hertz(e, true);
    const double oe = dem::hertz_restitution_from_beta(be, true);
    const double ox = dem::hertz_restitution_from_beta(bx, true);
    std::cout << std::fixed << std::setprecision(4) << std::setw(7) << e << std::setw(12) << be
              << std::setw(13) << oe << std::setw(9) << std::setprecision(2) << 100 * (oe - e) / e
              << "%" << std::setprecision(5) << std::setw(12) << bx << std::setw(14) << ox << "\n";
  }
  return 0;
}
} // namespace tuberflow::apps
