// Vehicle YAML text -> ParseVehicleParams. Malformed or out-of-range text must be refused with
// std::invalid_argument naming the field (any other exception is a finding). An accepted vehicle must
// pass its own validation, build a VehicleModel, and give at the design state (every arm at its
// nominal angle, at rest) a finite, symmetric mass matrix the integrator can factorize, a finite bias
// (gravity) vector and a finite total mass: what the simulator assumes of every vehicle file.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "fuzz_input.h"
#include "terrain_speed_arbiter/core/dynamics/vehicle_model.h"
#include "terrain_speed_arbiter/core/dynamics/vehicle_params.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using tsa_fuzz::PropertyFailed;
  const tsa::VehicleParamsResult parsed = tsa::ParseVehicleParams(std::string(reinterpret_cast<const char*>(data), size));
  if (!parsed.status.ok) {
    if (parsed.status.reason.empty()) PropertyFailed("refused vehicle", "no reason given");
    return 0;
  }
  const tsa::VehicleParams& params = parsed.params;
  std::string why;
  if (!params.IsValid(&why)) PropertyFailed("accepted vehicle fails its own validation", why);
  try {
    const tsa::VehicleModel model(params);
    if (!(std::isfinite(model.total_mass_kg()) && model.total_mass_kg() > 0.0)) {
      PropertyFailed("accepted vehicle", "total mass not finite and > 0");
    }
    tsa::Vector18d q = tsa::Vector18d::Zero();
    q[2] = params.wheel_radius_m;  // any height: M does not depend on the chassis position
    const tsa::Vector18d u = tsa::Vector18d::Zero();
    tsa::VehicleKinematics kin;
    model.ComputeKinematics(q, &kin);
    tsa::ArrowheadMatrix mass;
    tsa::Vector18d bias;
    model.MassAndBias(kin, u, &mass, &bias);
    const tsa::Matrix18d dense = mass.ToDense();
    if (!dense.allFinite()) PropertyFailed("accepted vehicle", "mass matrix at the design state not finite");
    if (!bias.allFinite()) PropertyFailed("accepted vehicle", "bias vector at the design state not finite");
    const double scale = dense.cwiseAbs().maxCoeff();
    if (!((dense - dense.transpose()).cwiseAbs().maxCoeff() <= 1e-9 * scale)) {
      PropertyFailed("accepted vehicle", "mass matrix at the design state not symmetric");
    }
    tsa::ArrowheadSolver solver;
    if (!solver.Factorize(mass)) PropertyFailed("accepted vehicle", "mass matrix at the design state singular");
  } catch (const std::invalid_argument& error) {
    PropertyFailed("accepted vehicle refused by VehicleModel", error.what());
  }
  return 0;
}
