#include "cache_keys.hpp"

#include <bit>
#include <stdexcept>

#include "cache/content_hash.hpp"
#include "core/key_writer.hpp"

namespace pipegrasp::cli {
namespace {

// Bump when the serialisation below changes shape, so old keys cannot be reused by accident.
// 2: the record format is part of the grasp key; deformation contexts exist.
constexpr std::uint64_t kKeyFormat = 2;

// What the stages write of their settings (core/key_writer.hpp), into a content hash.
class HashingKeyWriter final : public KeyWriter {
 public:
  explicit HashingKeyWriter(cache::ContentHasher& hasher) : h_(hasher) {}
  void label(std::string_view name) override { h_.add_label(name); }
  void text(std::string_view value) override { h_.add_string(value); }
  void integer(std::int64_t value) override { h_.add_int(value); }
  void count(std::uint64_t value) override { h_.add_uint(value); }
  void boolean(bool value) override { h_.add_bool(value); }
  void real(double value) override { h_.add_double(value); }
  void reals(std::span<const double> values) override { h_.add_doubles(values); }

 private:
  cache::ContentHasher& h_;
};

void put_u16(std::string& out, std::uint16_t value) {
  out.push_back(static_cast<char>(value & 0xffu));
  out.push_back(static_cast<char>(value >> 8));
}

void put_double(std::string& out, double value) {
  const auto bits = std::bit_cast<std::uint64_t>(value);
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<char>((bits >> (8 * i)) & 0xffu));
}

std::uint64_t get_le(std::string_view in, std::size_t at, int bytes) {
  std::uint64_t value = 0;
  for (int i = 0; i < bytes; ++i)
    value |= static_cast<std::uint64_t>(static_cast<unsigned char>(in[at + static_cast<std::size_t>(i)]))
             << (8 * i);
  return value;
}

double get_double(std::string_view in, std::size_t at) { return std::bit_cast<double>(get_le(in, at, 8)); }

constexpr std::size_t kMaxWaypoints = 0xffff;

}  // namespace

std::string context_key(const evaluate::Problem& problem, bool single_ik, int evaluator_version) {
  cache::ContentHasher h;
  h.add_label("pipegrasp.grasp_context").add_uint(kKeyFormat);
  h.add_label("record_format").add_uint(evaluate::kEvaluationRecordFormat);
  h.add_label("evaluator_version").add_int(evaluator_version);
  const kinematics::Robot& robot = problem.robot();
  const collision::Cell& cell = problem.collision_model().cell();
  h.add_label("robot_file").add_file(robot.file());
  h.add_label("urdf_file").add_file(robot.urdf_file());
  h.add_label("cell_file").add_file(cell.file());
  h.add_label("cell_meshes");
  for (const auto& obstacle : cell.obstacles()) {
    if (obstacle.shape != collision::Obstacle::Shape::mesh) continue;
    h.add_string(obstacle.name).add_file(obstacle.mesh_file);
  }
  HashingKeyWriter writer(h);
  evaluate::write_key(problem.settings(), writer);
  h.add_label("single_ik").add_bool(single_ik);
  return h.hex_digest();
}

std::string deformation_context_key(const evaluate::Problem& problem, int deformation_version) {
  cache::ContentHasher h;
  h.add_label("pipegrasp.deformation_context").add_uint(kKeyFormat);
  h.add_label("record_format").add_uint(kDeformationRecordFormat);
  h.add_label("deformation_version").add_int(deformation_version);
  HashingKeyWriter writer(h);
  evaluate::write_pipe_key(problem.pipe(), writer);
  // The settings the problem's FeaModel was built with, not the order's, so that a problem
  // built differently (another gravity) can never share a key.
  const fea::FeaSettings& fea = problem.fea_model().settings();
  h.add_label("fea_max_element_m").add_double(fea.max_element_m);
  h.add_label("gravity_world_m_s2").add_doubles(std::span<const double>(fea.gravity_world.data(), 3));
  if (fea.shear) h.add_label("fea_shear").add_bool(true);  // only when on: older keys stay valid
  // Gravity in the pipe frame is R_p,iᵀ · g: the trajectory's rotations, not its positions.
  h.add_label("trajectory_orientations").add_uint(problem.trajectory().size());
  for (const auto& pose : problem.trajectory()) {
    const Eigen::Matrix3d r = pose.linear();
    h.add_doubles(std::span<const double>(r.data(), 9));
  }
  h.add_label("len_step_mm").add_double(problem.grid().len_step_mm());
  return h.hex_digest();
}

std::string encode_deformation(const fea::PositionDeformation& deformation) {
  const std::size_t n = deformation.max_deform_mm.size();
  if (n > kMaxWaypoints) throw std::invalid_argument("a cached deformation holds at most 65535 waypoints");
  std::string out;
  out.reserve(3 + 8 * (n + 1));
  out.push_back(static_cast<char>(kDeformationRecordFormat));
  put_u16(out, static_cast<std::uint16_t>(n));
  put_double(out, deformation.o2_mm);
  for (double v : deformation.max_deform_mm) put_double(out, v);
  return out;
}

std::optional<fea::PositionDeformation> decode_deformation(std::string_view bytes, std::size_t waypoint_count) {
  if (bytes.size() < 3 || static_cast<std::uint8_t>(bytes[0]) != kDeformationRecordFormat) return std::nullopt;
  const auto n = static_cast<std::size_t>(get_le(bytes, 1, 2));
  if (n != waypoint_count || bytes.size() != 3 + 8 * (n + 1)) return std::nullopt;
  fea::PositionDeformation d;
  d.o2_mm = get_double(bytes, 3);
  d.max_deform_mm.resize(n);
  for (std::size_t i = 0; i < n; ++i) d.max_deform_mm[i] = get_double(bytes, 11 + 8 * i);
  return d;
}

}  // namespace pipegrasp::cli
