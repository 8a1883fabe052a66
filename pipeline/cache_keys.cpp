#include "cache_keys.hpp"

#include <bit>
#include <cstring>

#include "cache/content_hash.hpp"

namespace pipegrasp::cli {
namespace {

// Bump when the serialisation below changes shape, so old keys cannot be reused by accident.
constexpr std::uint64_t kKeyFormat = 1;

void add_vector(cache::ContentHasher& h, const Eigen::Vector3d& v) {
  h.add_doubles(std::span<const double>(v.data(), 3));
}

void put_u64(std::string& out, std::uint64_t value) {
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<char>((value >> (8 * i)) & 0xffu));
}

std::uint64_t get_u64(std::string_view bytes, std::size_t at) {
  std::uint64_t value = 0;
  for (int i = 0; i < 8; ++i)
    value |= static_cast<std::uint64_t>(static_cast<unsigned char>(bytes[at + i])) << (8 * i);
  return value;
}

}  // namespace

std::string context_key(const parse::Order& order, const kinematics::Robot& robot,
                        const collision::Cell& cell, bool single_ik, int evaluator_version) {
  cache::ContentHasher h;
  h.add_label("pipegrasp.grasp_context").add_uint(kKeyFormat);
  h.add_label("evaluator_version").add_int(evaluator_version);
  h.add_label("robot_file").add_file(robot.file());
  h.add_label("urdf_file").add_file(robot.urdf_file());
  h.add_label("cell_file").add_file(cell.file());
  h.add_label("cell_meshes");
  for (const auto& obstacle : cell.obstacles()) {
    if (obstacle.shape != collision::Obstacle::Shape::mesh) continue;
    h.add_string(obstacle.name).add_file(obstacle.mesh_file);
  }
  const frame::PipeFrame& pipe = order.pipe;
  h.add_label("materials").add_uint(pipe.materials().size());
  for (const auto& m : pipe.materials()) {
    h.add_double(m.density_kg_m3).add_double(m.youngs_modulus_pa).add_double(m.shear_modulus_pa);
  }
  h.add_label("nodes").add_uint(pipe.nodes().size());
  for (const auto& n : pipe.nodes()) add_vector(h, n.position);
  h.add_label("sections").add_uint(pipe.sections().size());
  for (const auto& s : pipe.sections()) {
    h.add_int(s.from).add_int(s.to).add_int(s.material);
    h.add_double(s.outer_diameter_m).add_double(s.inner_diameter_m);
  }
  h.add_label("trajectory").add_uint(order.trajectory.size());
  for (const auto& pose : order.trajectory) {
    const Eigen::Matrix4d m = pose.matrix();
    h.add_doubles(std::span<const double>(m.data(), 16));
  }
  h.add_label("safety_distance_m").add_double(order.collision.safety_distance_m);
  h.add_label("max_joint_step_rad").add_double(order.collision.max_joint_step_rad);
  h.add_label("fea_max_element_m").add_double(order.fea.max_element_m);
  h.add_label("weights").add_doubles(order.objective.weights);
  h.add_label("grid").add_double(order.grid.len_step_mm).add_double(order.grid.phi_step_deg);
  // The approach and retreat checks count in Cost(C) (evaluator version 2).
  h.add_label("approach").add_double(order.approach.distance_m).add_bool(order.approach.checked);
  h.add_label("single_ik").add_bool(single_ik);
  return h.hex_digest();
}

std::string encode_score(const evaluate::GraspScore& score) {
  std::string out;
  out.reserve(kEncodedScoreBytes);
  out.push_back('\x01');
  put_u64(out, static_cast<std::uint64_t>(static_cast<std::int64_t>(score.constraint_cost)));
  for (double v : {score.total, score.joint_motion, score.deformation_mm, score.manipulability})
    put_u64(out, std::bit_cast<std::uint64_t>(v));
  return out;
}

std::optional<evaluate::GraspScore> decode_score(std::string_view bytes) {
  if (bytes.size() != kEncodedScoreBytes || bytes[0] != '\x01') return std::nullopt;
  const auto cost = static_cast<std::int64_t>(get_u64(bytes, 1));
  if (cost < 0 || cost > std::numeric_limits<int>::max()) return std::nullopt;
  evaluate::GraspScore s;
  s.constraint_cost = static_cast<int>(cost);
  s.total = std::bit_cast<double>(get_u64(bytes, 9));
  s.joint_motion = std::bit_cast<double>(get_u64(bytes, 17));
  s.deformation_mm = std::bit_cast<double>(get_u64(bytes, 25));
  s.manipulability = std::bit_cast<double>(get_u64(bytes, 33));
  return s;
}

}  // namespace pipegrasp::cli
