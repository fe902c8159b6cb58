// Database YAML text -> ParseAccelDatabase. An accepted database must survive a round trip through its
// own file form unchanged, and its lookups must give a finite value or a failed status with a reason.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_input.h"
#include "terrain_speed_arbiter/core/database/accel_database.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using tsa_fuzz::PropertyFailed;
  const auto loaded = tsa::ParseAccelDatabase(std::string(reinterpret_cast<const char*>(data), size));
  if (!loaded.status.ok) {
    if (loaded.status.reason.empty()) PropertyFailed("failed load", "no reason given");
    return 0;
  }
  const tsa::AccelDatabase& db = loaded.database;
  const std::string text = tsa::AccelDatabaseToYaml(db);
  const auto again = tsa::ParseAccelDatabase(text);
  if (!again.status.ok) PropertyFailed("round trip", "the written database does not load: " + again.status.reason);
  if (tsa::AccelDatabaseToYaml(again.database) != text) PropertyFailed("round trip", "the database changed");
  if (db.levels_s0_micro_m3().empty() || db.speeds_mps().empty()) PropertyFailed("ok database", "empty grid");
  const double speeds[] = {0.0, db.speeds_mps().front(), 0.5 * (db.speeds_mps().front() + db.speeds_mps().back()),
                           db.speeds_mps().back(), db.speeds_mps().back() * 2.0};
  const double levels[] = {db.levels_s0_micro_m3().front() * 0.5, db.levels_s0_micro_m3().front(), db.levels_s0_micro_m3().back()};
  for (const auto statistic : {tsa::AccelStatistic::kMean, tsa::AccelStatistic::kMeanPlusKSigma,
                               tsa::AccelStatistic::kP90, tsa::AccelStatistic::kMax}) {
    tsa::AccelLookupOptions options;
    options.statistic = statistic;
    for (const double s0 : levels) {
      for (const double v : speeds) {
        const auto a = db.Lookup(v, s0, options);
        if (a.status.ok ? !std::isfinite(a.a_mps2) : a.status.reason.empty()) {
          PropertyFailed("lookup", "ok with a non-finite value, or failed without a reason");
        }
      }
      const auto limit = db.MaxSpeedWithin(2.0, s0, options);
      if (limit.status.ok && !(std::isfinite(limit.speed_mps) && limit.speed_mps >= 0.0)) {
        PropertyFailed("max speed", "ok with a speed that is not finite and >= 0");
      }
    }
  }
  return 0;
}
