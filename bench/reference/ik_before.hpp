#pragma once
// The all-solutions IK of the OPW family as it was before the closed form shared its sines,
// cosines and arc tangents between branches and took its sines and cosines from its vectors:
// kept so that the kinematics benchmark can time both side by side and a test can check that
// the two return the same solutions to 1e-12 rad. Not used by pipegrasp itself.

#include "kinematics/ik.hpp"

namespace pipegrasp::reference {

/// kinematics::analytic_inverse of an OPW model, as before.
void opw_inverse_before(const kinematics::OpwModel& model, const Eigen::Isometry3d& base_T_flange,
                        kinematics::AnalyticSolutions& out) noexcept;

/// kinematics::solve_ik as before: the closed form above for an OPW model (the current one for
/// a UR model, which did not change), and every solution's turn variants listed one by one.
void solve_ik_before(const kinematics::Robot& robot, const Eigen::Isometry3d& world_T_tcp,
                     kinematics::IkSolutions& out) noexcept;

}  // namespace pipegrasp::reference
