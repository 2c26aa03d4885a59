#pragma once
// How one GB-MPC solve ended: Ipopt's return codes reduced to what a caller acts on.
namespace cosmik::gbmpc {

enum class SolveStatus {
  kConverged,       ///< Ipopt's tolerances met (or its acceptable level)
  kIterationLimit,  ///< GbmpcOptions::max_iterations reached
  kTimeLimit,       ///< GbmpcOptions::max_solve_time_s passed
  kInfeasible,      ///< locally infeasible, or the restoration phase failed
  kFailed,          ///< any other error
};

[[nodiscard]] const char* toString(SolveStatus s);

}  // namespace cosmik::gbmpc
