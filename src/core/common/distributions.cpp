#include "terrain_speed_arbiter/core/common/distributions.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

#include "terrain_speed_arbiter/core/common/check.h"

namespace tsa {
namespace {

// Continued fraction of the regularized incomplete beta function I_x(a, b) (modified Lentz), for
// x < (a + 1) / (a + b + 2), where it converges fast.
double BetaContinuedFraction(double a, double b, double x) {
  constexpr double kTiny = 1e-300;
  double c = 1.0;
  double d = 1.0 - (a + b) * x / (a + 1.0);
  if (std::fabs(d) < kTiny) d = kTiny;
  d = 1.0 / d;
  double h = d;
  for (int m = 1; m <= 500; ++m) {
    const double m2 = 2.0 * m;
    // Even step.
    double term = m * (b - m) * x / ((a + m2 - 1.0) * (a + m2));
    d = 1.0 + term * d;
    if (std::fabs(d) < kTiny) d = kTiny;
    c = 1.0 + term / c;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    h *= d * c;
    // Odd step.
    term = -(a + m) * (a + b + m) * x / ((a + m2) * (a + m2 + 1.0));
    d = 1.0 + term * d;
    if (std::fabs(d) < kTiny) d = kTiny;
    c = 1.0 + term / c;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::fabs(delta - 1.0) < 1e-15) break;
  }
  return h;
}

// I_x(a, b) for x in [0, 1].
double RegularizedBeta(double a, double b, double x) {
  if (x <= 0.0) return 0.0;
  if (x >= 1.0) return 1.0;
  const double log_front = std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x);
  if (x < (a + 1.0) / (a + b + 2.0)) return std::exp(log_front) * BetaContinuedFraction(a, b, x) / a;
  return 1.0 - std::exp(log_front) * BetaContinuedFraction(b, a, 1.0 - x) / b;
}

void RequireProbability(double probability, const char* what) {
  Require(std::isfinite(probability) && probability > 0.0 && probability < 1.0, what, "a value in (0, 1)", probability);
}

}  // namespace

double StudentTCdf(double t, double dof) {
  RequirePositive(dof, "StudentTCdf dof");
  if (std::isnan(t)) return t;
  // P(|T| > t) = I_{dof / (dof + t^2)}(dof / 2, 1 / 2).
  const double tail = 0.5 * RegularizedBeta(0.5 * dof, 0.5, dof / (dof + t * t));
  return t >= 0.0 ? 1.0 - tail : tail;
}

double StudentTQuantile(double probability, double dof) {
  RequireProbability(probability, "StudentTQuantile probability");
  RequirePositive(dof, "StudentTQuantile dof");
  double low = -1.0, high = 1.0;
  while (StudentTCdf(low, dof) > probability) low *= 2.0;
  while (StudentTCdf(high, dof) < probability) high *= 2.0;
  for (int i = 0; i < 200 && high - low > 1e-12 * std::max(1.0, std::fabs(high)); ++i) {
    const double mid = 0.5 * (low + high);
    (StudentTCdf(mid, dof) < probability ? low : high) = mid;
  }
  return 0.5 * (low + high);
}

double NormalQuantile(double probability) {
  RequireProbability(probability, "NormalQuantile probability");
  double low = -40.0, high = 40.0;
  for (int i = 0; i < 200 && high - low > 1e-13; ++i) {
    const double mid = 0.5 * (low + high);
    (0.5 * std::erfc(-mid / std::sqrt(2.0)) < probability ? low : high) = mid;
  }
  return 0.5 * (low + high);
}

StudentT::StudentT(int dof) : dof_(dof) {
  Require(dof >= 1, "StudentT dof", "a whole number >= 1", dof);
  const double nu = dof;
  pdf_scale_ = std::exp(std::lgamma(0.5 * (nu + 1.0)) - std::lgamma(0.5 * nu)) / std::sqrt(nu * 3.14159265358979323846);
}

double StudentT::Cdf(double t) const {
  double pdf = 0.0;
  return CdfAndPdf(t, &pdf);
}

double StudentT::Pdf(double t) const {
  double pdf = 0.0;
  CdfAndPdf(t, &pdf);
  return pdf;
}

double StudentT::CdfAndPdf(double t, double* pdf) const {
  if (std::isnan(t)) {
    *pdf = t;
    return t;
  }
  if (std::isinf(t)) {
    *pdf = 0.0;
    return t > 0.0 ? 1.0 : 0.0;
  }
  // With theta = atan(t / sqrt(dof)): A(t) = P(|T| <= |t|) is a finite series in cos(theta), odd in t,
  // and the density is its constant times cos(theta)^(dof + 1).
  const double x = t / std::sqrt(static_cast<double>(dof_));
  const double c = 1.0 / std::sqrt(1.0 + x * x), s = x * c, c2 = c * c;
  double power = c;  // cos^(dof + 1)
  for (int k = 0; k < dof_; ++k) power *= c;
  *pdf = pdf_scale_ * power;
  double a = 0.0;
  if (dof_ % 2 == 1) {
    double sum = 0.0, term = 1.0;  // cos + 2/3 cos^3 + (2 4)/(3 5) cos^5 + ..., up to cos^(dof - 2)
    for (int j = 0; 2 * j + 3 <= dof_; ++j) {
      if (j > 0) term *= c2 * (2.0 * j) / (2.0 * j + 1.0);
      sum += term;
    }
    a = (2.0 / 3.14159265358979323846) * (std::atan(x) + (dof_ > 1 ? s * c * sum : 0.0));
  } else {
    double sum = 0.0, term = 1.0;  // 1 + 1/2 cos^2 + (1 3)/(2 4) cos^4 + ..., up to cos^(dof - 2)
    for (int j = 0; 2 * j + 2 <= dof_; ++j) {
      if (j > 0) term *= c2 * (2.0 * j - 1.0) / (2.0 * j);
      sum += term;
    }
    a = s * sum;
  }
  return std::min(1.0, std::max(0.0, 0.5 + 0.5 * a));
}

NormalQuadrature GaussHermiteNormal(int count) {
  Require(count >= 1 && count <= 64, "GaussHermiteNormal count", "a whole number in [1, 64]", count);
  // The Jacobi matrix of the probabilists' Hermite polynomials: zero diagonal, sqrt(k) beside it. Its
  // eigenvalues are the nodes; the squared first components of its unit eigenvectors the weights.
  Eigen::MatrixXd jacobi = Eigen::MatrixXd::Zero(count, count);
  for (int k = 1; k < count; ++k) jacobi(k - 1, k) = jacobi(k, k - 1) = std::sqrt(static_cast<double>(k));
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(jacobi);
  NormalQuadrature rule;
  double total = 0.0;
  for (int i = 0; i < count; ++i) {
    rule.nodes.push_back(solver.eigenvalues()(i));
    rule.weights.push_back(solver.eigenvectors()(0, i) * solver.eigenvectors()(0, i));
    total += rule.weights.back();
  }
  for (double& w : rule.weights) w /= total;
  return rule;
}

}  // namespace tsa
