#include "case/progress.h"

#include "util/text.h"

namespace tuberflow::apps
{
std::string Progress::elapsed_and_eta(double fraction) const
{
  constexpr int digits = 3;
  const double e = elapsed();
  return "elapsed " + util::significant(e, digits) + " s  ETA " +
         util::significant(fraction > 0 ? e * (1 - fraction) / fraction : 0.0, digits) +
         " s (at most)";
}
} // namespace tuberflow::apps
