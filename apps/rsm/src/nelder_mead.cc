#include "rsm/nelder_mead.h"

#include <algorithm>
#include <numeric>
#include <vector>

namespace tuberflow::apps::rsm
{
NelderMeadResult nelder_mead_box(const std::function<double(const Eigen::VectorXd&)>& f,
                                 const Eigen::VectorXd& x0, double step, double lower, double upper,
                                 double f_tolerance, double x_tolerance, int max_evaluations)
{
  const Eigen::Index k = x0.size();
  int evaluations = 0;
  auto project = [&](Eigen::VectorXd x)
  { return Eigen::VectorXd(x.cwiseMax(lower).cwiseMin(upper)); };
  auto eval = [&](const Eigen::VectorXd& x)
  {
    ++evaluations;
    return f(x);
  };

  std::vector<Eigen::VectorXd> v(k + 1, project(x0));
  for (Eigen::Index i = 0; i < k; ++i)
  {
    // step towards the interior if x0 sits on the upper face
    Eigen::VectorXd y = v[0];
    y(i) = (y(i) + step <= upper) ? y(i) + step : y(i) - step;
    v[i + 1] = project(y);
  }
  std::vector<double> fv(k + 1);
  for (Eigen::Index i = 0; i <= k; ++i)
    fv[i] = eval(v[i]);

  std::vector<Eigen::Index> order(k + 1);
  while (evaluations < max_evaluations)
  {
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](auto a, auto b) { return fv[a] < fv[b]; });
    const auto best = order.front(), worst = order.back(), second_worst = order[k - 1];
    double diameter = 0;
    for (Eigen::Index i = 0; i <= k; ++i)
      diameter = std::max(diameter, (v[i] - v[best]).cwiseAbs().maxCoeff());
    if (fv[worst] - fv[best] <= f_tolerance && diameter <= x_tolerance)
      break;
    if (diameter <= 1e-15) // collapsed simplex: nothing more to learn
      break;

    Eigen::VectorXd centroid = Eigen::VectorXd::Zero(k);
    for (Eigen::Index i = 0; i <= k; ++i)
      if (i != worst)
        centroid += v[i];
    centroid /= static_cast<double>(k);

    const Eigen::VectorXd xr = project(centroid + (centroid - v[worst]));
    const double fr = eval(xr);
    if (fr < fv[best])
    {
      const Eigen::VectorXd xe = project(centroid + 2.0 * (centroid - v[worst]));
      const double fe = eval(xe);
      if (fe < fr)
        v[worst] = xe, fv[worst] = fe;
      else
        v[worst] = xr, fv[worst] = fr;
      continue;
    }
    if (fr < fv[second_worst])
    {
      v[worst] = xr, fv[worst] = fr;
      continue;
    }
    // contraction: outside if the reflected point improved on the worst, inside otherwise
    const bool outside = fr < fv[worst];
    const Eigen::VectorXd xc = outside ? project(centroid + 0.5 * (xr - centroid))
                                       : project(centroid + 0.5 * (v[worst] - centroid));
    const double fc = eval(xc);
    if (fc < (outside ? fr : fv[worst]))
    {
      v[worst] = xc, fv[worst] = fc;
      continue;
    }
    // shrink towards the best vertex
    for (Eigen::Index i = 0; i <= k; ++i)
      if (i != best)
      {
        v[i] = project(v[best] + 0.5 * (v[i] - v[best]));
        fv[i] = eval(v[i]);
      }
  }
  const auto best = std::min_element(fv.begin(), fv.end()) - fv.begin();
  return {v[best], fv[best], evaluations};
}
} // namespace tuberflow::apps::rsm
