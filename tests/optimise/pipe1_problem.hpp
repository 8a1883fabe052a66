#pragma once
// The paper's Pipe1 as shipped (jobs/pipe1.yaml), loaded as the optimisers see it, optionally
// with its problem settings changed (a coarser grid).

#include <filesystem>
#include <functional>

#include "evaluate/evaluator.hpp"

namespace pipegrasp::optimise::test {

class Pipe1Problem {
 public:
  explicit Pipe1Problem(const std::function<void(evaluate::ProblemSettings&)>& adjust = {})
      : order_(parse::load_order(std::filesystem::path(PIPEGRASP_SOURCE_DIR) / "jobs" / "pipe1.yaml")),
        cell_(collision::Cell::load(order_.cell_file, order_.allowed_root)),
        robot_(kinematics::Robot::load(order_.robot_file, robot_options(order_, cell_))),
        problem_(settings(order_, adjust), robot_, cell_) {}

  const evaluate::Problem& problem() const { return problem_; }

 private:
  static kinematics::RobotLoadOptions robot_options(const parse::Order& order, const collision::Cell& cell) {
    kinematics::RobotLoadOptions options;
    options.allowed_root = order.allowed_root;
    options.world_T_mount = cell.robot_mount();
    return options;
  }
  static evaluate::ProblemSettings settings(const parse::Order& order,
                                            const std::function<void(evaluate::ProblemSettings&)>& adjust) {
    evaluate::ProblemSettings s = evaluate::problem_settings(order);
    if (adjust) adjust(s);
    return s;
  }

  parse::Order order_;
  collision::Cell cell_;
  kinematics::Robot robot_;
  evaluate::Problem problem_;
};

/// Pipe1 on a 10 mm × 10° grid (9,432 grasps).
inline Pipe1Problem coarse_pipe1() {
  return Pipe1Problem([](evaluate::ProblemSettings& s) {
    s.grid.len_step_mm = 10;
    s.grid.phi_step_deg = 10;
  });
}

}  // namespace pipegrasp::optimise::test
