// `tuberflow compare A.h5 B.h5 [--tolerance T]`: compares the particle states (position,
// velocity, angular velocity, matched by global id) of two checkpoints. Exit 0 when they agree
// (bitwise by default), 1 when they differ.
#include "commands/commands.h"

#include "dem/output.h"

#include <cmath>
#include <iostream>

namespace tuberflow::apps
{
int compare_command(const Args& args, MPI_Comm comm)
{
  const char* usage =
      "usage: tuberflow compare A.h5 B.h5 [--tolerance T]\n"
      "Compares two checkpoints particle by particle (ids matched). Default T = 0:\n"
      "bitwise. Exit 0: equal; 1: different.\n";
  std::vector<std::string> files;
  double tol = 0;
  for (std::size_t i = 0; i < args.size(); ++i)
  {
    if (args[i] == "--tolerance" && i + 1 < args.size())
      tol = std::stod(args[++i]);
    else if (args[i] == "--help")
      throw HelpRequested(usage);
    else
      files.push_back(args[i]);
  }
  if (files.size() != 2)
    throw InputError(std::string("compare needs exactly two checkpoint files\n") + usage);
  int rank;
  MPI_Comm_rank(comm, &rank);
  dem::StateTable a, b;
  try
  {
    a = dem::read_state(files[0]);
    b = dem::read_state(files[1]);
  }
  catch (const std::invalid_argument& e)
  {
    throw InputError(e.what());
  }
  if (a.gid != b.gid)
  {
    if (rank == 0)
      std::cout << "different particle sets: " << a.gid.size() << " vs " << b.gid.size()
                << " particles\n";
    return 1;
  }
  double dx = 0, dv = 0, dw = 0;
  long long differing = 0;
  for (std::size_t i = 0; i < a.x.size(); ++i)
  {
    dx = std::max(dx, std::abs(a.x[i] - b.x[i]));
    dv = std::max(dv, std::abs(a.v[i] - b.v[i]));
    dw = std::max(dw, std::abs(a.w[i] - b.w[i]));
    if (a.x[i] != b.x[i] || a.v[i] != b.v[i] || a.w[i] != b.w[i])
      ++differing;
  }
  const bool same = tol == 0 ? differing == 0 : (dx <= tol && dv <= tol && dw <= tol);
  if (rank == 0)
    std::cout << (same ? "identical" : "DIFFERENT") << ": " << a.gid.size() << " particles, steps "
              << a.step << " / " << b.step << ", " << differing
              << " differing components, max |dx| = " << dx << " m, max |dv| = " << dv
              << " m/s, max |dw| = " << dw << " rad/s\n";
  return same ? 0 : 1;
}
} // namespace tuberflow::apps
