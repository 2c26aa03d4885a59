#pragma once
// The optimal control problem of one GB-MPC step, transcribed for Ipopt by multiple shooting.
//
// Variables z = (a_0 .. a_{T-1}, q_1, v_1 .. q_T, v_T): the joint accelerations held over each
// stage and the states at the stage ends. Constraints: the double integrator the plans are
// executed with (control::samplePlan), q_{t+1} = q_t + v_t dt + a_t dt^2 / 2 and
// v_{t+1} = v_t + a_t dt from the fixed start (q_0, v_0); every distance pair at every stage end,
// clearance(q_t) >= d_th; joint position, speed and acceleration limits as variable bounds.
// Cost: the MPPI planner's, stage by stage (mppi::VanillaScorer without its penalties):
//   sum_{t=1..T} gamma^(t-1) (w_pos |rho_t|^2 + w_rot |omega_t|^2 + w_q |q_t - q_ref|^2
//                             + w_v |v_t|^2 + w_u |a_{t-1}|^2)
//   + gamma^T (w_pos_T |rho_T|^2 + w_rot_T |omega_T|^2 + w_q |q_T - q_ref|^2 + w_v_T |v_T|^2)
// plus sum_{t=1..T-1} gamma^t w_rate |a_t - a_{t-1}|^2 (GbmpcOptions::control_rate_weight says why).
// The Hessian handed to Ipopt is the Gauss-Newton one of these least squares (J^T W J of the goal
// residual, the quadratic terms exact); the constraints' curvature is left out (the dynamics are
// linear, the distances' second derivatives are not modelled), as constrained SQP solvers for
// robot MPC such as the paper's do.
#include <chrono>
#include <cmath>
#include <vector>

#include <IpTNLP.hpp>

#include "planner/gbmpc/clearance_constraints.hpp"
#include "planner/gbmpc/goal_residual.hpp"
#include "planner/gbmpc/solve_status.hpp"

namespace cosmik::gbmpc {

/// The parts of the problem that stay fixed between steps.
struct OcpDefinition {
  int dof = 0;
  int horizon = 0;                                        ///< T, stages
  double dt_s = 0.02;                                     ///< stage duration. [s]
  double discount = 1.0;                                  ///< gamma. [-]
  double safety_margin_m = 0.0;                           ///< d_th. [m]
  double w_pos = 0, w_rot = 0, w_pos_T = 0, w_rot_T = 0;  ///< goal weights. [1/m^2], [1/rad^2]
  double w_q = 0, w_v = 0, w_v_T = 0, w_u = 0;            ///< [1/rad^2], [s^2/rad^2], [s^4/rad^2]
  double w_rate = 0;                                      ///< [s^4/rad^2]
  Eigen::VectorXd q_min_rad, q_max_rad, v_max_rad_s, a_max_rad_s2;
};

class OcpNlp : public Ipopt::TNLP {
 public:
  using Index = Ipopt::Index;
  using Number = Ipopt::Number;

  OcpNlp(const model::RobotDescription& robot, const OcpDefinition& def, ClearanceConstraints& clearances,
         GoalResidual& goal);

  /// The step's start state and posture reference; sizes the problem to the clearance pairs
  /// of the current scene. Then fill guess() (n values, the variable order above).
  void setStep(const Eigen::VectorXd& q0_rad, const Eigen::VectorXd& v0_rad_s, const Eigen::VectorXd& q_ref_rad);
  [[nodiscard]] std::vector<double>& guess() { return guess_; }
  /// The accelerations of the first `stages` stages are fixed to their guess: the arm executes
  /// them while the solve runs.
  void fixControls(int stages) { fixed_stages_ = stages; }
  /// The solve stops before an iteration that would end past `deadline` (as long as the last one).
  void setDeadline(std::chrono::steady_clock::time_point deadline) {
    deadline_ = deadline;
    last_iteration_end_ = std::chrono::steady_clock::now();
  }

  [[nodiscard]] int variableCount() const;
  [[nodiscard]] int constraintCount() const;
  /// Index of a_t[j] (t in [0, T)), q_t[j] and v_t[j] (t in [1, T]) in z.
  [[nodiscard]] int ia(int t, int j) const { return t * def_.dof + j; }
  [[nodiscard]] int iq(int t, int j) const { return def_.horizon * def_.dof + (t - 1) * 2 * def_.dof + j; }
  [[nodiscard]] int iv(int t, int j) const { return iq(t, j) + def_.dof; }

  // Results of the last solve.
  [[nodiscard]] const std::vector<double>& solution() const { return x_; }
  [[nodiscard]] SolveStatus status() const { return status_; }
  [[nodiscard]] int iterations() const { return iterations_; }
  [[nodiscard]] double objective() const { return objective_; }
  /// Largest violation of a constraint (dynamics [m], [m/s]; clearance below d_th [m]) at the
  /// solution.
  [[nodiscard]] double constraintViolation() const { return violation_; }

  // ---- Ipopt::TNLP ----------------------------------------------------------------------
  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag, IndexStyleEnum& index_style) override;
  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l, Number* g_u) override;
  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number* z_L, Number* z_U, Index m,
                          bool init_lambda, Number* lambda) override;
  bool eval_f(Index n, const Number* x, bool new_x, Number& obj_value) override;
  bool eval_grad_f(Index n, const Number* x, bool new_x, Number* grad_f) override;
  bool eval_g(Index n, const Number* x, bool new_x, Index m, Number* g) override;
  bool eval_jac_g(Index n, const Number* x, bool new_x, Index m, Index nele_jac, Index* iRow, Index* jCol,
                  Number* values) override;
  bool eval_h(Index n, const Number* x, bool new_x, Number obj_factor, Index m, const Number* lambda, bool new_lambda,
              Index nele_hess, Index* iRow, Index* jCol, Number* values) override;
  bool intermediate_callback(Ipopt::AlgorithmMode mode, Index iter, Number obj_value, Number inf_pr, Number inf_du,
                             Number mu, Number d_norm, Number regularization_size, Number alpha_du, Number alpha_pr,
                             Index ls_trials, const Ipopt::IpoptData* ip_data,
                             Ipopt::IpoptCalculatedQuantities* ip_cq) override;
  void finalize_solution(Ipopt::SolverReturn status, Index n, const Number* x, const Number* z_L, const Number* z_U,
                         Index m, const Number* g, const Number* lambda, Number obj_value,
                         const Ipopt::IpoptData* ip_data, Ipopt::IpoptCalculatedQuantities* ip_cq) override;

 private:
  /// Weights of stage t in [1, T] (the terminal folded into stage T).
  struct StageWeights {
    double pos, rot, q, v, u;
  };
  [[nodiscard]] StageWeights stageWeights(int t) const;
  /// Weight of |a_t - a_{t-1}|^2, t in [1, T).
  [[nodiscard]] double rateWeight(int t) const { return std::pow(def_.discount, t) * def_.w_rate; }
  /// Kinematics, goal residuals and clearances at x (with their derivatives when asked), cached
  /// until x changes.
  void evaluateAt(const Number* x, bool new_x, bool derivatives);
  [[nodiscard]] Eigen::Map<const Eigen::VectorXd> qAt(const Number* x, int t) const;

  const model::RobotDescription& robot_;
  const OcpDefinition& def_;
  ClearanceConstraints& clearances_;
  GoalResidual& goal_;
  BodyJacobians jacobians_;
  int pairs_ = 0;
  int fixed_stages_ = 0;

  Eigen::VectorXd q0_, v0_, q_ref_;
  std::vector<double> guess_;
  std::chrono::steady_clock::time_point deadline_ = std::chrono::steady_clock::time_point::max();
  std::chrono::steady_clock::time_point last_iteration_end_{};

  // Cache at the last x, per stage end t = 1..T (index t - 1).
  bool have_values_ = false, have_derivatives_ = false;
  std::vector<std::vector<Eigen::Isometry3d>> X_world_body_;
  std::vector<Vector6d> error_;
  std::vector<Jacobian6d> J_error_;
  std::vector<double> clearance_m_;  ///< [stage][pair]
  std::vector<double> grad_;         ///< [stage][pair][joint]
  Eigen::VectorXd q_scratch_;

  std::vector<double> x_;
  SolveStatus status_ = SolveStatus::kFailed;
  int iterations_ = 0;
  double objective_ = 0.0;
  double violation_ = 0.0;
};

}  // namespace cosmik::gbmpc
