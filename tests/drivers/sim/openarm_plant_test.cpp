// The simulated OpenArm against its URDF: what MuJoCo computes from planner/robots/openarm's
// URDF (masses, inertias, joint ranges, the mass matrix, gravity) against urdfdom's reading of
// the same file and the planner's own dynamics, and the plant's actuators within the URDF's
// effort limits with the plant of drivers/arm/openarm.yaml.
#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>
#include <urdf_parser/urdf_parser.h>

#include "drivers/sim/mujoco_arm.hpp"
#include "drivers/sim/plant_yaml.hpp"
#include "planner/model/dynamics.hpp"
#include "planner/model/robot_description.hpp"

namespace cosmik::sim {
namespace {

std::string source(const std::string& rel) { return std::string(COSMIK_SOURCE_DIR) + "/" + rel; }
const std::string kUrdf = source("planner/robots/openarm/openarm.urdf");

struct MjModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct MjDataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};

class OpenArmPlant : public ::testing::Test {
 protected:
  void SetUp() override {
    char error[1000] = "";
    m.reset(mj_loadXML(kUrdf.c_str(), nullptr, error, sizeof error));
    ASSERT_NE(m, nullptr) << error;
    d.reset(mj_makeData(m.get()));
    urdf = urdf::parseURDFFile(kUrdf);
    ASSERT_NE(urdf, nullptr);
  }
  std::unique_ptr<mjModel, MjModelDeleter> m;
  std::unique_ptr<mjData, MjDataDeleter> d;
  urdf::ModelInterfaceSharedPtr urdf;
  model::RobotDescription desc = model::loadRobotDescription(source("planner/robots/openarm/openarm.yaml"));
};

// Every link a body (fusestatic off) with urdfdom's mass, centre of mass and principal inertias.
TEST_F(OpenArmPlant, BodiesCarryTheUrdfsInertials) {
  double total_kg = 0.0;
  int with_inertia = 0;
  for (const auto& [name, link] : urdf->links_) {
    const int b = mj_name2id(m.get(), mjOBJ_BODY, name.c_str());
    ASSERT_GT(b, 0) << name;
    if (!link->inertial) continue;
    ++with_inertia;
    const urdf::Inertial& in = *link->inertial;
    total_kg += in.mass;
    EXPECT_NEAR(m->body_mass[b], in.mass, 1e-12 * in.mass) << name;
    // MuJoCo keeps the inertia frame (body_ipos, body_iquat) and its principal moments.
    double rpy[3];
    in.origin.rotation.getRPY(rpy[0], rpy[1], rpy[2]);
    ASSERT_EQ(std::abs(rpy[0]) + std::abs(rpy[1]) + std::abs(rpy[2]), 0.0) << name;
    EXPECT_NEAR(m->body_ipos[3 * b + 0], in.origin.position.x, 1e-12) << name;
    EXPECT_NEAR(m->body_ipos[3 * b + 1], in.origin.position.y, 1e-12) << name;
    EXPECT_NEAR(m->body_ipos[3 * b + 2], in.origin.position.z, 1e-12) << name;
    Eigen::Matrix3d I;
    I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    Eigen::Vector3d urdf_moments = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I).eigenvalues();
    Eigen::Vector3d mj_moments(m->body_inertia[3 * b], m->body_inertia[3 * b + 1], m->body_inertia[3 * b + 2]);
    std::sort(mj_moments.data(), mj_moments.data() + 3);
    EXPECT_LT((mj_moments - urdf_moments).cwiseAbs().maxCoeff(), 1e-9 * urdf_moments.maxCoeff()) << name;
  }
  EXPECT_EQ(with_inertia, 9);  // link0..link7 and the hand; link8 and the TCP are frames
  EXPECT_NEAR(mj_getTotalmass(m.get()), total_kg, 1e-12);
}

// Joint ranges as the URDF gives them, and MuJoCo's mass matrix and gravity equal the planner's
// RNEA (its own URDF loading, fixed joints folded in) at the demo's bin poses.
TEST_F(OpenArmPlant, MassMatrixAndGravityEqualThePlannersDynamics) {
  ASSERT_EQ(m->nv, 7);
  for (int j = 0; j < 7; ++j) {
    const model::Joint& joint = desc.model.joints[static_cast<std::size_t>(j)];
    const int id = mj_name2id(m.get(), mjOBJ_JOINT, joint.name.c_str());
    ASSERT_GE(id, 0) << joint.name;
    const urdf::JointConstSharedPtr uj = urdf->getJoint(joint.name);
    EXPECT_DOUBLE_EQ(m->jnt_range[2 * id], uj->limits->lower) << joint.name;
    EXPECT_DOUBLE_EQ(m->jnt_range[2 * id + 1], uj->limits->upper) << joint.name;
  }
  model::RneaWorkspace ws(7);
  Eigen::VectorXd g(7), column(7);
  for (const Eigen::VectorXd& q : {desc.ready_pose_rad, Eigen::VectorXd((Eigen::VectorXd(7) << -0.42, 0.66, 0.57, 1.47, 0.59, -0.54, 1.09).finished())}) {
    mj_resetData(m.get(), d.get());
    for (int j = 0; j < 7; ++j) d->qpos[m->jnt_qposadr[j]] = q[j];
    mj_forward(m.get(), d.get());
    Eigen::Matrix<double, 7, 7, Eigen::RowMajor> M_mj;
    mj_fullM(m.get(), M_mj.data(), d->qM);
    model::gravityTorque(desc.model, q, g, ws);
    Eigen::Matrix<double, 7, 7> M_rnea;
    for (int j = 0; j < 7; ++j) {
      model::inverseDynamics(desc.model, q, Eigen::VectorXd::Zero(7), Eigen::VectorXd::Unit(7, j), column, ws);
      M_rnea.col(j) = column - g;
    }
    const Eigen::Map<const Eigen::VectorXd> bias(d->qfrc_bias, 7);  // gravity at v = 0
    std::printf("q = [%s]: diag M = [%s] kg m^2, gravity = [%s] N m\n",
                [&] { std::string s; for (int j = 0; j < 7; ++j) s += (j ? ", " : "") + std::to_string(q[j]).substr(0, 5); return s; }().c_str(),
                [&] { std::string s; for (int j = 0; j < 7; ++j) s += (j ? ", " : "") + std::to_string(M_mj(j, j)).substr(0, 6); return s; }().c_str(),
                [&] { std::string s; for (int j = 0; j < 7; ++j) s += (j ? ", " : "") + std::to_string(bias[j]).substr(0, 6); return s; }().c_str());
    // MuJoCo keeps each inertia as principal moments and axes (body_inertia, body_iquat): the
    // round trip costs about 1e-8 of the largest entry (a modelling error costs 1e-4 and more).
    EXPECT_LT((M_mj - M_rnea).cwiseAbs().maxCoeff(), 5e-8 * M_rnea.cwiseAbs().maxCoeff());
    EXPECT_LT((bias - g).cwiseAbs().maxCoeff(), 1e-10);
  }
}

// The plant of drivers/arm/openarm.yaml: its torques end at the URDF's effort limits (the
// motors' peak torques, inside their MIT ranges) and its plant loads.
TEST_F(OpenArmPlant, ActuatorsStayWithinTheEffortLimits) {
  const PlantConfig plant = loadPlantConfigFile(source("drivers/arm/openarm.yaml"), 7);
  ASSERT_EQ(plant.armature_kgm2.size(), 7u);
  MujocoArm arm(desc.urdf_path, desc.model, plant);
  arm.reset(desc.ready_pose_rad);
  arm.step(Eigen::VectorXd::Constant(7, 100.0));
  const double effort[7] = {40, 40, 27, 27, 7, 7, 7};
  for (int j = 0; j < 7; ++j) EXPECT_DOUBLE_EQ(arm.appliedTorque()[j], effort[j]) << j;
  EXPECT_EQ(arm.clampCount(), 7);
  arm.step(Eigen::VectorXd::Constant(7, -3.0));
  for (int j = 0; j < 7; ++j) EXPECT_DOUBLE_EQ(arm.appliedTorque()[j], -3.0) << j;
  EXPECT_EQ(arm.clampCount(), 7);
}

}  // namespace
}  // namespace cosmik::sim
