#include "cache_keys.hpp"

#include <algorithm>
#include <bit>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "cache/content_hash.hpp"

namespace pipegrasp::cli {
namespace {

// Bump when the serialisation below changes shape, so old keys cannot be reused by accident.
// 2: the record format is part of the grasp key; deformation contexts exist.
constexpr std::uint64_t kKeyFormat = 2;

void add_vector(cache::ContentHasher& h, const Eigen::Vector3d& v) {
  h.add_doubles(std::span<const double>(v.data(), 3));
}

// The pipe as the parsed frame holds it: what both the evaluation and the FEA read.
void add_pipe(cache::ContentHasher& h, const frame::PipeFrame& pipe) {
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
}

// --- little-endian value encoding -----------------------------------------------------------

void put_u16(std::string& out, std::uint16_t value) {
  out.push_back(static_cast<char>(value & 0xffu));
  out.push_back(static_cast<char>(value >> 8));
}

void put_u32(std::string& out, std::uint32_t value) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((value >> (8 * i)) & 0xffu));
}

void put_u64(std::string& out, std::uint64_t value) {
  char bytes[8];
  for (int i = 0; i < 8; ++i) bytes[i] = static_cast<char>((value >> (8 * i)) & 0xffu);
  out.append(bytes, 8);
}

void put_double(std::string& out, double value) { put_u64(out, std::bit_cast<std::uint64_t>(value)); }

// Unsigned little-endian integer of `bytes` bytes at `at`; the caller has checked the length.
std::uint64_t get_le(std::string_view in, std::size_t at, int bytes) {
  std::uint64_t value = 0;
  for (int i = 0; i < bytes; ++i)
    value |= static_cast<std::uint64_t>(static_cast<unsigned char>(in[at + static_cast<std::size_t>(i)]))
             << (8 * i);
  return value;
}

double get_double(std::string_view in, std::size_t at) { return std::bit_cast<double>(get_le(in, at, 8)); }

// Flags of a grasp evaluation record (see the header).
enum : std::uint8_t {
  kHasObjectives = 1u << 0,
  kHasPath = 1u << 1,
  kHasStatuses = 1u << 2,
  kHasCut = 1u << 3,
  kApproachFailed = 1u << 4,
  kKnownFlags = kHasObjectives | kHasPath | kHasStatuses | kHasCut | kApproachFailed,
};
constexpr std::size_t kHeaderBytes = 8;
constexpr std::size_t kObjectivesBytes = 4 * 8;
constexpr std::size_t kJointsBytes = kinematics::kArmJoints * 8;
constexpr std::size_t kMaxWaypoints = 0xffff;

std::size_t status_bytes(std::size_t n) { return (n + 3) / 4; }
std::size_t cut_bytes(std::size_t n) { return n > 0 ? (n - 1 + 7) / 8 : 0; }

std::uint8_t status_code(evaluate::WaypointStatus status) {
  switch (status) {
    case evaluate::WaypointStatus::ok: return 0;
    case evaluate::WaypointStatus::unreachable: return 1;
    case evaluate::WaypointStatus::colliding: return 2;
  }
  throw std::invalid_argument("unknown waypoint status");
}

bool same_bits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

// The objectives of every infeasible score, which a record leaves out.
bool has_default_objectives(double total, double joint_motion, double deformation_mm, double manipulability) {
  return same_bits(total, evaluate::GraspScore::kInfinityCost) && same_bits(joint_motion, 0.0) &&
         same_bits(deformation_mm, 0.0) && same_bits(manipulability, 0.0);
}

// What the header of a grasp evaluation record says, once the whole record has been checked.
struct RecordLayout {
  std::uint8_t flags = 0;
  std::uint32_t constraint_cost = 0;
  std::size_t waypoints = 0;
  std::size_t path_at = 0, statuses_at = 0, cut_at = 0, objectives_at = 0;
};

// Checks that `in` is exactly a format-2 record (see the header) and says where its parts are.
std::optional<RecordLayout> parse_layout(std::string_view in) {
  if (in.size() < kHeaderBytes || static_cast<std::uint8_t>(in[0]) != kEvaluationRecordFormat)
    return std::nullopt;
  RecordLayout r;
  r.flags = static_cast<std::uint8_t>(in[1]);
  if ((r.flags & ~kKnownFlags) != 0) return std::nullopt;
  r.constraint_cost = static_cast<std::uint32_t>(get_le(in, 2, 4));
  if (r.constraint_cost > static_cast<std::uint32_t>(std::numeric_limits<int>::max())) return std::nullopt;
  r.waypoints = static_cast<std::size_t>(get_le(in, 6, 2));
  const std::size_t n = r.waypoints;
  std::size_t at = kHeaderBytes;
  r.path_at = at;
  if (r.flags & kHasPath) at += n * kJointsBytes;
  r.statuses_at = at;
  if (r.flags & kHasStatuses) at += status_bytes(n);
  r.cut_at = at;
  if (r.flags & kHasCut) at += cut_bytes(n);
  r.objectives_at = at;
  if (r.flags & kHasObjectives) at += kObjectivesBytes;
  if (in.size() != at) return std::nullopt;
  // Parts the encoder leaves out when empty are never present and empty.
  if ((r.flags & kHasPath) && n == 0) return std::nullopt;
  if ((r.flags & kHasCut) && n < 2) return std::nullopt;
  if (r.flags & kHasStatuses) {
    bool all_ok = true;
    for (std::size_t i = 0; i < n; ++i) {
      const auto code = (static_cast<unsigned char>(in[r.statuses_at + i / 4]) >> (2 * (i % 4))) & 3u;
      if (code == 3u) return std::nullopt;
      all_ok = all_ok && code == 0u;
    }
    if (all_ok) return std::nullopt;
    if (n % 4 != 0 && (static_cast<unsigned char>(in[r.cut_at - 1]) >> (2 * (n % 4))) != 0) return std::nullopt;
  }
  if ((r.flags & kHasCut) && n > 1 && (n - 1) % 8 != 0 &&
      (static_cast<unsigned char>(in[r.objectives_at - 1]) >> ((n - 1) % 8)) != 0) {
    return std::nullopt;
  }
  if ((r.flags & kHasObjectives) && has_default_objectives(get_double(in, r.objectives_at),
                                                           get_double(in, r.objectives_at + 8),
                                                           get_double(in, r.objectives_at + 16),
                                                           get_double(in, r.objectives_at + 24))) {
    return std::nullopt;
  }
  return r;
}

evaluate::GraspScore score_of(std::string_view in, const RecordLayout& r) {
  evaluate::GraspScore s;
  s.constraint_cost = static_cast<int>(r.constraint_cost);
  if (r.flags & kHasObjectives) {
    s.total = get_double(in, r.objectives_at);
    s.joint_motion = get_double(in, r.objectives_at + 8);
    s.deformation_mm = get_double(in, r.objectives_at + 16);
    s.manipulability = get_double(in, r.objectives_at + 24);
  } else {
    s.total = evaluate::GraspScore::kInfinityCost;
    s.joint_motion = s.deformation_mm = s.manipulability = 0.0;
  }
  return s;
}

}  // namespace

std::string context_key(const parse::Order& order, const kinematics::Robot& robot,
                        const collision::Cell& cell, bool single_ik, int evaluator_version) {
  cache::ContentHasher h;
  h.add_label("pipegrasp.grasp_context").add_uint(kKeyFormat);
  h.add_label("record_format").add_uint(kEvaluationRecordFormat);
  h.add_label("evaluator_version").add_int(evaluator_version);
  h.add_label("robot_file").add_file(robot.file());
  h.add_label("urdf_file").add_file(robot.urdf_file());
  h.add_label("cell_file").add_file(cell.file());
  h.add_label("cell_meshes");
  for (const auto& obstacle : cell.obstacles()) {
    if (obstacle.shape != collision::Obstacle::Shape::mesh) continue;
    h.add_string(obstacle.name).add_file(obstacle.mesh_file);
  }
  add_pipe(h, order.pipe);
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

std::string deformation_context_key(const evaluate::Problem& problem, int deformation_version) {
  cache::ContentHasher h;
  h.add_label("pipegrasp.deformation_context").add_uint(kKeyFormat);
  h.add_label("record_format").add_uint(kDeformationRecordFormat);
  h.add_label("deformation_version").add_int(deformation_version);
  add_pipe(h, problem.pipe());
  // The settings the problem's FeaModel was built with, not the order's, so that a problem
  // built differently (another gravity) can never share a key.
  const fea::FeaSettings& fea = problem.fea_model().settings();
  h.add_label("fea_max_element_m").add_double(fea.max_element_m);
  h.add_label("gravity_world_m_s2");
  add_vector(h, fea.gravity_world);
  // Gravity in the pipe frame is R_p,iᵀ · g: the trajectory's rotations, not its positions.
  h.add_label("trajectory_orientations").add_uint(problem.order().trajectory.size());
  for (const auto& pose : problem.order().trajectory) {
    const Eigen::Matrix3d r = pose.linear();
    h.add_doubles(std::span<const double>(r.data(), 9));
  }
  h.add_label("len_step_mm").add_double(problem.grid().len_step_mm());
  return h.hex_digest();
}

evaluate::EvaluationDetail CachedEvaluation::detail() const noexcept {
  evaluate::EvaluationDetail d;
  d.path = path;
  d.waypoints = waypoints;
  d.cut_segments = cut_segments;
  d.approach_failed = approach_failed;
  return d;
}

void begin_evaluation_record(const evaluate::EvaluationDetail& detail, std::string& out) {
  const std::size_t n = detail.waypoints.size();
  if (n > kMaxWaypoints) throw std::invalid_argument("a cached evaluation holds at most 65535 waypoints");
  if (!detail.path.empty() && detail.path.size() != n)
    throw std::invalid_argument("a cached evaluation's path needs one configuration per waypoint");
  if (!detail.cut_segments.empty() && detail.cut_segments.size() + 1 != n)
    throw std::invalid_argument("a cached evaluation's cut flags need one flag per segment");
  const bool all_ok = std::all_of(detail.waypoints.begin(), detail.waypoints.end(),
                                  [](evaluate::WaypointStatus w) { return w == evaluate::WaypointStatus::ok; });
  std::uint8_t flags = 0;
  if (!detail.path.empty()) flags |= kHasPath;
  if (!all_ok) flags |= kHasStatuses;
  if (!detail.cut_segments.empty()) flags |= kHasCut;
  if (detail.approach_failed) flags |= kApproachFailed;
  out.clear();
  out.reserve(kHeaderBytes + detail.path.size() * kJointsBytes + status_bytes(n) + cut_bytes(n) + kObjectivesBytes);
  out.push_back(static_cast<char>(kEvaluationRecordFormat));
  out.push_back(static_cast<char>(flags));
  put_u32(out, 0);  // the constraint cost, written by finish_evaluation_record
  put_u16(out, static_cast<std::uint16_t>(n));
  for (const kinematics::Joints& q : detail.path) {
    for (double v : q) put_double(out, v);
  }
  if (flags & kHasStatuses) {
    const std::size_t at = out.size();
    out.append(status_bytes(n), '\0');
    for (std::size_t i = 0; i < n; ++i) {
      out[at + i / 4] = static_cast<char>(static_cast<unsigned char>(out[at + i / 4]) |
                                          (status_code(detail.waypoints[i]) << (2 * (i % 4))));
    }
  }
  if (flags & kHasCut) {
    const std::size_t at = out.size();
    out.append(cut_bytes(n), '\0');
    for (std::size_t i = 0; i + 1 < n; ++i) {
      if (detail.cut_segments[i] != 0) {
        out[at + i / 8] = static_cast<char>(static_cast<unsigned char>(out[at + i / 8]) | (1u << (i % 8)));
      }
    }
  }
}

void finish_evaluation_record(const evaluate::GraspScore& score, std::string& out) {
  if (out.size() < kHeaderBytes || static_cast<std::uint8_t>(out[0]) != kEvaluationRecordFormat)
    throw std::invalid_argument("finish_evaluation_record: no record begun");
  if (score.constraint_cost < 0) throw std::invalid_argument("a constraint cost is never negative");
  const auto cost = static_cast<std::uint32_t>(score.constraint_cost);
  for (int i = 0; i < 4; ++i) out[2 + static_cast<std::size_t>(i)] = static_cast<char>((cost >> (8 * i)) & 0xffu);
  // Infeasible grasps all carry the same objectives; storing them would cost 32 bytes each.
  if (has_default_objectives(score.total, score.joint_motion, score.deformation_mm, score.manipulability)) return;
  out[1] = static_cast<char>(static_cast<std::uint8_t>(out[1]) | kHasObjectives);
  for (double v : {score.total, score.joint_motion, score.deformation_mm, score.manipulability}) put_double(out, v);
}

std::string encode_evaluation(const evaluate::GraspScore& score, const evaluate::EvaluationDetail& detail) {
  std::string out;
  begin_evaluation_record(detail, out);
  finish_evaluation_record(score, out);
  return out;
}

std::optional<CachedEvaluation> decode_evaluation(std::string_view bytes) {
  const std::optional<RecordLayout> layout = parse_layout(bytes);
  if (!layout) return std::nullopt;
  const RecordLayout& r = *layout;
  const std::size_t n = r.waypoints;
  CachedEvaluation e;
  e.score = score_of(bytes, r);
  e.approach_failed = (r.flags & kApproachFailed) != 0;
  if (r.flags & kHasPath) {
    e.path.assign(n, kinematics::Joints(kinematics::kArmJoints));
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = 0; j < kinematics::kArmJoints; ++j) {
        e.path[i][j] = get_double(bytes, r.path_at + (i * kinematics::kArmJoints + j) * 8);
      }
    }
  }
  e.waypoints.assign(n, evaluate::WaypointStatus::ok);
  if (r.flags & kHasStatuses) {
    constexpr evaluate::WaypointStatus kByCode[] = {evaluate::WaypointStatus::ok, evaluate::WaypointStatus::unreachable,
                                                    evaluate::WaypointStatus::colliding};
    for (std::size_t i = 0; i < n; ++i) {
      e.waypoints[i] = kByCode[(static_cast<unsigned char>(bytes[r.statuses_at + i / 4]) >> (2 * (i % 4))) & 3u];
    }
  }
  if (r.flags & kHasCut) {
    e.cut_segments.resize(n > 0 ? n - 1 : 0);
    for (std::size_t i = 0; i + 1 < n; ++i) {
      const auto byte = static_cast<unsigned char>(bytes[r.cut_at + i / 8]);
      e.cut_segments[i] = static_cast<std::uint8_t>((byte >> (i % 8)) & 1u);
    }
  }
  return e;
}

std::optional<evaluate::GraspScore> decode_evaluation_score(std::string_view bytes, std::size_t waypoint_count) {
  const std::optional<RecordLayout> layout = parse_layout(bytes);
  if (!layout || layout->waypoints != waypoint_count) return std::nullopt;
  return score_of(bytes, *layout);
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
