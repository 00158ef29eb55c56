#pragma once
// The command line of the subcommands that run one case file:
//   tuberflow CMD CASE.prm [--output DIR] [--set section/key=value ...] [command options]
// parsed once for all of them (run, agglomerate, separator).
#include "commands/commands.h"

#include <mpi.h>

#include <functional>
#include <string>
#include <vector>

namespace tuberflow::apps
{
struct CaseArgs
{
  std::string case_file, output_dir;
  std::vector<std::string> overrides;
};

/// A command's own options: called with the option and a function that takes its value (throws
/// InputError when there is none); returns false when the option is not the command's.
using CaseOption =
    std::function<bool(const std::string& option, const std::function<std::string()>& value)>;

/// Parses the arguments; --help/-h throws HelpRequested(usage). An unknown option, a second case
/// file or (unless `case_optional`) no case file throws InputError with the usage appended.
inline CaseArgs parse_case_args(const Args& args, const std::string& usage,
                                const CaseOption& extra = {}, bool case_optional = false)
{
  CaseArgs o;
  for (std::size_t i = 0; i < args.size(); ++i)
  {
    const std::string& a = args[i];
    const std::function<std::string()> value = [&]() -> std::string
    {
      if (i + 1 >= args.size())
        throw InputError(a + " needs a value\n" + usage);
      return args[++i];
    };
    if (a == "--output" || a == "-o")
      o.output_dir = value();
    else if (a == "--set")
      o.overrides.push_back(value());
    else if (a == "--help" || a == "-h")
      throw HelpRequested(usage);
    else if (!a.empty() && a[0] == '-')
    {
      if (!extra || !extra(a, value))
        throw InputError("unknown option " + a + "\n" + usage);
    }
    else if (o.case_file.empty())
      o.case_file = a;
    else
      throw InputError("more than one case file given (" + o.case_file + ", " + a + ")\n" + usage);
  }
  if (o.case_file.empty() && !case_optional)
    throw InputError(std::string("no case file given\n") + usage);
  return o;
}

} // namespace tuberflow::apps
