#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "frame/pipe_frame.hpp"
#include "collision/collision_model.hpp"
#include "order_context.hpp"
#include "parse/order.hpp"

namespace pipegrasp::cli {

void add_validate_command(CLI::App& app) {
  struct Options {
    std::vector<std::string> orders;
    std::string root;
  };
  auto options = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("validate", "Check order files and everything they reference");
  cmd->add_option("ORDER", options->orders, "order files (YAML)")->required();
  cmd->add_option("--root", options->root,
                  "directory tree that referenced files must lie in (default: the enclosing jobs/)");
  cmd->callback([options] {
    // Every order is read before anything is printed as valid, so one bad file among many
    // still fails the command; the first bad file's message is the one reported.
    for (const auto& file : options->orders) {
      const parse::Order order = parse::load_order(file, options->root);
      const collision::Cell cell = load_order_cell(order);
      const kinematics::Robot robot = load_order_robot(order, cell);
      const collision::CollisionModel collision_model(robot, cell, order.pipe, {});
      const frame::GraspGrid grid(order.pipe, order.grid.len_step_mm, order.grid.phi_step_deg);
      std::cout << file << ": ok: order " << order.id << ", " << order.pipe.sections().size()
                << " sections, " << order.pipe.total_mass_kg() * 1000.0 << " g, "
                << order.trajectory.size() << " waypoints, " << grid.size() << " grasps; robot "
                << robot.name() << ", cell " << cell.id() << "\n";
    }
  });
}

}  // namespace pipegrasp::cli
