#pragma once
// The full second-order (quadratic) response-surface model in k factors,
//   y = b0 + sum_i b_i z_i + sum_{i<j} b_ij z_i z_j + sum_i b_ii z_i^2,
// with p = (k + 1)(k + 2) / 2 terms, in the order Design-Expert prints them:
// intercept, A, B, ..., AB, AC, ..., BC, ..., A^2, B^2, ...
#include "rsm/factor_coding.h"

#include <Eigen/Dense>

#include <string>
#include <vector>

namespace tuberflow::apps::rsm
{
struct Term
{
  enum class Kind
  {
    intercept,
    linear,
    interaction,
    square
  };
  Kind kind;
  int i = -1; ///< first factor (linear, interaction, square)
  int j = -1; ///< second factor (interaction only)
};

/// The p terms of the full quadratic in k >= 1 factors, in the order above.
std::vector<Term> quadratic_terms(int k);

/// "intercept", "A", "A*B", "A^2" with the factor names in place of A, B.
std::string term_name(const Term& t, const std::vector<std::string>& factor_names);

/// The value of term t at the point z.
double term_value(const Term& t, const Eigen::Ref<const Eigen::VectorXd>& z);

/// The n x p model matrix: one row per run (row of `points`), one column per term.
Eigen::MatrixXd model_matrix(const std::vector<Term>& terms, const Eigen::MatrixXd& points);

/// A quadratic with its coefficients in term order. Evaluates at a point given in the units its
/// coefficients refer to (coded units for a fitted model; real units after in_real_units()).
class QuadraticModel
{
public:
  QuadraticModel() = default;
  QuadraticModel(int k, Eigen::VectorXd coefficients);

  int factors() const { return k_; }
  const Eigen::VectorXd& coefficients() const { return b_; }
  const std::vector<Term>& terms() const { return terms_; }

  double intercept() const { return b_(0); }
  double linear(int i) const;
  double interaction(int i, int j) const; ///< i != j, either order
  double square(int i) const;

  double operator()(const Eigen::Ref<const Eigen::VectorXd>& point) const;

  /// The same polynomial expressed in real units x, where z_i = factors[i].code(x_i):
  /// substitutes z = (x - c) / h and collects the terms.
  QuadraticModel in_real_units(const std::vector<FactorCoding>& factors) const;

private:
  int index(Term::Kind kind, int i, int j = -1) const;
  int k_ = 0;
  Eigen::VectorXd b_;
  std::vector<Term> terms_;
};
} // namespace tuberflow::apps::rsm
