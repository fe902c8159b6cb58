#include "terrain_speed_arbiter/core/common/decision_clock.h"

#include <chrono>
#include <cmath>
#include <ctime>

namespace tsa {

DecisionClock DecisionClock::Steady() { return DecisionClock(false, 0.0); }

DecisionClock DecisionClock::Modelled(double cost_s_per_simulated_s) {
  const bool usable = std::isfinite(cost_s_per_simulated_s) && cost_s_per_simulated_s >= 0.0;
  return DecisionClock(true, usable ? cost_s_per_simulated_s : kReferenceSimulationCostSPerS);
}

double DecisionClock::NowS() const {
  if (modelled_) return modelled_now_s_;
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

double DecisionClock::CpuNowS() const {
  if (modelled_) return modelled_now_s_;
  timespec now{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
  return static_cast<double>(now.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec);
}

void DecisionClock::Simulated(double sim_time_s) {
  if (modelled_ && std::isfinite(sim_time_s) && sim_time_s > 0.0) modelled_now_s_ += cost_s_per_s_ * sim_time_s;
}

}  // namespace tsa
