#include "planner/model/dynamics.hpp"

#include <Eigen/Geometry>

namespace cosmik::model {
namespace {

/// Shared RNEA pass; a null `v` or `a` stands for a zero vector.
void rnea(const RobotModel& model, const Eigen::VectorXd& q, const Eigen::VectorXd* v,
          const Eigen::VectorXd* a, Eigen::VectorXd& tau, RneaWorkspace& ws) {
  const int dof = model.dof();
  if (static_cast<int>(ws.bodies.size()) != dof + 1) ws.bodies.resize(dof + 1);
  if (tau.size() != dof) tau.resize(dof);

  // Base: fixed, so gravity enters as an upward acceleration of the base (Luh-Walker-Paul).
  RneaWorkspace::BodyState& base = ws.bodies[0];
  base.w.setZero();
  base.wd.setZero();
  base.a = -model.gravity_world;

  // Outward pass: velocities and accelerations of each body, in its own frame.
  for (int i = 0; i < dof; ++i) {
    const Joint& joint = model.joints[i];
    const RneaWorkspace::BodyState& parent = ws.bodies[i];
    RneaWorkspace::BodyState& body = ws.bodies[i + 1];
    body.R_parent_body =
        joint.X_parent_child0.linear() *
        Eigen::AngleAxisd(q[i], joint.axis_child).toRotationMatrix();
    const Eigen::Matrix3d R_body_parent = body.R_parent_body.transpose();
    const Eigen::Vector3d& p = joint.X_parent_child0.translation();  // body origin in parent

    const double qd = v ? (*v)[i] : 0.0;
    const double qdd = a ? (*a)[i] : 0.0;
    const Eigen::Vector3d w_in = R_body_parent * parent.w;
    body.w = w_in + joint.axis_child * qd;
    body.wd = R_body_parent * parent.wd + joint.axis_child * qdd + w_in.cross(joint.axis_child * qd);
    body.a = R_body_parent *
             (parent.a + parent.wd.cross(p) + parent.w.cross(parent.w.cross(p)));
  }

  // Inward pass: net force on each body at its CoM, then joint reactions from tip to base.
  Eigen::Vector3d f_child = Eigen::Vector3d::Zero();  // force of body i+2 on i+1, in frame i+2
  Eigen::Vector3d n_child = Eigen::Vector3d::Zero();
  for (int i = dof; i >= 1; --i) {
    const Body& inertial = model.bodies[i];
    RneaWorkspace::BodyState& body = ws.bodies[i];
    const Eigen::Vector3d& c = inertial.p_body_com;
    const Eigen::Vector3d a_com = body.a + body.wd.cross(c) + body.w.cross(body.w.cross(c));
    const Eigen::Vector3d F = inertial.mass_kg * a_com;
    const Eigen::Vector3d N =
        inertial.I_com_body * body.wd + body.w.cross(inertial.I_com_body * body.w);

    body.f = F;
    body.n = N + c.cross(F);
    if (i < dof) {
      const RneaWorkspace::BodyState& child = ws.bodies[i + 1];
      const Eigen::Vector3d f_c = child.R_parent_body * f_child;
      body.f += f_c;
      body.n += child.R_parent_body * n_child +
                model.joints[i].X_parent_child0.translation().cross(f_c);
    }
    tau[i - 1] = body.n.dot(model.joints[i - 1].axis_child);
    f_child = body.f;
    n_child = body.n;
  }
}

/// [v]x: the matrix with [v]x w = v x w.
Eigen::Matrix3d crossMatrix(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return S;
}

}  // namespace

void inverseDynamics(const RobotModel& model, const Eigen::VectorXd& q_rad,
                     const Eigen::VectorXd& v_rad_s, const Eigen::VectorXd& a_rad_s2,
                     Eigen::VectorXd& tau_Nm, RneaWorkspace& ws) {
  rnea(model, q_rad, &v_rad_s, &a_rad_s2, tau_Nm, ws);
}

void gravityTorque(const RobotModel& model, const Eigen::VectorXd& q_rad, Eigen::VectorXd& tau_Nm,
                   RneaWorkspace& ws) {
  rnea(model, q_rad, nullptr, nullptr, tau_Nm, ws);
}

void massMatrix(const RobotModel& model, const Eigen::VectorXd& q_rad, Eigen::MatrixXd& M,
                CrbaWorkspace& ws) {
  const int dof = model.dof();
  if (static_cast<int>(ws.bodies.size()) != dof + 1) ws.bodies.resize(dof + 1);
  if (M.rows() != dof || M.cols() != dof) M.resize(dof, dof);

  // Each body's own inertia about its origin, in its frame.
  for (int i = 1; i <= dof; ++i) {
    const Joint& joint = model.joints[i - 1];
    const Body& inertial = model.bodies[i];
    CrbaWorkspace::Composite& c = ws.bodies[i];
    c.R_parent_body = joint.X_parent_child0.linear() *
                      Eigen::AngleAxisd(q_rad[i - 1], joint.axis_child).toRotationMatrix();
    const Eigen::Vector3d& com = inertial.p_body_com;
    c.mass_kg = inertial.mass_kg;
    c.h = inertial.mass_kg * com;
    c.I_o = inertial.I_com_body +
            inertial.mass_kg * (com.squaredNorm() * Eigen::Matrix3d::Identity() - com * com.transpose());
  }
  // Inward pass: add each composite into its parent's (parallel-axis theorem about the parent's
  // origin, with the first moment: I_o' = R I_o R^T - m [p]x[p]x - [p]x[Rh]x - [Rh]x[p]x).
  for (int i = dof; i >= 2; --i) {
    const CrbaWorkspace::Composite& child = ws.bodies[i];
    CrbaWorkspace::Composite& parent = ws.bodies[i - 1];
    const Eigen::Vector3d& p = model.joints[i - 1].X_parent_child0.translation();
    const Eigen::Vector3d h_rot = child.R_parent_body * child.h;
    const Eigen::Matrix3d P = crossMatrix(p);
    const Eigen::Matrix3d H = crossMatrix(h_rot);
    parent.I_o += child.R_parent_body * child.I_o * child.R_parent_body.transpose() -
                  child.mass_kg * P * P - P * H - H * P;
    parent.h += h_rot + child.mass_kg * p;
    parent.mass_kg += child.mass_kg;
  }
  // Column i: the force and moment joint i's unit acceleration takes on composite i (the axis
  // passes through the body origin: moment I_o axis, force axis x h), carried inward to every
  // joint j < i; M(j, i) is that moment's component along axis j.
  for (int i = 1; i <= dof; ++i) {
    const CrbaWorkspace::Composite& c = ws.bodies[i];
    const Eigen::Vector3d& axis = model.joints[i - 1].axis_child;
    Eigen::Vector3d f = axis.cross(c.h);
    Eigen::Vector3d n = c.I_o * axis;
    M(i - 1, i - 1) = n.dot(axis);
    for (int j = i - 1; j >= 1; --j) {
      const CrbaWorkspace::Composite& body = ws.bodies[j + 1];
      f = body.R_parent_body * f;
      n = body.R_parent_body * n + model.joints[j].X_parent_child0.translation().cross(f);
      M(j - 1, i - 1) = n.dot(model.joints[j - 1].axis_child);
      M(i - 1, j - 1) = M(j - 1, i - 1);
    }
  }
}

}  // namespace cosmik::model
