#include "util/nelder_mead.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace tuberflow::util
{
namespace
{
constexpr double reflection = 1.0, expansion = 2.0, contraction = 0.5, shrinkage = 0.5;

/// The simplex: k + 1 vertices with their values, in a fixed index order.
class Simplex
{
public:
  Simplex(const std::function<double(const std::vector<double>&)>& f, const NelderMeadOptions& o)
      : f_(f), o_(o)
  {
  }

  std::vector<double> project(std::vector<double> x) const
  {
    for (std::size_t j = 0; j < x.size(); ++j)
      x[j] = std::max(o_.lower[j], std::min(x[j], o_.upper[j]));
    return x;
  }
  double eval(const std::vector<double>& x)
  {
    ++evaluations;
    return f_(x);
  }
  /// c + t (toward - c), projected.
  std::vector<double> along(const std::vector<double>& c, const std::vector<double>& toward, double t) const
  {
    std::vector<double> x(c.size());
    for (std::size_t j = 0; j < c.size(); ++j)
      x[j] = c[j] + t * (toward[j] - c[j]);
    return project(x);
  }
  void start(const std::vector<double>& x0, std::optional<double> f0)
  {
    const std::size_t k = x0.size();
    v.assign(k + 1, project(x0));
    for (std::size_t i = 0; i < k; ++i)
    {
      std::vector<double> y = v[0]; // step towards the interior if x0 sits on the upper face
      y[i] = y[i] + o_.step[i] <= o_.upper[i] ? y[i] + o_.step[i] : y[i] - o_.step[i];
      v[i + 1] = project(y);
    }
    fv.resize(k + 1);
    fv[0] = f0 ? *f0 : eval(v[0]);
    for (std::size_t i = 1; i <= k; ++i)
      fv[i] = eval(v[i]);
    order.resize(k + 1);
  }
  void sort()
  {
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return fv[a] < fv[b]; });
  }
  double size() const
  {
    const std::size_t best = order.front();
    double s = 0;
    for (const auto& x : v)
      for (std::size_t j = 0; j < x.size(); ++j)
        s = std::max(s, std::abs(x[j] - v[best][j]) / (o_.scale.empty() ? 1.0 : o_.scale[j]));
    return s;
  }
  /// One reflection / expansion / contraction / shrink step.
  void step()
  {
    const std::size_t k = v.size() - 1;
    const std::size_t best = order.front(), worst = order.back(), second_worst = order[k - 1];
    std::vector<double> c(k, 0.0);
    for (std::size_t i = 0; i <= k; ++i)
      if (i != worst)
        for (std::size_t j = 0; j < k; ++j)
          c[j] += v[i][j];
    for (double& cj : c)
      cj /= static_cast<double>(k);
    const std::vector<double> xr = along(c, v[worst], -reflection);
    const double fr = eval(xr);
    if (fr < fv[best])
    {
      const std::vector<double> xe = along(c, v[worst], -reflection * expansion);
      const double fe = eval(xe);
      fe < fr ? replace(worst, xe, fe) : replace(worst, xr, fr);
      return;
    }
    if (fr < fv[second_worst])
      return replace(worst, xr, fr);
    const bool outside = fr < fv[worst];
    const std::vector<double> xc = outside ? along(c, xr, contraction) : along(c, v[worst], contraction);
    const double fc = eval(xc);
    if (fc < (outside ? fr : fv[worst]))
      return replace(worst, xc, fc);
    for (std::size_t i = 0; i <= k; ++i)
      if (i != best)
      {
        v[i] = along(v[best], v[i], shrinkage);
        fv[i] = eval(v[i]);
      }
  }
  void replace(std::size_t i, const std::vector<double>& x, double f)
  {
    v[i] = x;
    fv[i] = f;
  }

  std::vector<std::vector<double>> v;
  std::vector<double> fv;
  std::vector<std::size_t> order;
  int evaluations = 0;

private:
  const std::function<double(const std::vector<double>&)>& f_;
  const NelderMeadOptions& o_;
};
} // namespace

NelderMeadResult nelder_mead(const std::function<double(const std::vector<double>&)>& f,
                             const std::vector<double>& x0, const NelderMeadOptions& options,
                             std::optional<double> f0, const NelderMeadMonitor& monitor)
{
  Simplex s(f, options);
  s.start(x0, f0);
  bool converged = false;
  for (int iteration = 0;; ++iteration)
  {
    s.sort();
    if (monitor)
      monitor(iteration, s.v[s.order.front()], s.fv[s.order.front()]);
    const double size = s.size();
    if (s.fv[s.order.back()] - s.fv[s.order.front()] <= options.f_tolerance && size <= options.size_tolerance)
    {
      converged = true;
      break;
    }
    if (size <= options.collapse_size || s.evaluations >= options.max_evaluations)
      break;
    s.step();
  }
  const std::size_t best = static_cast<std::size_t>(std::min_element(s.fv.begin(), s.fv.end()) - s.fv.begin());
  return {s.v[best], s.fv[best], s.evaluations, converged};
}
} // namespace tuberflow::util
