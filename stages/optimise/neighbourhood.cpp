#include "optimise/neighbourhood.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace pipegrasp::optimise {
namespace {

// Section length in len steps, not rounded: the grid's last index may fall short of the end
// node when the length is not a multiple of the step, and the Str3 overshoot is measured from
// the node itself.
double length_steps(const frame::PipeFrame& frame, const frame::GraspGrid& grid, int section) {
  return frame.section(section).length_m * 1000.0 / grid.len_step_mm();
}

int round_half_width(double width) {
  return static_cast<int>(std::floor(width / 2.0 + 0.5));
}

}  // namespace

Strategy parse_strategy(std::string_view name) {
  if (name == "str1") return Strategy::str1;
  if (name == "str2") return Strategy::str2;
  if (name == "str3") return Strategy::str3;
  if (name == "str4") return Strategy::str4;
  throw std::invalid_argument("unknown local search strategy '" + std::string(name) +
                              "' (expected str1, str2, str3 or str4)");
}

int clamp_len(const frame::GraspGrid& grid, int section, long long len_index) {
  return static_cast<int>(std::clamp<long long>(len_index, 0, last_len_index(grid, section)));
}

int wrap_phi(const frame::GraspGrid& grid, long long phi_index) {
  const long long n = grid.phi_count();
  long long r = phi_index % n;
  if (r < 0) r += n;
  return static_cast<int>(r);
}

frame::GridGrasp random_grasp(const frame::GraspGrid& grid, Random& random) {
  return grid.at(random.below(grid.size()));
}

frame::GridGrasp apply_move(const frame::PipeFrame& frame, const frame::GraspGrid& grid,
                            const frame::GridGrasp& site, const LocalMove& move,
                            Strategy strategy, Random& random) {
  frame::GridGrasp g = site;
  g.phi_index = wrap_phi(grid, static_cast<long long>(site.phi_index) + move.d_phi);
  if (move.flip) g.theta_index = 1 - site.theta_index;
  const long long pos = static_cast<long long>(site.len_index) + move.d_len;

  switch (strategy) {
    case Strategy::str1: {
      const int last = static_cast<int>(frame.sections().size()) - 1;
      g.section = static_cast<int>(
          std::clamp<long long>(static_cast<long long>(site.section) + move.d_section, 0, last));
      g.len_index = clamp_len(grid, g.section, pos);
      return g;
    }
    case Strategy::str2:
      g.len_index = clamp_len(grid, g.section, pos);
      return g;
    case Strategy::str3:
    case Strategy::str4:
      break;
  }

  const double length = length_steps(frame, grid, site.section);
  double overshoot = 0;
  bool at_start = false;
  if (pos < 0) {
    overshoot = static_cast<double>(-pos);
    at_start = true;
  } else if (static_cast<double>(pos) > length + 1e-9) {
    overshoot = static_cast<double>(pos) - length;
  } else {
    g.len_index = clamp_len(grid, g.section, pos);  // on the section (maybe past its last index)
    return g;
  }
  const auto next = frame.neighbours(site.section, at_start);
  if (next.empty()) {
    g.len_index = clamp_len(grid, g.section, pos);
    return g;
  }
  const frame::SectionEnd& end =
      next.size() == 1 ? next[0] : next[static_cast<std::size_t>(random.below(next.size()))];
  g.section = end.section;
  const double len = end.at_start ? overshoot : length_steps(frame, grid, end.section) - overshoot;
  g.len_index = clamp_len(grid, g.section, std::llround(len));
  return g;
}

NeighbourhoodSize neighbourhood_size(const frame::PipeFrame& frame, const frame::GraspGrid& grid,
                                     const frame::GridGrasp& site, double ngh, Strategy strategy) {
  NeighbourhoodSize size;
  size.len = std::max(1, round_half_width(ngh * last_len_index(grid, site.section)));
  size.phi = std::max(1, round_half_width(ngh * grid.phi_count()));
  if (strategy == Strategy::str1) {
    // At least one section: with none, Str1 would be Str2, which the paper sets apart from it.
    const int sections = static_cast<int>(frame.sections().size());
    size.section = std::min(sections - 1, std::max(1, round_half_width(ngh * (sections - 1))));
  }
  size.flip_probability = std::min(ngh, 0.5);
  return size;
}

frame::GridGrasp local_search_grasp(const frame::PipeFrame& frame, const frame::GraspGrid& grid,
                                    const frame::GridGrasp& site, double ngh, Strategy strategy,
                                    Random& random) {
  const NeighbourhoodSize size = neighbourhood_size(frame, grid, site, ngh, strategy);
  // A fixed draw order (S, len, φ, θ) whatever the strategy keeps runs reproducible.
  LocalMove move;
  move.d_section = size.section > 0 ? random.between(-size.section, size.section) : 0;
  move.d_len = random.between(-size.len, size.len);
  move.d_phi = random.between(-size.phi, size.phi);
  move.flip = random.chance(size.flip_probability);
  return apply_move(frame, grid, site, move, strategy, random);
}

Eigen::Vector3d grasp_point_mm(const frame::PipeFrame& frame, const frame::GraspGrid& grid,
                               const frame::GridGrasp& g) {
  return frame.point_on(g.section, grid.len_mm(g) / 1000.0) * 1000.0;
}

}  // namespace pipegrasp::optimise
