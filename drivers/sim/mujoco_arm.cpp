#include "drivers/sim/mujoco_arm.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>

#include <Eigen/Geometry>
#include <mujoco/mujoco.h>

namespace cosmik::sim {
namespace {

void checkSize(const std::vector<double>& values, int dof, const char* field) {
  if (!values.empty() && static_cast<int>(values.size()) != dof)
    throw SimError(std::string("PlantConfig::") + field + ": expected " + std::to_string(dof) +
                   " entries or none, got " + std::to_string(values.size()));
  for (double x : values)
    if (!std::isfinite(x) || x < 0.0)
      throw SimError(std::string("PlantConfig::") + field + ": entries must be finite and >= 0");
}

std::string num(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

std::string vec(const Eigen::Vector3d& v) { return num(v.x()) + " " + num(v.y()) + " " + num(v.z()); }

bool finite(const Eigen::Vector3d& v) { return v.allFinite(); }

/// A file in a fresh private directory under TMPDIR, removed with it on destruction.
class TempDir {
 public:
  TempDir() {
    const char* tmp = std::getenv("TMPDIR");
    std::string pattern = std::string(tmp != nullptr && *tmp != '\0' ? tmp : "/tmp") + "/cosmik-mujoco-XXXXXX";
    if (::mkdtemp(pattern.data()) == nullptr) throw SimError("cannot create a temporary directory " + pattern);
    dir_ = pattern;
  }
  ~TempDir() {
    for (const std::string& f : files_) ::unlink(f.c_str());
    ::rmdir(dir_.c_str());
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::string file(const std::string& name) {
    files_.push_back(dir_ + "/" + name);
    return files_.back();
  }

 private:
  std::string dir_;
  std::vector<std::string> files_;
};

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// Inserts `text` right after the opening tag that starts at `tag_pos` in `xml`; a self-closing
/// tag is opened and closed around it.
void insertIntoElement(std::string& xml, std::size_t tag_pos, const std::string& element, const std::string& text) {
  const std::size_t end = xml.find('>', tag_pos);
  if (end == std::string::npos) throw SimError("MuJoCo's saved model is malformed near <" + element);
  if (xml[end - 1] == '/')
    xml.replace(end - 1, 2, ">" + text + "</" + element + ">");
  else
    xml.insert(end + 1, text);
}

/// The MJCF geoms of `contacts`: capsules into their bodies, boxes into the world body.
std::string withContactGeoms(std::string xml, const model::RobotModel& model, const PlantContacts& contacts) {
  // The geoms change no body's mass or inertia (bodies without an <inertial> would otherwise get
  // theirs from the geoms).
  const std::size_t compiler = xml.find("<compiler");
  if (compiler == std::string::npos) throw SimError("MuJoCo's saved model has no <compiler> element");
  xml.insert(compiler + 9, " inertiafromgeom=\"false\"");

  for (std::size_t k = 0; k < contacts.capsules.size(); ++k) {
    const model::LinkCapsule& c = contacts.capsules[k];
    const std::string what = "PlantContacts::capsules[" + std::to_string(k) + "] (" + c.name + ")";
    if (c.body < 1 || c.body >= static_cast<int>(model.bodies.size()))
      throw SimError(what + ": body " + std::to_string(c.body) + " is not a moving body of the model");
    const geometry::Capsule& g = c.capsule_body;
    if (!finite(g.p0) || !finite(g.p1) || !std::isfinite(g.radius) || g.radius <= 0.0)
      throw SimError(what + ": endpoints must be finite and the radius > 0");
    const std::string& body = model.bodies[static_cast<std::size_t>(c.body)].name;
    const std::size_t tag = xml.find("<body name=\"" + body + "\"");
    if (tag == std::string::npos) throw SimError(what + ": MuJoCo has no body '" + body + "'");
    // contype 1, conaffinity 0: a robot geom collides with the boxes only (contype 0,
    // conaffinity 1), never with another robot geom.
    const std::string common = " size=\"" + num(g.radius) + "\" contype=\"1\" conaffinity=\"0\" group=\"3\"/>";
    const std::string name = "cosmik_capsule_" + std::to_string(k);
    const std::string geom = (g.p1 - g.p0).norm() < 1e-9
                                 ? "<geom name=\"" + name + "\" type=\"sphere\" pos=\"" + vec(g.p0) + "\"" + common
                                 : "<geom name=\"" + name + "\" type=\"capsule\" fromto=\"" + vec(g.p0) + " " +
                                       vec(g.p1) + "\"" + common;
    insertIntoElement(xml, tag, "body", geom);
  }

  std::string boxes;
  for (std::size_t k = 0; k < contacts.obstacles.size(); ++k) {
    const geometry::Box& b = contacts.obstacles[k];
    const std::string what = "PlantContacts::obstacles[" + std::to_string(k) + "]";
    if (!b.X_frame_box.matrix().allFinite() || !finite(b.half_extents) || (b.half_extents.array() <= 0.0).any())
      throw SimError(what + ": the pose must be finite and every half extent > 0");
    const Eigen::Quaterniond q(b.X_frame_box.linear());
    boxes += "<geom name=\"cosmik_obstacle_" + std::to_string(k) + "\" type=\"box\" pos=\"" +
             vec(b.X_frame_box.translation()) + "\" quat=\"" + num(q.w()) + " " + num(q.x()) + " " + num(q.y()) + " " +
             num(q.z()) + "\" size=\"" + vec(b.half_extents) + "\" contype=\"0\" conaffinity=\"1\"/>";
  }
  const std::size_t world = xml.find("<worldbody");
  if (world == std::string::npos) throw SimError("MuJoCo's saved model has no <worldbody>");
  insertIntoElement(xml, world, "worldbody", boxes);
  return xml;
}

/// Copies what the URDF gave every body and joint from `from` into `to` (same bodies and joints,
/// same order): the MJCF MuJoCo saves rounds them to 6 significant digits.
void copyKinematicsAndInertia(const mjModel* from, mjModel* to) {
  const auto copy = [](const mjtNum* src, mjtNum* dst, int n) { std::copy(src, src + n, dst); };
  copy(from->body_pos, to->body_pos, 3 * from->nbody);
  copy(from->body_quat, to->body_quat, 4 * from->nbody);
  copy(from->body_ipos, to->body_ipos, 3 * from->nbody);
  copy(from->body_iquat, to->body_iquat, 4 * from->nbody);
  copy(from->body_mass, to->body_mass, from->nbody);
  copy(from->body_inertia, to->body_inertia, 3 * from->nbody);
  copy(from->jnt_pos, to->jnt_pos, 3 * from->njnt);
  copy(from->jnt_axis, to->jnt_axis, 3 * from->njnt);
  copy(from->jnt_range, to->jnt_range, 2 * from->njnt);
  copy(from->qpos0, to->qpos0, from->nq);
}

/// The model of `urdf` with `contacts` written in (see MujocoArm). Takes ownership of `urdf`.
/// mj_saveLastXML writes the model MuJoCo parsed last in this process: construct plants with
/// contacts from one thread at a time.
mjModel* reloadWithContacts(mjModel* urdf, const std::string& urdf_path, const model::RobotModel& model,
                            const PlantContacts& contacts) {
  struct Owned {
    mjModel* m;
    ~Owned() { mj_deleteModel(m); }
  } original{urdf};
  TempDir tmp;
  const std::string saved = tmp.file("saved.xml");
  char error[1000] = "";
  if (mj_saveLastXML(saved.c_str(), urdf, error, sizeof(error)) == 0)
    throw SimError(urdf_path + ": MuJoCo cannot save the loaded model: " + error);
  const std::string edited = tmp.file("contacts.xml");
  std::ofstream(edited) << withContactGeoms(slurp(saved), model, contacts);
  mjModel* m = mj_loadXML(edited.c_str(), nullptr, error, sizeof(error));
  if (m == nullptr) throw SimError(urdf_path + ": MuJoCo rejected the model with contact geoms: " + error);
  bool same = m->nbody == urdf->nbody && m->njnt == urdf->njnt && m->nq == urdf->nq && m->nv == urdf->nv;
  for (int b = 0; same && b < m->nbody; ++b)
    same = std::string(mj_id2name(m, mjOBJ_BODY, b) ? mj_id2name(m, mjOBJ_BODY, b) : "") ==
           std::string(mj_id2name(urdf, mjOBJ_BODY, b) ? mj_id2name(urdf, mjOBJ_BODY, b) : "");
  if (!same) {
    mj_deleteModel(m);
    throw SimError(urdf_path + ": the model with contact geoms has other bodies or joints than the URDF");
  }
  copyKinematicsAndInertia(urdf, m);
  mjData* d = mj_makeData(m);
  mj_setConst(m, d);  // the derived constants (subtree masses, invweights) from the copied values
  mj_deleteData(d);
  return m;
}

}  // namespace

MujocoArm::MujocoArm(const std::string& urdf_path, const model::RobotModel& model,
                     PlantConfig config) {
  const int dof = model.dof();
  checkSize(config.damping_Nms_rad, dof, "damping_Nms_rad");
  checkSize(config.frictionloss_Nm, dof, "frictionloss_Nm");
  checkSize(config.armature_kgm2, dof, "armature_kgm2");
  if (!std::isfinite(config.timestep_s) || config.timestep_s <= 0.0)
    throw SimError("PlantConfig::timestep_s: must be > 0");

  char error[1000] = "";
  m_ = mj_loadXML(urdf_path.c_str(), nullptr, error, sizeof(error));
  if (m_ == nullptr) throw SimError(urdf_path + ": MuJoCo rejected the model: " + error);
  if (m_->nv != dof) {
    const int nv = m_->nv;
    mj_deleteModel(m_);
    throw SimError(urdf_path + ": MuJoCo model has " + std::to_string(nv) +
                   " degrees of freedom, the robot model " + std::to_string(dof));
  }
  if (!config.contacts.empty()) {
    mjModel* urdf = m_;
    m_ = nullptr;
    m_ = reloadWithContacts(urdf, urdf_path, model, config.contacts);
  }
  for (int i = 0; i < dof; ++i) {
    const std::string& name = model.joints[static_cast<std::size_t>(i)].name;
    const int jnt = mj_name2id(m_, mjOBJ_JOINT, name.c_str());
    if (jnt < 0 || m_->jnt_type[jnt] != mjJNT_HINGE) {
      mj_deleteModel(m_);
      throw SimError(urdf_path + ": joint '" + name + "' is not a MuJoCo hinge joint");
    }
    qpos_adr_.push_back(m_->jnt_qposadr[jnt]);
    dof_adr_.push_back(m_->jnt_dofadr[jnt]);
  }

  m_->opt.timestep = config.timestep_s;
  m_->opt.integrator = mjINT_IMPLICIT;
  tau_max_Nm_.resize(dof);
  for (int i = 0; i < dof; ++i) {
    const int k = dof_adr_[static_cast<std::size_t>(i)];
    const auto si = static_cast<std::size_t>(i);
    m_->dof_damping[k] = config.damping_Nms_rad.empty() ? 0.0 : config.damping_Nms_rad[si];
    m_->dof_frictionloss[k] = config.frictionloss_Nm.empty() ? 0.0 : config.frictionloss_Nm[si];
    m_->dof_armature[k] = config.armature_kgm2.empty() ? 0.0 : config.armature_kgm2[si];
    tau_max_Nm_[i] = model.joints[si].limits.tau_max_Nm;
  }

  d_ = mj_makeData(m_);
  const auto nbody = static_cast<std::size_t>(m_->nbody);
  external_on_.assign(nbody, 0);
  external_f_world_N_.assign(nbody, Eigen::Vector3d::Zero());
  external_p_body_m_.assign(nbody, Eigen::Vector3d::Zero());
  q_rad_ = Eigen::VectorXd::Zero(dof);
  v_rad_s_ = Eigen::VectorXd::Zero(dof);
  tau_applied_Nm_ = Eigen::VectorXd::Zero(dof);
  reset(q_rad_);
}

MujocoArm::~MujocoArm() {
  if (d_ != nullptr) mj_deleteData(d_);
  if (m_ != nullptr) mj_deleteModel(m_);
}

void MujocoArm::reset(const Eigen::VectorXd& q0_rad) {
  mj_resetData(m_, d_);
  for (int i = 0; i < dof(); ++i) d_->qpos[qpos_adr_[static_cast<std::size_t>(i)]] = q0_rad[i];
  mj_forward(m_, d_);
  tau_applied_Nm_.setZero();
  clearExternalForces();
  contact_force_world_N_.setZero();
  contact_count_ = 0;
  readState();
}

void MujocoArm::step(const Eigen::VectorXd& tau_Nm) {
  for (int i = 0; i < dof(); ++i) {
    double tau = tau_Nm[i];
    if (!std::isfinite(tau)) {
      tau = 0.0;
      ++nonfinite_count_;
    } else if (std::abs(tau) > tau_max_Nm_[i]) {
      tau = std::clamp(tau, -tau_max_Nm_[i], tau_max_Nm_[i]);
      ++clamp_count_;
    }
    tau_applied_Nm_[i] = tau;
    d_->qfrc_applied[dof_adr_[static_cast<std::size_t>(i)]] = tau;
  }
  if (any_external_) {
    // Kinematics at the step's start first, so the forces act at their points' current places.
    mj_step1(m_, d_);
    applyExternalForces();
    mj_step2(m_, d_);
  } else {
    mj_step(m_, d_);
  }
  readState();
  readContacts();
  if (observer_ != nullptr) observer_(observer_context_, *this);
}

void MujocoArm::readContacts() {
  contact_force_world_N_.setZero();
  contact_count_ = d_->ncon;
  for (int i = 0; i < d_->ncon; ++i) {
    const mjContact& c = d_->contact[i];
    mjtNum f_contact[6];
    mj_contactForce(m_, d_, i, f_contact);
    // Contact frame rows: normal (from geom1 to geom2), then two tangents; the force is the one
    // geom1 exerts on geom2. Robot geoms have contype 1, the obstacles 0.
    const Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>> frame(c.frame);
    const Eigen::Vector3d f_on_geom2 = frame.transpose() * Eigen::Vector3d(f_contact[0], f_contact[1], f_contact[2]);
    contact_force_world_N_ += m_->geom_contype[c.geom2] != 0 ? f_on_geom2 : Eigen::Vector3d(-f_on_geom2);
  }
}

int MujocoArm::bodyId(const std::string& body_name) const {
  const int id = mj_name2id(m_, mjOBJ_BODY, body_name.c_str());
  if (id <= 0) throw SimError("MuJoCo has no moving body '" + body_name + "'");
  return id;
}

void MujocoArm::setExternalForce(int body, const Eigen::Vector3d& f_world_N, const Eigen::Vector3d& p_world_m) noexcept {
  if (body <= 0 || body >= m_->nbody || !f_world_N.allFinite() || !p_world_m.allFinite()) return;
  const auto b = static_cast<std::size_t>(body);
  mj_kinematics(m_, d_);  // after a step, xpos is still the pose at that step's start
  const Eigen::Map<const Eigen::Vector3d> p_world_body(d_->xpos + 3 * body);
  const Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>> R_world_body(d_->xmat + 9 * body);
  external_on_[b] = 1;
  external_f_world_N_[b] = f_world_N;
  external_p_body_m_[b] = R_world_body.transpose() * (p_world_m - p_world_body);
  any_external_ = true;
}

void MujocoArm::setExternalForceAtOrigin(int body, const Eigen::Vector3d& f_world_N) noexcept {
  if (body <= 0 || body >= m_->nbody || !f_world_N.allFinite()) return;
  const auto b = static_cast<std::size_t>(body);
  external_on_[b] = 1;
  external_f_world_N_[b] = f_world_N;
  external_p_body_m_[b].setZero();
  any_external_ = true;
}

void MujocoArm::clearExternalForces() noexcept {
  std::fill(external_on_.begin(), external_on_.end(), 0);
  any_external_ = false;
  for (int k = 0; k < 6 * m_->nbody; ++k) d_->xfrc_applied[k] = 0.0;
}

void MujocoArm::applyExternalForces() {
  // xfrc_applied is a force and a torque about the body's centre of mass (xipos).
  for (int body = 1; body < m_->nbody; ++body) {
    const auto b = static_cast<std::size_t>(body);
    if (external_on_[b] == 0) continue;
    const Eigen::Map<const Eigen::Vector3d> p_world_body(d_->xpos + 3 * body);
    const Eigen::Map<const Eigen::Vector3d> p_world_com(d_->xipos + 3 * body);
    const Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>> R_world_body(d_->xmat + 9 * body);
    const Eigen::Vector3d p_world_point = p_world_body + R_world_body * external_p_body_m_[b];
    const Eigen::Vector3d& f = external_f_world_N_[b];
    Eigen::Map<Eigen::Vector3d>(d_->xfrc_applied + 6 * body) = f;
    Eigen::Map<Eigen::Vector3d>(d_->xfrc_applied + 6 * body + 3) = (p_world_point - p_world_com).cross(f);
  }
}

double MujocoArm::time_s() const { return d_->time; }
double MujocoArm::timestep_s() const { return m_->opt.timestep; }

void MujocoArm::readState() {
  for (int i = 0; i < dof(); ++i) {
    q_rad_[i] = d_->qpos[qpos_adr_[static_cast<std::size_t>(i)]];
    v_rad_s_[i] = d_->qvel[dof_adr_[static_cast<std::size_t>(i)]];
  }
}

}  // namespace cosmik::sim
