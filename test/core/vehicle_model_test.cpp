#include "terrain_speed_arbiter/core/dynamics/vehicle_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Dense>

#include "terrain_speed_arbiter/core/common/units.h"
#include "vehicle_model_reference.h"

namespace tsa {
namespace {

VehicleParams Reference() { return LoadVehicleParams(std::string(TSA_SOURCE_DIR) + "/config/vehicle_666.yaml").params; }

// Ground of the two tracks' heights (equal lengths) from x_start_m at dx_m; the vectors must outlive it.
TrackGround GroundOf(const std::vector<double>& z_left, const std::vector<double>& z_right, double x_start_m,
                     double dx_m) {
  TrackGround ground;
  ground.x_start_m = x_start_m;
  ground.dx_m = dx_m;
  ground.z_left_m = z_left.data();
  ground.z_right_m = z_right.data();
  ground.count = static_cast<int>(z_left.size());
  return ground;
}

void RandomState(std::mt19937_64* rng, Vector18d* q, Vector18d* u) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int j = 0; j < 3; ++j) (*q)[j] = 5.0 * unit(*rng);
  (*q)[3] = 0.6 * unit(*rng);
  (*q)[4] = 0.6 * unit(*rng);
  (*q)[5] = kPi * unit(*rng);
  for (int i = 0; i < kNumWheels; ++i) {
    (*q)[ArmDof(i)] = 0.4 * unit(*rng);
    (*q)[WheelDof(i)] = kPi * unit(*rng);
  }
  for (int j = 0; j < 3; ++j) (*u)[j] = 5.0 * unit(*rng);
  for (int j = 3; j < 6; ++j) (*u)[j] = 1.5 * unit(*rng);
  for (int i = 0; i < kNumWheels; ++i) {
    (*u)[ArmDof(i)] = 3.0 * unit(*rng);
    (*u)[WheelDof(i)] = 25.0 * unit(*rng);
  }
}

double RelativeError(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) { return (a - b).norm() / b.norm(); }

TEST(ChassisRotation, RollPitchYawRoundTrips) {
  const Eigen::Matrix3d r = ChassisRotation(0.3, -0.4, 2.5);
  EXPECT_NEAR((r.transpose() * r - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-15);
  const Eigen::Vector3d rpy = RollPitchYaw(r);
  EXPECT_NEAR(rpy[0], 0.3, 1e-14);
  EXPECT_NEAR(rpy[1], -0.4, 1e-14);
  EXPECT_NEAR(rpy[2], 2.5, 1e-14);
  // R = Rz Ry Rx: a pure pitch turns +x towards -z (nose down for positive pitch about +y).
  EXPECT_NEAR((ChassisRotation(0.0, 0.5, 0.0) * Eigen::Vector3d::UnitX()).z(), -std::sin(0.5), 1e-15);
}

TEST(VehicleModel, FastMassAndBiasMatchTheReferenceEvaluation) {
  const VehicleModel model(Reference());
  std::mt19937_64 rng(20240905);
  for (int trial = 0; trial < 50; ++trial) {
    Vector18d q, u;
    RandomState(&rng, &q, &u);
    Matrix18d m_ref;
    Vector18d h_ref;
    ReferenceMassAndBias(model, q, u, &m_ref, &h_ref);
    VehicleKinematics kin;
    model.ComputeKinematics(q, &kin);
    ArrowheadMatrix m_fast;
    Vector18d h_fast;
    model.MassAndBias(kin, u, &m_fast, &h_fast);
    EXPECT_LT(RelativeError(m_fast.ToDense(), m_ref), 1e-13) << "trial " << trial;
    EXPECT_LT(RelativeError(h_fast, h_ref), 1e-13) << "trial " << trial;
  }
}

TEST(VehicleModel, FastPathHandlesANonAxisymmetricWheel) {
  VehicleParams p = Reference();
  p.wheel_inertia_kgm2 << 1.7, 0.05, 0.1, 0.05, 3.2, -0.02, 0.1, -0.02, 2.1;
  const VehicleModel model(p);
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 10; ++trial) {
    Vector18d q, u;
    RandomState(&rng, &q, &u);
    Matrix18d m_ref;
    Vector18d h_ref;
    ReferenceMassAndBias(model, q, u, &m_ref, &h_ref);
    VehicleKinematics kin;
    model.ComputeKinematics(q, &kin);
    ArrowheadMatrix m_fast;
    Vector18d h_fast;
    model.MassAndBias(kin, u, &m_fast, &h_fast);
    EXPECT_LT(RelativeError(m_fast.ToDense(), m_ref), 1e-13);
    EXPECT_LT(RelativeError(h_fast, h_ref), 1e-13);
  }
}

// The integrator's residual evaluates M du + h body by body without forming M: it must agree with both
// the block evaluation and the plain reference, on the reference vehicle and on a non-axisymmetric wheel.
TEST(VehicleModel, InverseDynamicsMatchesMassTimesAccelerationPlusBias) {
  VehicleParams skewed = Reference();
  skewed.wheel_inertia_kgm2 << 1.7, 0.05, 0.1, 0.05, 3.2, -0.02, 0.1, -0.02, 2.1;
  skewed.arm_inertia_kgm2 << 0.4, 0.01, 0.03, 0.01, 0.9, -0.02, 0.03, -0.02, 0.8;
  for (const VehicleParams& params : {Reference(), skewed}) {
    const VehicleModel model(params);
    std::mt19937_64 rng(99);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    for (int trial = 0; trial < 50; ++trial) {
      Vector18d q, u, du;
      RandomState(&rng, &q, &u);
      for (int j = 0; j < kNumDof; ++j) du[j] = 50.0 * unit(rng);
      Matrix18d m_ref;
      Vector18d h_ref;
      ReferenceMassAndBias(model, q, u, &m_ref, &h_ref);
      const Vector18d tau_ref = m_ref * du + h_ref;
      VehicleKinematics kin;
      model.ComputeKinematics(q, &kin);
      ArrowheadMatrix m_fast;
      Vector18d h_fast, m_du, tau;
      model.MassAndBias(kin, u, &m_fast, &h_fast);
      m_fast.Multiply(du, &m_du);
      model.InverseDynamics(kin, u, du, &tau);
      EXPECT_LT(RelativeError(tau, tau_ref), 1e-13) << "trial " << trial;
      EXPECT_LT(RelativeError(tau, m_du + h_fast), 1e-13) << "trial " << trial;
      // Zero accelerations leave h alone.
      model.InverseDynamics(kin, u, Vector18d::Zero(), &tau);
      EXPECT_LT(RelativeError(tau, h_ref), 1e-13) << "trial " << trial;
    }
  }
}

// The integrator's applied forces prune the contact search and build the tyre frame in chassis axes; the
// plain reference projects on every segment in reach and works in the world. Over a rough, steep ground
// (hollows narrower than the wheel, where the nearest point can jump) and random states with every wheel
// near it, both must pick the same segment and give the same forces, with and without fixed segments.
TEST(VehicleModel, FastAppliedForcesMatchTheReference) {
  const VehicleModel model(Reference());
  std::mt19937_64 rng(4242);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::vector<double> z_left(400), z_right(400);
  double level_left = 0.0, level_right = 0.0;
  for (std::size_t k = 0; k < z_left.size(); ++k) {
    level_left += 0.03 * unit(rng);
    level_right += 0.03 * unit(rng);
    z_left[k] = level_left + (k % 9 == 0 ? 0.08 : 0.0);  // narrow ridges
    z_right[k] = level_right - (k % 7 == 0 ? 0.06 : 0.0);  // narrow grooves
  }
  const TrackGround ground = GroundOf(z_left, z_right, -10.0, 0.05);
  const double ground_at_zero = 0.5 * (z_left[200] + z_right[200]);
  int contacts_seen = 0, airborne_seen = 0, kept_out_of_reach = 0, searched_again = 0, touched_down = 0;
  for (int trial = 0; trial < 400; ++trial) {
    Vector18d q = Vector18d::Zero(), u = Vector18d::Zero();
    q[0] = 2.0 * unit(rng);
    q[1] = 0.05 * unit(rng);
    q[2] = ground_at_zero + 0.78 + 0.12 * unit(rng);
    q[3] = 0.08 * unit(rng);
    q[4] = 0.08 * unit(rng);
    q[5] = 0.05 * unit(rng);
    for (int j = 0; j < 6; ++j) u[j] = (j < 3 ? 2.0 : 0.5) * unit(rng);
    u[0] += 5.0;
    for (int i = 0; i < kNumWheels; ++i) {
      q[ArmDof(i)] = 0.25 * unit(rng);
      q[WheelDof(i)] = kPi * unit(rng);
      u[ArmDof(i)] = 2.0 * unit(rng);
      u[WheelDof(i)] = 12.5 + 3.0 * unit(rng);
    }
    VehicleKinematics kin;
    model.ComputeKinematics(q, &kin);
    AppliedForceInputs inputs;
    inputs.ground = &ground;
    for (int i = 0; i < kNumWheels; ++i) inputs.drive_torque_nm[i] = 100.0 * unit(rng);
    std::array<WheelContact, kNumWheels> fast_contacts, ref_contacts;
    // Left over from an earlier evaluation: every field must be written again.
    for (WheelContact& c : fast_contacts) {
      c.in_contact = true;
      c.deflection_m = c.normal_force_n = c.longitudinal_force_n = c.lateral_force_n = 7.0;
      c.slip_ratio = c.slip_angle_rad = c.clearance_m = 7.0;
      c.segment = 7;
      c.point_W_m = c.centre_W_m = Eigen::Vector3d::Constant(7.0);
    }
    Vector18d fast, ref;
    model.AppliedForces(kin, u, inputs, &fast, &fast_contacts);
    ReferenceAppliedForces(model, kin, u, inputs, &ref, &ref_contacts);
    const std::array<WheelContact, kNumWheels> searched = fast_contacts;
    EXPECT_LE((fast - ref).norm(), 1e-12 * ref.norm()) << "trial " << trial;
    for (int i = 0; i < kNumWheels; ++i) {
      EXPECT_EQ(fast_contacts[i].segment, ref_contacts[i].segment) << "trial " << trial << " wheel " << i;
      EXPECT_EQ(fast_contacts[i].in_contact, ref_contacts[i].in_contact) << "trial " << trial << " wheel " << i;
      EXPECT_NEAR(fast_contacts[i].normal_force_n, ref_contacts[i].normal_force_n, 1e-12 * std::abs(ref_contacts[i].normal_force_n) + 1e-9);
      EXPECT_NEAR(fast_contacts[i].longitudinal_force_n, ref_contacts[i].longitudinal_force_n, 1e-12 * std::abs(ref_contacts[i].longitudinal_force_n) + 1e-9);
      EXPECT_NEAR(fast_contacts[i].lateral_force_n, ref_contacts[i].lateral_force_n, 1e-12 * std::abs(ref_contacts[i].lateral_force_n) + 1e-9);
      EXPECT_NEAR(fast_contacts[i].deflection_m, ref_contacts[i].deflection_m, 1e-15);
      EXPECT_LE((fast_contacts[i].point_W_m - ref_contacts[i].point_W_m).norm(), 1e-12);
      EXPECT_NEAR(fast_contacts[i].slip_ratio, ref_contacts[i].slip_ratio, 1e-12);
      EXPECT_NEAR(fast_contacts[i].slip_angle_rad, ref_contacts[i].slip_angle_rad, 1e-12);
      EXPECT_LE((fast_contacts[i].centre_W_m - ref_contacts[i].centre_W_m).norm(), 1e-12);
      if (fast_contacts[i].segment >= 0) EXPECT_EQ(fast_contacts[i].clearance_m, 0.0);
      contacts_seen += ref_contacts[i].in_contact ? 1 : 0;
      airborne_seen += ref_contacts[i].segment < 0 ? 1 : 0;
    }
    // The later Newton iterations keep the segments found (some of them neighbours of the nearest one).
    ContactSearchCache fixed;  // segments only: the clearances of 0 leave the wheels out of reach searched
    for (int i = 0; i < kNumWheels; ++i) {
      fixed.segments[i] = ref_contacts[i].segment < 0 ? -1 : ref_contacts[i].segment + (trial % 3) - 1;
    }
    inputs.search_cache = &fixed;
    model.AppliedForces(kin, u, inputs, &fast, &fast_contacts);
    ReferenceAppliedForces(model, kin, u, inputs, &ref, &ref_contacts);
    EXPECT_LE((fast - ref).norm(), 1e-12 * ref.norm()) << "fixed, trial " << trial;

    // A wheel out of reach at the first iteration keeps the clearance its search proved: after a move shorter
    // than that it stays out of reach without a search, after a longer one it is searched again (and may
    // touch down). Either way the forces and segments are the reference's, which searches every time.
    ContactSearchCache kept;
    kept.Keep(searched);
    for (int i = 0; i < kNumWheels; ++i) {
      EXPECT_EQ(kept.segments[i], searched[i].segment);
      EXPECT_EQ(kept.clearances[i].clearance_m, searched[i].segment < 0 ? searched[i].clearance_m : 0.0);
      EXPECT_GE(searched[i].clearance_m, 0.0);
      EXPECT_LE((searched[i].centre_W_m - ref_contacts[i].centre_W_m).norm(), 1e-12);
    }
    Vector18d q_moved = q;
    q_moved[0] += 1.5e-3 * unit(rng);
    q_moved[2] += trial % 4 == 0 ? -0.02 * std::abs(unit(rng)) : 1.5e-3 * unit(rng);  // some sink by up to 2 cm
    VehicleKinematics kin_moved;
    model.ComputeKinematics(q_moved, &kin_moved);
    inputs.search_cache = &kept;
    model.AppliedForces(kin_moved, u, inputs, &fast, &fast_contacts);
    ReferenceAppliedForces(model, kin_moved, u, inputs, &ref, &ref_contacts);
    EXPECT_LE((fast - ref).norm(), 1e-12 * ref.norm()) << "moved, trial " << trial;
    for (int i = 0; i < kNumWheels; ++i) {
      EXPECT_EQ(fast_contacts[i].segment, ref_contacts[i].segment) << "moved, trial " << trial << " wheel " << i;
      if (kept.segments[i] >= 0) continue;
      const double moved = (fast_contacts[i].centre_W_m - searched[i].centre_W_m).norm();
      kept_out_of_reach += moved < searched[i].clearance_m ? 1 : 0;
      searched_again += moved < searched[i].clearance_m ? 0 : 1;
      touched_down += ref_contacts[i].segment >= 0 ? 1 : 0;
    }
  }
  // Both regimes were exercised, and both sides of the clearance.
  EXPECT_GT(contacts_seen, 400);
  EXPECT_GT(airborne_seen, 200);
  EXPECT_GT(kept_out_of_reach, 20);
  EXPECT_GT(searched_again, 20);
  EXPECT_GT(touched_down, 0);
}

// A vehicle beyond either end of the ground, or whose position is not finite (a state gone NaN), finds no
// ground under any wheel, by both contact searches (the window bounds are clamped before they become
// indices: the sanitized build checks that no conversion overflows).
TEST(VehicleModel, ContactSearchBeyondTheGroundOrFromANonFinitePositionFindsNoGround) {
  const VehicleModel model(Reference());
  const std::vector<double> z_left(200, 0.0), z_right(200, 0.0);
  TrackGround ground = GroundOf(z_left, z_right, -5.0, 0.05);
  std::vector<double> inverse_left, inverse_right;
  ComputeInverseSegmentLength2(z_left.data(), ground.count, ground.dx_m, &inverse_left);
  ComputeInverseSegmentLength2(z_right.data(), ground.count, ground.dx_m, &inverse_right);
  ground.inverse_length2_left = inverse_left.data();
  ground.inverse_length2_right = inverse_right.data();
  // The vehicle level at x, its wheels pressed into the ground were it under them, rolling forward.
  Vector18d fast, ref;
  std::array<WheelContact, kNumWheels> fast_contacts, ref_contacts;
  const auto evaluate_at = [&](double x) {
    Vector18d q = Vector18d::Zero(), u = Vector18d::Zero();
    q[0] = x;
    q[2] = 0.78;
    u[0] = 2.0;
    VehicleKinematics kin;
    model.ComputeKinematics(q, &kin);
    AppliedForceInputs inputs;
    inputs.ground = &ground;
    model.AppliedForces(kin, u, inputs, &fast, &fast_contacts);
    ReferenceAppliedForces(model, kin, u, inputs, &ref, &ref_contacts);
  };
  const double inf = std::numeric_limits<double>::infinity();
  for (const double x : {-100.0, 100.0, 1e300, -1e300, inf, -inf, std::numeric_limits<double>::quiet_NaN()}) {
    evaluate_at(x);
    for (int i = 0; i < kNumWheels; ++i) {
      EXPECT_EQ(fast_contacts[i].segment, -1) << "x " << x << " wheel " << i;
      EXPECT_EQ(ref_contacts[i].segment, -1) << "x " << x << " wheel " << i;
      EXPECT_FALSE(fast_contacts[i].in_contact) << "x " << x << " wheel " << i;
      EXPECT_FALSE(ref_contacts[i].in_contact) << "x " << x << " wheel " << i;
      EXPECT_EQ(fast_contacts[i].normal_force_n, 0.0) << "x " << x << " wheel " << i;
    }
    if (std::abs(x) < 1e3) {  // a finite vehicle off the ground: no tyre forces, springs and drive only
      EXPECT_TRUE(fast.allFinite()) << "x " << x;
      EXPECT_EQ(fast.head<6>(), Vector6d::Zero()) << "x " << x;
      EXPECT_LE((fast - ref).norm(), 1e-12 * ref.norm()) << "x " << x;
    }
  }
  // On the ground the same vehicle stands on every wheel (the test would pass vacuously otherwise).
  evaluate_at(0.0);
  for (int i = 0; i < kNumWheels; ++i) {
    EXPECT_TRUE(fast_contacts[i].in_contact) << "wheel " << i;
    EXPECT_TRUE(ref_contacts[i].in_contact) << "wheel " << i;
  }
}

TEST(VehicleModel, MassMatrixIsSymmetricPositiveDefiniteWithArrowheadStructure) {
  const VehicleModel model(Reference());
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    Vector18d q, u;
    RandomState(&rng, &q, &u);
    Matrix18d m;
    Vector18d h;
    ReferenceMassAndBias(model, q, u, &m, &h);
    EXPECT_LT((m - m.transpose()).norm(), 1e-12 * m.norm());
    const Eigen::SelfAdjointEigenSolver<Matrix18d> eigen(m);
    EXPECT_GT(eigen.eigenvalues().minCoeff(), 1e-3);
    // Pairs couple only through the chassis: the entries between different pairs are zero.
    EXPECT_LT((ArrowheadMatrix::FromDense(m).ToDense() - m).norm(), 1e-12 * m.norm());
    // Total mass on the translational diagonal.
    EXPECT_NEAR(m(0, 0), model.total_mass_kg(), 1e-9);
  }
}

TEST(VehicleModel, BiasIsGravityAloneAtRest) {
  const VehicleModel model(Reference());
  Vector18d q = Vector18d::Zero(), u = Vector18d::Zero();
  Matrix18d m;
  Vector18d h;
  ReferenceMassAndBias(model, q, u, &m, &h);
  EXPECT_NEAR(h[2], model.total_mass_kg() * model.params().gravity_mps2, 1e-9);
  EXPECT_NEAR(h[0], 0.0, 1e-9);
  EXPECT_NEAR(h[1], 0.0, 1e-9);
}

TEST(VehicleModel, KineticEnergyOfPureTranslationIsHalfMassSpeedSquared) {
  const VehicleModel model(Reference());
  Vector18d q = Vector18d::Zero(), u = Vector18d::Zero();
  q[4] = 0.2;
  u[0] = 3.0;
  EXPECT_NEAR(model.KineticEnergy(q, u), 0.5 * model.total_mass_kg() * 9.0, 1e-9);
}

TEST(ArrowheadSolver, SolvesLikeADenseSolver) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> normal(0.0, 1.0);
  Matrix18d dense = Matrix18d::Zero();
  for (int r = 0; r < kNumDof; ++r) {
    for (int c = 0; c < kNumDof; ++c) dense(r, c) = normal(rng);
  }
  ArrowheadMatrix a = ArrowheadMatrix::FromDense(dense);
  for (int i = 0; i < 6; ++i) a.cc(i, i) += 20.0;
  for (int i = 0; i < kNumWheels; ++i) a.pp[i] += 5.0 * Eigen::Matrix2d::Identity();
  const Matrix18d full = a.ToDense();
  Vector18d b;
  for (int j = 0; j < kNumDof; ++j) b[j] = normal(rng);
  ArrowheadSolver solver;
  ASSERT_TRUE(solver.Factorize(a));
  Vector18d x;
  solver.Solve(b, &x);
  EXPECT_LT((full * x - b).norm(), 1e-12 * b.norm());
  Vector18d y;
  a.Multiply(x, &y);
  EXPECT_LT((y - full * x).norm(), 1e-12 * y.norm());
}

TEST(VehicleModel, RejectsInvalidOptions) {
  VehicleModelOptions options;
  options.slip_speed_floor_mps = 0.0;
  EXPECT_THROW(VehicleModel(Reference(), options), std::invalid_argument);
}

}  // namespace
}  // namespace tsa
