#include "planner/gbmpc/ocp_nlp.hpp"

#include <algorithm>
#include <cmath>

#include "planner/model/kinematics.hpp"

namespace cosmik::gbmpc {

const char* toString(SolveStatus s) {
  switch (s) {
    case SolveStatus::kConverged: return "converged";
    case SolveStatus::kIterationLimit: return "iteration limit";
    case SolveStatus::kTimeLimit: return "time limit";
    case SolveStatus::kInfeasible: return "infeasible";
    case SolveStatus::kFailed: return "failed";
  }
  return "?";
}

OcpNlp::OcpNlp(const model::RobotDescription& robot, const OcpDefinition& def, ClearanceConstraints& clearances,
               GoalResidual& goal)
    : robot_(robot), def_(def), clearances_(clearances), goal_(goal), jacobians_(robot.model) {}

void OcpNlp::setStep(const Eigen::VectorXd& q0_rad, const Eigen::VectorXd& v0_rad_s, const Eigen::VectorXd& q_ref_rad) {
  q0_ = q0_rad;
  v0_ = v0_rad_s;
  q_ref_ = q_ref_rad;
  pairs_ = clearances_.pairCount();
  const auto T = static_cast<std::size_t>(def_.horizon);
  X_world_body_.resize(T);
  error_.resize(T);
  J_error_.resize(T);
  clearance_m_.resize(T * static_cast<std::size_t>(pairs_));
  grad_.resize(clearance_m_.size() * static_cast<std::size_t>(def_.dof));
  guess_.resize(static_cast<std::size_t>(variableCount()));
  have_values_ = have_derivatives_ = false;
  // Nothing of the last solve stands for this one until Ipopt finalizes it.
  x_.clear();
  status_ = SolveStatus::kFailed;
  iterations_ = 0;
}

int OcpNlp::variableCount() const { return 3 * def_.horizon * def_.dof; }
int OcpNlp::constraintCount() const { return def_.horizon * (2 * def_.dof + pairs_); }

OcpNlp::StageWeights OcpNlp::stageWeights(int t) const {
  const double g = std::pow(def_.discount, t - 1);
  StageWeights w{g * def_.w_pos, g * def_.w_rot, g * def_.w_q, g * def_.w_v, g * def_.w_u};
  if (t == def_.horizon) {
    const double gT = g * def_.discount;
    w.pos += gT * def_.w_pos_T;
    w.rot += gT * def_.w_rot_T;
    w.q += gT * def_.w_q;
    w.v += gT * def_.w_v_T;
  }
  return w;
}

Eigen::Map<const Eigen::VectorXd> OcpNlp::qAt(const Number* x, int t) const { return {x + iq(t, 0), def_.dof}; }

void OcpNlp::evaluateAt(const Number* x, bool new_x, bool derivatives) {
  if (new_x) have_values_ = have_derivatives_ = false;
  if (have_derivatives_ || (have_values_ && !derivatives)) return;
  const int dof = def_.dof;
  for (int t = 1; t <= def_.horizon; ++t) {
    const auto s = static_cast<std::size_t>(t - 1);
    q_scratch_ = qAt(x, t);
    model::forwardKinematics(robot_.model, q_scratch_, X_world_body_[s]);
    error_[s] = goal_.evaluate(q_scratch_, X_world_body_[s], derivatives ? &J_error_[s] : nullptr);
    if (derivatives) jacobians_.update(X_world_body_[s]);
    const std::size_t first = s * static_cast<std::size_t>(pairs_);
    clearances_.evaluate(X_world_body_[s], t * def_.dt_s, clearance_m_.data() + first,
                         derivatives ? &jacobians_ : nullptr, derivatives ? grad_.data() + first * dof : nullptr);
  }
  have_values_ = true;
  have_derivatives_ = derivatives;
}

bool OcpNlp::get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag, IndexStyleEnum& index_style) {
  const int T = def_.horizon, dof = def_.dof;
  n = variableCount();
  m = constraintCount();
  // Dynamics: per stage and joint 4 + 3 entries (2 + 2 at the first stage, whose start is fixed).
  nnz_jac_g = T * dof * 7 - dof * 3 + T * pairs_ * dof;
  // Per stage end: the q block's lower triangle, the v and a diagonals; a_t beside a_{t-1}.
  nnz_h_lag = T * (dof * (dof + 1) / 2 + 2 * dof) + (T - 1) * dof;
  index_style = C_STYLE;
  return true;
}

bool OcpNlp::get_bounds_info(Index, Number* x_l, Number* x_u, Index, Number* g_l, Number* g_u) {
  const int T = def_.horizon, dof = def_.dof;
  for (int t = 0; t < T; ++t)
    for (int j = 0; j < dof; ++j) {
      const bool fixed = t < fixed_stages_;
      x_l[ia(t, j)] = fixed ? guess_[static_cast<std::size_t>(ia(t, j))] : -def_.a_max_rad_s2[j];
      x_u[ia(t, j)] = fixed ? guess_[static_cast<std::size_t>(ia(t, j))] : def_.a_max_rad_s2[j];
      x_l[iq(t + 1, j)] = def_.q_min_rad[j];
      x_u[iq(t + 1, j)] = def_.q_max_rad[j];
      x_l[iv(t + 1, j)] = -def_.v_max_rad_s[j];
      x_u[iv(t + 1, j)] = def_.v_max_rad_s[j];
    }
  const int dynamics = 2 * T * dof;
  std::fill(g_l, g_l + dynamics, 0.0);
  std::fill(g_u, g_u + dynamics, 0.0);
  std::fill(g_l + dynamics, g_l + constraintCount(), def_.safety_margin_m);
  std::fill(g_u + dynamics, g_u + constraintCount(), 2e19);  // no upper bound (Ipopt's infinity is 1e19)
  return true;
}

bool OcpNlp::get_starting_point(Index, bool init_x, Number* x, bool init_z, Number*, Number*, Index, bool init_lambda,
                                Number*) {
  // A primal warm start only: Ipopt's own multiplier estimates did better here than the shifted
  // previous ones, whose small barrier parameter left the first steps short.
  if (init_z || init_lambda) return false;
  if (init_x) std::copy(guess_.begin(), guess_.end(), x);
  return true;
}

bool OcpNlp::eval_f(Index, const Number* x, bool new_x, Number& obj_value) {
  evaluateAt(x, new_x, false);
  double f = 0.0;
  for (int t = 1; t <= def_.horizon; ++t) {
    const StageWeights w = stageWeights(t);
    const Vector6d& e = error_[static_cast<std::size_t>(t - 1)];
    f += w.pos * e.head<3>().squaredNorm() + w.rot * e.tail<3>().squaredNorm();
    for (int j = 0; j < def_.dof; ++j) {
      const double dq = x[iq(t, j)] - q_ref_[j];
      f += w.q * dq * dq + w.v * x[iv(t, j)] * x[iv(t, j)] + w.u * x[ia(t - 1, j)] * x[ia(t - 1, j)];
    }
  }
  for (int t = 1; t < def_.horizon; ++t)
    for (int j = 0; j < def_.dof; ++j) {
      const double da = x[ia(t, j)] - x[ia(t - 1, j)];
      f += rateWeight(t) * da * da;
    }
  obj_value = f;
  return std::isfinite(f);
}

bool OcpNlp::eval_grad_f(Index, const Number* x, bool new_x, Number* grad_f) {
  evaluateAt(x, new_x, true);
  for (int t = 1; t <= def_.horizon; ++t) {
    const StageWeights w = stageWeights(t);
    const auto s = static_cast<std::size_t>(t - 1);
    const Vector6d& e = error_[s];
    const Jacobian6d& J = J_error_[s];
    for (int j = 0; j < def_.dof; ++j) {
      grad_f[iq(t, j)] = 2.0 * (w.pos * e.head<3>().dot(J.block<3, 1>(0, j)) +
                                w.rot * e.tail<3>().dot(J.block<3, 1>(3, j)) + w.q * (x[iq(t, j)] - q_ref_[j]));
      grad_f[iv(t, j)] = 2.0 * w.v * x[iv(t, j)];
      grad_f[ia(t - 1, j)] = 2.0 * w.u * x[ia(t - 1, j)];
    }
  }
  for (int t = 1; t < def_.horizon; ++t)
    for (int j = 0; j < def_.dof; ++j) {
      const double g = 2.0 * rateWeight(t) * (x[ia(t, j)] - x[ia(t - 1, j)]);
      grad_f[ia(t, j)] += g;
      grad_f[ia(t - 1, j)] -= g;
    }
  return true;
}

bool OcpNlp::eval_g(Index, const Number* x, bool new_x, Index, Number* g) {
  evaluateAt(x, new_x, false);
  const int T = def_.horizon, dof = def_.dof;
  const double dt = def_.dt_s, half_dt2 = 0.5 * dt * dt;
  for (int t = 0; t < T; ++t)
    for (int j = 0; j < dof; ++j) {
      const double q = t == 0 ? q0_[j] : x[iq(t, j)];
      const double v = t == 0 ? v0_[j] : x[iv(t, j)];
      const double a = x[ia(t, j)];
      g[2 * t * dof + j] = x[iq(t + 1, j)] - q - v * dt - a * half_dt2;
      g[2 * t * dof + dof + j] = x[iv(t + 1, j)] - v - a * dt;
    }
  std::copy(clearance_m_.begin(), clearance_m_.end(), g + 2 * T * dof);
  return true;
}

bool OcpNlp::eval_jac_g(Index, const Number* x, bool new_x, Index, Index, Index* iRow, Index* jCol, Number* values) {
  const int T = def_.horizon, dof = def_.dof;
  const double dt = def_.dt_s, half_dt2 = 0.5 * dt * dt;
  Index k = 0;
  if (values == nullptr) {
    auto entry = [&](int row, int col) {
      iRow[k] = row;
      jCol[k] = col;
      ++k;
    };
    for (int t = 0; t < T; ++t)
      for (int j = 0; j < dof; ++j) {
        const int rq = 2 * t * dof + j, rv = rq + dof;
        entry(rq, iq(t + 1, j));
        entry(rq, ia(t, j));
        if (t > 0) {
          entry(rq, iq(t, j));
          entry(rq, iv(t, j));
        }
        entry(rv, iv(t + 1, j));
        entry(rv, ia(t, j));
        if (t > 0) entry(rv, iv(t, j));
      }
    for (int t = 1; t <= T; ++t)
      for (int p = 0; p < pairs_; ++p)
        for (int j = 0; j < dof; ++j) entry(2 * T * dof + (t - 1) * pairs_ + p, iq(t, j));
    return true;
  }
  for (int t = 0; t < T; ++t)
    for (int j = 0; j < dof; ++j) {
      values[k++] = 1.0;
      values[k++] = -half_dt2;
      if (t > 0) {
        values[k++] = -1.0;
        values[k++] = -dt;
      }
      values[k++] = 1.0;
      values[k++] = -dt;
      if (t > 0) values[k++] = -1.0;
    }
  evaluateAt(x, new_x, true);
  std::copy(grad_.begin(), grad_.end(), values + k);
  return true;
}

bool OcpNlp::eval_h(Index, const Number* x, bool new_x, Number obj_factor, Index, const Number*, bool, Index,
                    Index* iRow, Index* jCol, Number* values) {
  const int T = def_.horizon, dof = def_.dof;
  Index k = 0;
  if (values == nullptr) {
    for (int t = 1; t <= T; ++t) {
      for (int r = 0; r < dof; ++r)
        for (int c = 0; c <= r; ++c) {
          iRow[k] = iq(t, r);
          jCol[k] = iq(t, c);
          ++k;
        }
      for (int j = 0; j < dof; ++j) {
        iRow[k] = jCol[k] = iv(t, j);
        ++k;
        iRow[k] = jCol[k] = ia(t - 1, j);
        ++k;
      }
    }
    for (int t = 1; t < T; ++t)
      for (int j = 0; j < dof; ++j) {
        iRow[k] = ia(t, j);
        jCol[k] = ia(t - 1, j);
        ++k;
      }
    return true;
  }
  evaluateAt(x, new_x, true);
  for (int t = 1; t <= T; ++t) {
    const StageWeights w = stageWeights(t);
    const Jacobian6d& J = J_error_[static_cast<std::size_t>(t - 1)];
    for (int r = 0; r < dof; ++r)
      for (int c = 0; c <= r; ++c) {
        double h =
            w.pos * J.block<3, 1>(0, r).dot(J.block<3, 1>(0, c)) + w.rot * J.block<3, 1>(3, r).dot(J.block<3, 1>(3, c));
        if (r == c) h += w.q;
        values[k++] = 2.0 * obj_factor * h;
      }
    // a_{t-1} is in the rate terms beside a_{t-2} (t >= 2) and beside a_t (t < T).
    const double rate = (t >= 2 ? rateWeight(t - 1) : 0.0) + (t < T ? rateWeight(t) : 0.0);
    for (int j = 0; j < dof; ++j) {
      values[k++] = 2.0 * obj_factor * w.v;
      values[k++] = 2.0 * obj_factor * (w.u + rate);
    }
  }
  for (int t = 1; t < T; ++t)
    for (int j = 0; j < dof; ++j) values[k++] = -2.0 * obj_factor * rateWeight(t);
  return true;
}

bool OcpNlp::intermediate_callback(Ipopt::AlgorithmMode, Index iter, Number, Number, Number, Number, Number, Number,
                                   Number, Number, Index, const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) {
  iterations_ = iter;
  const auto now = std::chrono::steady_clock::now();
  const auto last = now - last_iteration_end_;
  last_iteration_end_ = now;
  return now + last < deadline_;
}

void OcpNlp::finalize_solution(Ipopt::SolverReturn status, Index n, const Number* x, const Number*, const Number*,
                               Index m, const Number* g, const Number*, Number obj_value, const Ipopt::IpoptData*,
                               Ipopt::IpoptCalculatedQuantities*) {
  x_.assign(x, x + n);
  objective_ = obj_value;
  const int dynamics = 2 * def_.horizon * def_.dof;
  violation_ = 0.0;
  for (Index i = 0; i < m; ++i)
    violation_ = std::max(violation_, i < dynamics ? std::abs(g[i]) : def_.safety_margin_m - g[i]);
  switch (status) {
    case Ipopt::SUCCESS:
    case Ipopt::STOP_AT_ACCEPTABLE_POINT: status_ = SolveStatus::kConverged; break;
    case Ipopt::MAXITER_EXCEEDED: status_ = SolveStatus::kIterationLimit; break;
    case Ipopt::CPUTIME_EXCEEDED:
    case Ipopt::USER_REQUESTED_STOP: status_ = SolveStatus::kTimeLimit; break;
    case Ipopt::LOCAL_INFEASIBILITY:
    case Ipopt::RESTORATION_FAILURE: status_ = SolveStatus::kInfeasible; break;
    default: status_ = SolveStatus::kFailed; break;
  }
}

}  // namespace cosmik::gbmpc
