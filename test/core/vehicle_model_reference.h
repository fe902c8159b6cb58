// Reference evaluations of VehicleModel, written plainly for testing its fast paths (vehicle_model_test,
// vehicle_mujoco_test). They allocate and are slow; not part of the library.
#pragma once

#include <array>

#include "terrain_speed_arbiter/core/dynamics/vehicle_model.h"

namespace tsa {

/// Cartesian velocities of the 13 bodies in the world, Ydot = B(q) u, then M = B^T Mc B and
/// h = B^T (Mc Bdot u + gyroscopic - gravity) with full dynamic-size matrices. Equal to
/// VehicleModel::MassAndBias up to rounding.
void ReferenceMassAndBias(const VehicleModel& model, const Vector18d& q, const Vector18d& u, Matrix18d* mass,
                          Vector18d* bias);

/// Reference of VehicleModel::AppliedForces: every segment in the wheel's reach is projected on, the tyre frame
/// is built in the world. Of inputs.search_cache it reads the segments only (it searches every wheel without a
/// kept segment). Same results up to rounding.
void ReferenceAppliedForces(const VehicleModel& model, const VehicleKinematics& kin, const Vector18d& u,
                            const AppliedForceInputs& inputs, Vector18d* generalized_force,
                            std::array<WheelContact, kNumWheels>* contacts);

}  // namespace tsa
