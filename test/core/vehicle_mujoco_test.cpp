// Cross-check of the equations of motion against MuJoCo (an independent engine, Debian's libmujoco-dev) on
// the same vehicle, written as MJCF from the same YAML.
//
// Convention: MuJoCo's free joint has qvel = [linear velocity of the body origin in the world frame,
// angular velocity in the body's local frame], and the dofs
// come in tree order [free 6, arm 0, wheel 0, arm 1, wheel 1, ...]. Ours: u = [v in C, omega in C, arms,
// wheels]. With qvel = T(q) u, T = blockdiag(R, I) up to the permutation, and d/dt qvel = T du/dt + Tdot u:
//   M_ours = T^T M_mj T,   h_ours = T^T (qfrc_bias + M_mj Tdot u),   Tdot u = [R (omega x v), 0].
#include <mujoco/mujoco.h>

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "terrain_speed_arbiter/core/common/units.h"
#include "terrain_speed_arbiter/core/dynamics/vehicle_mjcf.h"
#include "terrain_speed_arbiter/core/dynamics/vehicle_model.h"
#include "vehicle_model_reference.h"

namespace tsa {
namespace {

class MujocoModel {
 public:
  explicit MujocoModel(const std::string& xml) {
    const std::string path = testing::TempDir() + "tsa_vehicle_mujoco_test.xml";
    std::ofstream(path) << xml;
    char error[1000] = "";
    model_ = mj_loadXML(path.c_str(), nullptr, error, sizeof(error));
    std::remove(path.c_str());
    if (model_ == nullptr) {
      ADD_FAILURE() << "MuJoCo rejected the MJCF: " << error;
      return;
    }
    data_ = mj_makeData(model_);
  }
  ~MujocoModel() {
    if (data_ != nullptr) mj_deleteData(data_);
    if (model_ != nullptr) mj_deleteModel(model_);
  }
  mjModel* model() const { return model_; }
  mjData* data() const { return data_; }

 private:
  mjModel* model_ = nullptr;
  mjData* data_ = nullptr;
};

// Column j of T in MuJoCo's dof order for our coordinate k (permutation part of the map).
int MujocoDof(int k) {
  if (k < 6) return k;
  if (k < 12) return 6 + 2 * (k - 6);
  return 7 + 2 * (k - 12);
}

TEST(VehicleMujoco, MassMatrixAndBiasMatchMujocoOnRandomStates) {
  const VehicleParams params = LoadVehicleParams(std::string(TSA_SOURCE_DIR) + "/config/vehicle_666.yaml").params;
  const VehicleModel model(params);
  MujocoModel mj(VehicleMjcf(params));
  ASSERT_NE(mj.model(), nullptr);
  ASSERT_EQ(mj.model()->nv, kNumDof);
  ASSERT_EQ(mj.model()->nq, kNumDof + 1);

  std::mt19937_64 rng(424242);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int trial = 0; trial < 25; ++trial) {
    Vector18d q, u;
    for (int j = 0; j < 3; ++j) q[j] = 10.0 * unit(rng);
    q[3] = 0.7 * unit(rng);
    q[4] = 0.7 * unit(rng);
    q[5] = kPi * unit(rng);
    for (int i = 0; i < kNumWheels; ++i) {
      q[ArmDof(i)] = 0.4 * unit(rng);
      q[WheelDof(i)] = kPi * unit(rng);
    }
    for (int j = 0; j < 3; ++j) u[j] = 6.0 * unit(rng);
    for (int j = 3; j < 6; ++j) u[j] = 2.0 * unit(rng);
    for (int i = 0; i < kNumWheels; ++i) {
      u[ArmDof(i)] = 3.0 * unit(rng);
      u[WheelDof(i)] = 25.0 * unit(rng);
    }
    const Eigen::Matrix3d r = ChassisRotation(q[3], q[4], q[5]);
    const Eigen::Quaterniond quat(r);

    mjData* d = mj.data();
    d->qpos[0] = q[0];
    d->qpos[1] = q[1];
    d->qpos[2] = q[2];
    d->qpos[3] = quat.w();
    d->qpos[4] = quat.x();
    d->qpos[5] = quat.y();
    d->qpos[6] = quat.z();
    Eigen::Matrix<double, kNumDof, kNumDof> t = Eigen::Matrix<double, kNumDof, kNumDof>::Zero();
    t.block<3, 3>(0, 0) = r;
    t.block<3, 3>(3, 3).setIdentity();
    for (int i = 0; i < kNumWheels; ++i) {
      d->qpos[7 + 2 * i] = q[ArmDof(i)];
      d->qpos[8 + 2 * i] = q[WheelDof(i)];
      t(MujocoDof(ArmDof(i)), ArmDof(i)) = 1.0;
      t(MujocoDof(WheelDof(i)), WheelDof(i)) = 1.0;
    }
    const Vector18d qvel = t * u;
    for (int j = 0; j < kNumDof; ++j) d->qvel[j] = qvel[j];
    mj_forward(mj.model(), d);

    Eigen::Matrix<double, kNumDof, kNumDof, Eigen::RowMajor> m_mj;
    mj_fullM(mj.model(), m_mj.data(), d->qM);
    Vector18d bias_mj;
    for (int j = 0; j < kNumDof; ++j) bias_mj[j] = d->qfrc_bias[j];
    Vector18d t_dot_u = Vector18d::Zero();
    t_dot_u.head<3>() = r * u.segment<3>(3).cross(u.head<3>());
    const Matrix18d m_expected = t.transpose() * m_mj * t;
    const Vector18d h_expected = t.transpose() * (bias_mj + m_mj * t_dot_u);

    VehicleKinematics kin;
    model.ComputeKinematics(q, &kin);
    ArrowheadMatrix m_fast;
    Vector18d h_fast;
    model.MassAndBias(kin, u, &m_fast, &h_fast);
    Matrix18d m_ref;
    Vector18d h_ref;
    ReferenceMassAndBias(model, q, u, &m_ref, &h_ref);

    EXPECT_LE((m_fast.ToDense() - m_expected).norm() / m_expected.norm(), 1e-10) << "trial " << trial;
    EXPECT_LE((h_fast - h_expected).norm() / h_expected.norm(), 1e-10) << "trial " << trial;
    EXPECT_LE((m_ref - m_expected).norm() / m_expected.norm(), 1e-10) << "trial " << trial;
    EXPECT_LE((h_ref - h_expected).norm() / h_expected.norm(), 1e-10) << "trial " << trial;
    if (trial == 0) {
      std::printf("trial 0: |dM|/|M| = %.3g, |dh|/|h| = %.3g\n",
                  (m_fast.ToDense() - m_expected).norm() / m_expected.norm(),
                  (h_fast - h_expected).norm() / h_expected.norm());
    }
  }
}

TEST(VehicleMujoco, FullMjcfWithSuspensionGeomsAndDriveLoads) {
  const VehicleParams params = LoadVehicleParams(std::string(TSA_SOURCE_DIR) + "/config/vehicle_666.yaml").params;
  MjcfOptions options;
  options.suspension = true;
  options.wheel_geoms = true;
  options.drive = true;
  options.ground_columns = 200;
  MujocoModel mj(VehicleMjcf(params, options));
  ASSERT_NE(mj.model(), nullptr);
  EXPECT_EQ(mj.model()->nv, kNumDof);
  EXPECT_EQ(mj.model()->ntendon, kNumWheels);
  EXPECT_EQ(mj.model()->nu, kNumWheels);
  // At the design configuration each spring is compressed to the length that carries 3205 N.
  mj_forward(mj.model(), mj.data());
  const VehicleModel model(params);
  VehicleKinematics kin;
  model.ComputeKinematics(Vector18d::Zero(), &kin);
  for (int i = 0; i < kNumWheels; ++i) EXPECT_NEAR(mj.data()->ten_length[i], model.SpringLength(kin, i), 1e-12);
}

}  // namespace
}  // namespace tsa
