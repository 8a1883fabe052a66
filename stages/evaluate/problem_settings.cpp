#include "evaluate/problem_settings.hpp"

namespace pipegrasp::evaluate {

ProblemSettings problem_settings(const parse::Order& order) {
  return ProblemSettings{order.pipe,      order.trajectory, order.grid, weights_of(order.objective),
                         order.collision, order.fea,        order.approach,   order.carriage};
}

void write_pipe_key(const frame::PipeFrame& pipe, KeyWriter& key) {
  key.label("materials");
  key.count(pipe.materials().size());
  for (const auto& m : pipe.materials()) {
    key.real(m.density_kg_m3);
    key.real(m.youngs_modulus_pa);
    key.real(m.shear_modulus_pa);
  }
  key.label("nodes");
  key.count(pipe.nodes().size());
  for (const auto& n : pipe.nodes()) key.reals(std::span<const double>(n.position.data(), 3));
  key.label("sections");
  key.count(pipe.sections().size());
  for (const auto& s : pipe.sections()) {
    key.integer(s.from);
    key.integer(s.to);
    key.integer(s.material);
    key.real(s.outer_diameter_m);
    key.real(s.inner_diameter_m);
  }
}

void write_key(const ProblemSettings& settings, KeyWriter& key) {
  // Every field, by name: a field added to ProblemSettings stops this from compiling until it
  // is written here too.
  const auto& [pipe, trajectory, grid, weights, collision, fea, approach, carriage] = settings;
  write_pipe_key(pipe, key);
  key.label("trajectory");
  key.count(trajectory.size());
  for (const auto& pose : trajectory) {
    const Eigen::Matrix4d m = pose.matrix();
    key.reals(std::span<const double>(m.data(), 16));
  }
  {
    const auto& [safety_distance_m, max_joint_step_rad] = collision;
    key.label("safety_distance_m");
    key.real(safety_distance_m);
    key.label("max_joint_step_rad");
    key.real(max_joint_step_rad);
  }
  {
    const auto& [max_element_m, shear] = fea;
    key.label("fea_max_element_m");
    key.real(max_element_m);
    // Written only when on, so that the keys (and input hashes) of orders without shear stay
    // the ones they had before the setting existed.
    if (shear) {
      key.label("fea_shear");
      key.boolean(shear);
    }
  }
  key.label("weights");
  key.reals(weights.value);
  {
    const auto& [len_step_mm, phi_step_deg] = grid;
    key.label("grid");
    key.real(len_step_mm);
    key.real(phi_step_deg);
  }
  {
    const auto& [distance_m, checked] = approach;
    key.label("approach");
    key.real(distance_m);
    key.boolean(checked);
  }
  {
    const auto& [free, locked_m, step_m, metres_per_radian, max_step_m] = carriage;
    // Written only when the carriage moves or stands elsewhere than at 0, so that orders on a
    // cell without a rail keep their keys.
    if (free) {
      key.label("carriage_free");
      key.real(step_m);
      key.real(metres_per_radian);
      key.real(max_step_m);
    } else if (locked_m != 0) {
      key.label("carriage_locked_m");
      key.real(locked_m);
    }
  }
}

}  // namespace pipegrasp::evaluate
