#include "terrain_speed_arbiter/core/decision/fuzzy_first_guess.h"

#include <gtest/gtest.h>

#include <cmath>

namespace tsa {
namespace {

TEST(FuzzyFirstGuess, SmoothFlatOpenRoadIsFast) {
  const double v = FuzzyFirstGuess({0.0, 16.0, 0.0}, 9.0);
  EXPECT_GT(v, 0.8 * 9.0);
  EXPECT_LE(v, 9.0);
}

TEST(FuzzyFirstGuess, EachInputOnlyLowersTheGuess) {
  const double cap = 9.0;
  double previous = 1e9;
  for (const double s0 : {1.0, 16.0, 64.0, 256.0, 1024.0, 4096.0, 16384.0, 65536.0}) {
    const double v = FuzzyFirstGuess({0.0, s0, 0.0}, cap);
    EXPECT_LE(v, previous + 1e-9) << "S0 " << s0;
    previous = v;
  }
  previous = 1e9;
  for (double h = 0.0; h <= 0.4; h += 0.02) {
    const double v = FuzzyFirstGuess({h, 16.0, 0.0}, cap);
    EXPECT_LE(v, previous + 1e-9) << "h " << h;
    previous = v;
  }
  previous = 1e9;
  for (double g = 0.0; g <= 0.5; g += 0.025) {
    const double v = FuzzyFirstGuess({0.0, 16.0, g}, cap);
    EXPECT_LE(v, previous + 1e-9) << "slope " << g;
    previous = v;
  }
}

TEST(FuzzyFirstGuess, ALargeObstacleMeansVerySlowWhateverTheRoad) {
  EXPECT_LT(FuzzyFirstGuess({0.3, 4.0, 0.0}, 9.0), 0.2 * 9.0);
  EXPECT_LT(FuzzyFirstGuess({0.3, 5096.0, 0.2}, 9.0), 0.2 * 9.0);
  // The paper's random roads of S0 4096 and 5096 are very rough: slow.
  const double rough = FuzzyFirstGuess({0.0, 5096.0, 0.0}, 9.0);
  EXPECT_GT(rough, 0.2 * 9.0);
  EXPECT_LT(rough, 0.5 * 9.0);
}

TEST(FuzzyFirstGuess, RejectsInvalidInput) {
  EXPECT_THROW(FuzzyFirstGuess({std::nan(""), 1.0, 0.0}, 9.0), std::invalid_argument);
  EXPECT_THROW(FuzzyFirstGuess({0.0, -1.0, 0.0}, 9.0), std::invalid_argument);
  EXPECT_THROW(FuzzyFirstGuess({0.0, 1.0, 0.0}, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace tsa
