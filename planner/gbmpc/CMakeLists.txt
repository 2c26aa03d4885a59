# GB-MPC: the paper's gradient-based baseline, the MPPI planner's problem solved by Ipopt.
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)  # coinor-libipopt-dev

add_library(cosmik_gbmpc STATIC
  body_jacobians.cpp
  clearance_constraints.cpp
  gbmpc_options.cpp
  gbmpc_planner.cpp
  goal_residual.cpp
  ocp_nlp.cpp)
target_include_directories(cosmik_gbmpc PUBLIC ${CMAKE_SOURCE_DIR})
# Ipopt stays private: only ocp_nlp.hpp includes it, and gbmpc_planner.hpp keeps it out.
target_link_libraries(cosmik_gbmpc PUBLIC cosmik_mppi cosmik_model cosmik_geometry cosmik_control Eigen3::Eigen
  PRIVATE PkgConfig::IPOPT)
