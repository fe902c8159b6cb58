#include "terrain_speed_arbiter/core/decision/fuzzy_first_guess.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "terrain_speed_arbiter/core/common/check.h"

namespace tsa {
namespace {

// Trapezoid membership with feet a, d and shoulders b, c (a <= b <= c <= d); a == b or c == d make
// open shoulders.
double Trapezoid(double x, double a, double b, double c, double d) {
  if (x < a || x > d) return 0.0;
  if (x < b) return (x - a) / (b - a);
  if (x <= c) return 1.0;
  return (d - x) / (d - c);
}

// Output terms as fractions of the speed cap: very slow, slow, medium, fast, very fast.
constexpr int kTerms = 5;
constexpr std::array<std::array<double, 4>, kTerms> kSpeedTerms = {{
    {0.0, 0.0, 0.05, 0.25},
    {0.1, 0.25, 0.35, 0.5},
    {0.35, 0.5, 0.6, 0.75},
    {0.6, 0.75, 0.85, 0.95},
    {0.8, 0.95, 1.0, 1.0},
}};
enum SpeedTerm { kVerySlow = 0, kSlow = 1, kMedium = 2, kFast = 3, kVeryFast = 4 };

}  // namespace

double FuzzyFirstGuess(const FuzzyGuessInput& input, double v_cap_mps) {
  RequireNonNegative(input.obstacle_height_m, "FuzzyFirstGuess obstacle_height_m");
  RequireNonNegative(input.s0_micro_m3, "FuzzyFirstGuess roughness_s0");
  RequireNonNegative(input.slope_rad, "FuzzyFirstGuess slope_rad");
  RequirePositive(v_cap_mps, "FuzzyFirstGuess v_cap_mps");

  // Roughness on log2 S(Omega0): class C ends at 128 (7), class E at 2048 (11).
  const double r = std::log2(std::max(input.s0_micro_m3, 1.0));
  const double roughness[3] = {Trapezoid(r, 0.0, 0.0, 6.0, 8.0), Trapezoid(r, 6.0, 8.0, 10.0, 12.0),
                               Trapezoid(r, 10.0, 12.0, 40.0, 40.0)};
  const SpeedTerm roughness_allows[3] = {kVeryFast, kMedium, kSlow};
  const double h = input.obstacle_height_m;
  const double obstacle[3] = {Trapezoid(h, 0.0, 0.0, 0.04, 0.10), Trapezoid(h, 0.04, 0.10, 0.15, 0.22),
                              Trapezoid(h, 0.15, 0.22, 1e9, 1e9)};
  const SpeedTerm obstacle_allows[3] = {kVeryFast, kSlow, kVerySlow};
  const double g = input.slope_rad;
  const double slope[3] = {Trapezoid(g, 0.0, 0.0, 0.05, 0.12), Trapezoid(g, 0.05, 0.12, 0.2, 0.3),
                           Trapezoid(g, 0.2, 0.3, 1e9, 1e9)};
  const SpeedTerm slope_allows[3] = {kVeryFast, kFast, kSlow};

  std::array<double, kTerms> strength{};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      for (int k = 0; k < 3; ++k) {
        const double fire = std::min({roughness[i], obstacle[j], slope[k]});
        if (fire <= 0.0) continue;
        const int term = std::min({roughness_allows[i], obstacle_allows[j], slope_allows[k]});
        strength[term] = std::max(strength[term], fire);
      }
    }
  }
  // Centroid of the clipped, max-aggregated output sets, on a fine grid of the unit interval.
  constexpr int kSamples = 201;
  double area = 0.0, moment = 0.0;
  for (int n = 0; n < kSamples; ++n) {
    const double x = static_cast<double>(n) / (kSamples - 1);
    double mu = 0.0;
    for (int t = 0; t < kTerms; ++t) {
      const auto& set = kSpeedTerms[t];
      mu = std::max(mu, std::min(strength[t], Trapezoid(x, set[0], set[1], set[2], set[3])));
    }
    area += mu;
    moment += mu * x;
  }
  // Every input value has a term of membership 1 or a pair summing to 1, so some rule fires.
  const double fraction = area > 0.0 ? moment / area : 0.0;
  return std::clamp(fraction, 0.0, 1.0) * v_cap_mps;
}

}  // namespace tsa
