#include "rsm/quadratic_model.h"

#include <stdexcept>
#include <utility>

namespace tuberflow::apps::rsm
{
std::vector<Term> quadratic_terms(int k)
{
  if (k < 1)
    throw std::invalid_argument("a quadratic model needs at least one factor");
  std::vector<Term> t{{Term::Kind::intercept}};
  for (int i = 0; i < k; ++i)
    t.push_back({Term::Kind::linear, i});
  for (int i = 0; i < k; ++i)
    for (int j = i + 1; j < k; ++j)
      t.push_back({Term::Kind::interaction, i, j});
  for (int i = 0; i < k; ++i)
    t.push_back({Term::Kind::square, i});
  return t;
}

std::string term_name(const Term& t, const std::vector<std::string>& names)
{
  switch (t.kind)
  {
  case Term::Kind::intercept:
    return "intercept";
  case Term::Kind::linear:
    return names.at(t.i);
  case Term::Kind::interaction:
    return names.at(t.i) + "*" + names.at(t.j);
  case Term::Kind::square:
    return names.at(t.i) + "^2";
  }
  return "?";
}

double term_value(const Term& t, const Eigen::Ref<const Eigen::VectorXd>& z)
{
  switch (t.kind)
  {
  case Term::Kind::intercept:
    return 1.0;
  case Term::Kind::linear:
    return z(t.i);
  case Term::Kind::interaction:
    return z(t.i) * z(t.j);
  case Term::Kind::square:
    return z(t.i) * z(t.i);
  }
  return 0.0;
}

Eigen::MatrixXd model_matrix(const std::vector<Term>& terms, const Eigen::MatrixXd& points)
{
  Eigen::MatrixXd x(points.rows(), static_cast<Eigen::Index>(terms.size()));
  for (Eigen::Index r = 0; r < points.rows(); ++r)
  {
    const Eigen::VectorXd z = points.row(r).transpose();
    for (std::size_t c = 0; c < terms.size(); ++c)
      x(r, static_cast<Eigen::Index>(c)) = term_value(terms[c], z);
  }
  return x;
}

QuadraticModel::QuadraticModel(int k, Eigen::VectorXd coefficients)
    : k_(k), b_(std::move(coefficients)), terms_(quadratic_terms(k))
{
  if (b_.size() != static_cast<Eigen::Index>(terms_.size()))
    throw std::invalid_argument("a quadratic in " + std::to_string(k) + " factors has " +
                                std::to_string(terms_.size()) + " coefficients, got " +
                                std::to_string(b_.size()));
}

int QuadraticModel::index(Term::Kind kind, int i, int j) const
{
  if (i < 0 || i >= k_ || (kind == Term::Kind::interaction && (j < 0 || j >= k_ || j == i)))
    throw std::out_of_range("QuadraticModel: factor index out of range");
  if (kind == Term::Kind::interaction && j < i)
    std::swap(i, j);
  // layout: 1 + k linear, then k(k-1)/2 interactions in row order, then k squares
  switch (kind)
  {
  case Term::Kind::linear:
    return 1 + i;
  case Term::Kind::interaction:
    return 1 + k_ + i * k_ - i * (i + 1) / 2 + (j - i - 1);
  case Term::Kind::square:
    return 1 + k_ + k_ * (k_ - 1) / 2 + i;
  default:
    return 0;
  }
}

double QuadraticModel::linear(int i) const
{
  return b_(index(Term::Kind::linear, i));
}
double QuadraticModel::interaction(int i, int j) const
{
  return b_(index(Term::Kind::interaction, i, j));
}
double QuadraticModel::square(int i) const
{
  return b_(index(Term::Kind::square, i));
}

double QuadraticModel::operator()(const Eigen::Ref<const Eigen::VectorXd>& point) const
{
  double y = 0;
  for (std::size_t t = 0; t < terms_.size(); ++t)
    y += b_(static_cast<Eigen::Index>(t)) * term_value(terms_[t], point);
  return y;
}

QuadraticModel QuadraticModel::in_real_units(const std::vector<FactorCoding>& factors) const
{
  if (static_cast<int>(factors.size()) != k_)
    throw std::invalid_argument("in_real_units: number of factor codings differs from the model's");
  // z_i = alpha_i x_i + beta_i with alpha = 1/h, beta = -c/h
  std::vector<double> alpha(k_), beta(k_);
  for (int i = 0; i < k_; ++i)
  {
    alpha[i] = 1.0 / factors[i].half_range();
    beta[i] = -factors[i].centre() / factors[i].half_range();
  }
  Eigen::VectorXd a = Eigen::VectorXd::Zero(b_.size());
  double a0 = intercept();
  for (int i = 0; i < k_; ++i)
  {
    // b_i z_i
    a(index(Term::Kind::linear, i)) += linear(i) * alpha[i];
    a0 += linear(i) * beta[i];
    // b_ii z_i^2 = b_ii (alpha^2 x^2 + 2 alpha beta x + beta^2)
    a(index(Term::Kind::square, i)) += square(i) * alpha[i] * alpha[i];
    a(index(Term::Kind::linear, i)) += 2.0 * square(i) * alpha[i] * beta[i];
    a0 += square(i) * beta[i] * beta[i];
    for (int j = i + 1; j < k_; ++j)
    {
      // b_ij z_i z_j = b_ij (a_i a_j x_i x_j + a_i b_j x_i + b_i a_j x_j + b_i b_j)
      const double bij = interaction(i, j);
      a(index(Term::Kind::interaction, i, j)) += bij * alpha[i] * alpha[j];
      a(index(Term::Kind::linear, i)) += bij * alpha[i] * beta[j];
      a(index(Term::Kind::linear, j)) += bij * beta[i] * alpha[j];
      a0 += bij * beta[i] * beta[j];
    }
  }
  a(0) = a0;
  return QuadraticModel(k_, a);
}
} // namespace tuberflow::apps::rsm
