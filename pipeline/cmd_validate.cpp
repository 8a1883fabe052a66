#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "order_context.hpp"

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
    // `run` and `batch` load an order the same way, so what validates here also runs there.
    for (const auto& file : options->orders) {
      const OrderContext context = load_order_context(file, options->root);
      const parse::Order& order = context.order;
      std::cout << file << ": ok: order " << order.id << ", " << order.pipe.sections().size()
                << " sections, " << order.pipe.total_mass_kg() * 1000.0 << " g, "
                << order.trajectory.size() << " waypoints, " << context.problem->grid().size() << " grasps; robot "
                << context.robot->name() << ", cell " << context.cell->id() << "\n";
    }
  });
}

}  // namespace pipegrasp::cli
