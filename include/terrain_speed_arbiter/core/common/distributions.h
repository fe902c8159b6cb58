// Quantiles of the distributions the confidence of a decision uses: the standard normal and Student's t
// (the predictive distribution of a new road's criterion from a database cell's few roads).
#pragma once

#include <vector>

namespace tsa {

/// Cumulative distribution of Student's t with `dof` degrees of freedom at t. dof > 0 (throws otherwise).
double StudentTCdf(double t, double dof);

/// Quantile of Student's t: t with P(T <= t) = probability. probability in (0, 1), dof > 0 (throws
/// otherwise). Exact to about 1e-10 (bisection on StudentTCdf).
double StudentTQuantile(double probability, double dof);

/// Quantile of the standard normal distribution (bisection on erfc), probability in (0, 1).
double NormalQuantile(double probability);

/// Student's t of a whole number of degrees of freedom, for evaluations in a loop: the cumulative
/// distribution in closed form (Abramowitz and Stegun 26.7.3-4, a finite series in cos(atan(t / sqrt(dof))))
/// and the density with its constant computed once.
class StudentT {
 public:
  /// dof >= 1 (throws otherwise); the series has about dof / 2 terms.
  explicit StudentT(int dof);
  int dof() const { return dof_; }
  double Cdf(double t) const;
  double Pdf(double t) const;
  /// Both at once (one square root, one arc tangent for an odd dof).
  double CdfAndPdf(double t, double* pdf) const;

 private:
  int dof_;
  double pdf_scale_;
};

/// Nodes and weights of the Gauss-Hermite rule for the standard normal: E[f(Z)] ~ sum w_i f(z_i), exact
/// for polynomials of degree < 2 count (Golub-Welsch). Nodes in increasing order, weights summing to 1.
struct NormalQuadrature {
  std::vector<double> nodes;
  std::vector<double> weights;
};
/// count in [1, 64] (throws otherwise).
NormalQuadrature GaussHermiteNormal(int count);

}  // namespace tsa
