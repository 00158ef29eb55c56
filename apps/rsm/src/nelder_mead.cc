#include "rsm/nelder_mead.h"

#include "util/nelder_mead.h"

namespace tuberflow::apps::rsm
{
NelderMeadResult nelder_mead_box(const std::function<double(const Eigen::VectorXd&)>& f,
                                 const Eigen::VectorXd& x0, double step, double lower, double upper,
                                 double f_tolerance, double x_tolerance, int max_evaluations)
{
  /// A simplex this small (in the units of the factors) cannot move any more.
  constexpr double collapsed = 1e-15;
  const std::size_t k = static_cast<std::size_t>(x0.size());
  util::NelderMeadOptions o;
  o.lower.assign(k, lower);
  o.upper.assign(k, upper);
  o.step.assign(k, step);
  o.f_tolerance = f_tolerance;
  o.size_tolerance = x_tolerance;
  o.collapse_size = collapsed;
  o.max_evaluations = max_evaluations;
  const auto as_eigen = [](const std::vector<double>& x) { return Eigen::Map<const Eigen::VectorXd>(x.data(), Eigen::Index(x.size())); };
  const util::NelderMeadResult r =
      util::nelder_mead([&](const std::vector<double>& x) { return f(as_eigen(x)); },
                        std::vector<double>(x0.data(), x0.data() + x0.size()), o);
  return {as_eigen(r.x), r.value, r.evaluations};
}
} // namespace tuberflow::apps::rsm
