// The time source of the decision's budgets. The running node measures the machine (steady clock, the
// start-up calibration on the thread's CPU time); offline tools, replays and tests use a modelled clock
// on which time passes only while the vehicle is simulated, at a fixed cost per simulated second, so the
// same input decides the same on a busy machine as on an idle one.
#pragma once

namespace tsa {

/// Modelled cost of simulating the reference vehicle [s of computation per s simulated]: about twice
/// what a class F road costs on one core of the development machine (bench/dynamics_bench.cpp), the
/// margin a busy machine needs.
constexpr double kReferenceSimulationCostSPerS = 0.002;

/// A clock for time budgets.
class DecisionClock {
 public:
  /// Wall time (std::chrono::steady_clock); CpuNowS is the calling thread's CPU time.
  static DecisionClock Steady();
  /// Deterministic: starts at 0 and advances only by Simulated(), `cost_s_per_simulated_s` per
  /// simulated second (finite, >= 0; anything else counts as kReferenceSimulationCostSPerS).
  static DecisionClock Modelled(double cost_s_per_simulated_s = kReferenceSimulationCostSPerS);

  /// Seconds on a monotonic scale.
  double NowS() const;
  /// Seconds of computation on a monotonic scale (the calibration's measure).
  double CpuNowS() const;
  /// A simulation of `sim_time_s` simulated seconds ran (advances a modelled clock).
  void Simulated(double sim_time_s);

  bool modelled() const { return modelled_; }
  /// A modelled clock's cost per simulated second [s/s] (0 for the steady clock).
  double modelled_cost_s_per_s() const { return modelled_ ? cost_s_per_s_ : 0.0; }

 private:
  DecisionClock(bool modelled, double cost_s_per_simulated_s) : modelled_(modelled), cost_s_per_s_(cost_s_per_simulated_s) {}

  bool modelled_ = false;
  double cost_s_per_s_ = 0.0;
  double modelled_now_s_ = 0.0;
};

}  // namespace tsa
