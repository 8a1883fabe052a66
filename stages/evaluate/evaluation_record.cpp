#include "evaluate/evaluation_record.hpp"

#include <algorithm>
#include <bit>
#include <limits>
#include <stdexcept>

namespace pipegrasp::evaluate {
namespace {

// --- little-endian value encoding -----------------------------------------------------------

void put_u16(std::string& out, std::uint16_t value) {
  out.push_back(static_cast<char>(value & 0xffu));
  out.push_back(static_cast<char>(value >> 8));
}

void put_u32(std::string& out, std::uint32_t value) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((value >> (8 * i)) & 0xffu));
}

void put_double(std::string& out, double value) {
  const auto bits = std::bit_cast<std::uint64_t>(value);
  char bytes[8];
  for (int i = 0; i < 8; ++i) bytes[i] = static_cast<char>((bits >> (8 * i)) & 0xffu);
  out.append(bytes, 8);
}

// Unsigned little-endian integer of `bytes` bytes at `at`; the caller has checked the length.
std::uint64_t get_le(std::string_view in, std::size_t at, int bytes) {
  std::uint64_t value = 0;
  for (int i = 0; i < bytes; ++i)
    value |= static_cast<std::uint64_t>(static_cast<unsigned char>(in[at + static_cast<std::size_t>(i)]))
             << (8 * i);
  return value;
}

double get_double(std::string_view in, std::size_t at) { return std::bit_cast<double>(get_le(in, at, 8)); }

enum : std::uint8_t {
  kHasObjectives = 1u << 0,
  kHasPath = 1u << 1,
  kHasStatuses = 1u << 2,
  kHasCut = 1u << 3,
  kApproachFailed = 1u << 4,
  kKnownFlags = kHasObjectives | kHasPath | kHasStatuses | kHasCut | kApproachFailed,
};
constexpr std::size_t kHeaderBytes = 8;
constexpr std::size_t kObjectivesBytes = (1 + kObjectiveCount) * 8;  // total, then each objective
constexpr std::size_t kMaxWaypoints = 0xffff;

std::size_t status_bytes(std::size_t n) { return (n + 3) / 4; }
std::size_t cut_bytes(std::size_t n) { return n > 0 ? (n - 1 + 7) / 8 : 0; }

std::uint8_t status_code(WaypointStatus status) {
  switch (status) {
    case WaypointStatus::ok: return 0;
    case WaypointStatus::unreachable: return 1;
    case WaypointStatus::colliding: return 2;
  }
  throw std::invalid_argument("unknown waypoint status");
}

bool same_bits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

// The objectives of every infeasible score, which a record leaves out.
bool has_default_objectives(double total, const ObjectiveVector& objectives) {
  return same_bits(total, GraspScore::kInfinityCost) &&
         std::all_of(objectives.value.begin(), objectives.value.end(), [](double v) { return same_bits(v, 0.0); });
}

ObjectiveVector read_objectives(std::string_view in, std::size_t at) {
  ObjectiveVector objectives;
  for (std::size_t k = 0; k < kObjectiveCount; ++k) objectives[k] = get_double(in, at + 8 * (k + 1));
  return objectives;
}

// What the header of a record says, once the whole record has been checked.
struct RecordLayout {
  std::uint8_t flags = 0;
  std::uint32_t constraint_cost = 0;
  std::size_t waypoints = 0;
  std::size_t path_at = 0, statuses_at = 0, cut_at = 0, objectives_at = 0;
};

// Checks that `in` is exactly a format-2 record with `joint_count` joints per configuration
// and says where its parts are.
std::optional<RecordLayout> parse_layout(std::string_view in, std::size_t joint_count) {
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
  if (r.flags & kHasPath) at += n * joint_count * 8;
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
  if ((r.flags & kHasObjectives) &&
      has_default_objectives(get_double(in, r.objectives_at), read_objectives(in, r.objectives_at))) {
    return std::nullopt;
  }
  return r;
}

GraspScore score_of(std::string_view in, const RecordLayout& r) {
  GraspScore s;
  s.constraint_cost = static_cast<int>(r.constraint_cost);
  if (r.flags & kHasObjectives) {
    s.total = get_double(in, r.objectives_at);
    s.objectives = read_objectives(in, r.objectives_at);
  } else {
    s.total = GraspScore::kInfinityCost;
    s.objectives = ObjectiveVector{};
  }
  return s;
}

}  // namespace

EvaluationDetail EvaluationRecord::detail() const noexcept {
  EvaluationDetail d;
  d.path = path;
  d.waypoints = waypoints;
  d.cut_segments = cut_segments;
  d.approach_failed = approach_failed;
  return d;
}

void begin_evaluation_record(const EvaluationDetail& detail, std::string& out) {
  const std::size_t n = detail.waypoints.size();
  if (n > kMaxWaypoints) throw std::invalid_argument("an evaluation record holds at most 65535 waypoints");
  if (!detail.path.empty() && detail.path.size() != n)
    throw std::invalid_argument("an evaluation record's path needs one configuration per waypoint");
  if (!detail.cut_segments.empty() && detail.cut_segments.size() + 1 != n)
    throw std::invalid_argument("an evaluation record's cut flags need one flag per segment");
  const std::size_t joint_count = detail.path.empty() ? 0 : detail.path.front().size();
  for (const kinematics::Joints& q : detail.path) {
    if (q.size() != joint_count)
      throw std::invalid_argument("an evaluation record's configurations need one joint count");
  }
  const bool all_ok = std::all_of(detail.waypoints.begin(), detail.waypoints.end(),
                                  [](WaypointStatus w) { return w == WaypointStatus::ok; });
  std::uint8_t flags = 0;
  if (!detail.path.empty()) flags |= kHasPath;
  if (!all_ok) flags |= kHasStatuses;
  if (!detail.cut_segments.empty()) flags |= kHasCut;
  if (detail.approach_failed) flags |= kApproachFailed;
  out.clear();
  out.reserve(kHeaderBytes + detail.path.size() * joint_count * 8 + status_bytes(n) + cut_bytes(n) + kObjectivesBytes);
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

void finish_evaluation_record(const GraspScore& score, std::string& out) {
  if (out.size() < kHeaderBytes || static_cast<std::uint8_t>(out[0]) != kEvaluationRecordFormat)
    throw std::invalid_argument("finish_evaluation_record: no record begun");
  if (score.constraint_cost < 0) throw std::invalid_argument("a constraint cost is never negative");
  const auto cost = static_cast<std::uint32_t>(score.constraint_cost);
  for (int i = 0; i < 4; ++i) out[2 + static_cast<std::size_t>(i)] = static_cast<char>((cost >> (8 * i)) & 0xffu);
  // Infeasible grasps all carry the same objectives; storing them would cost 32 bytes each.
  if (has_default_objectives(score.total, score.objectives)) return;
  out[1] = static_cast<char>(static_cast<std::uint8_t>(out[1]) | kHasObjectives);
  put_double(out, score.total);
  for (double v : score.objectives.value) put_double(out, v);
}

std::string encode_evaluation(const GraspScore& score, const EvaluationDetail& detail) {
  std::string out;
  begin_evaluation_record(detail, out);
  finish_evaluation_record(score, out);
  return out;
}

std::optional<EvaluationRecord> decode_evaluation(std::string_view bytes, std::size_t joint_count) {
  const std::optional<RecordLayout> layout = parse_layout(bytes, joint_count);
  if (!layout) return std::nullopt;
  const RecordLayout& r = *layout;
  const std::size_t n = r.waypoints;
  EvaluationRecord e;
  e.score = score_of(bytes, r);
  e.approach_failed = (r.flags & kApproachFailed) != 0;
  if (r.flags & kHasPath) {
    e.path.assign(n, kinematics::Joints(joint_count));
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = 0; j < joint_count; ++j) {
        e.path[i][j] = get_double(bytes, r.path_at + (i * joint_count + j) * 8);
      }
    }
  }
  e.waypoints.assign(n, WaypointStatus::ok);
  if (r.flags & kHasStatuses) {
    constexpr WaypointStatus kByCode[] = {WaypointStatus::ok, WaypointStatus::unreachable, WaypointStatus::colliding};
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

std::optional<GraspScore> decode_evaluation_score(std::string_view bytes, std::size_t waypoint_count,
                                                  std::size_t joint_count) {
  const std::optional<RecordLayout> layout = parse_layout(bytes, joint_count);
  if (!layout || layout->waypoints != waypoint_count) return std::nullopt;
  return score_of(bytes, *layout);
}

}  // namespace pipegrasp::evaluate
