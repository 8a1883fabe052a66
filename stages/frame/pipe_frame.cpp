#include "frame/pipe_frame.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <map>
#include <numeric>
#include <sstream>

#include "core/pose.hpp"

namespace pipegrasp::frame {
namespace {

[[noreturn]] void fail(const Origin& origin, const std::string& message) {
  throw InputError(origin.where, origin.path, message);
}

Origin origin_of(const std::vector<Origin>& origins, std::size_t index, const Origin& fallback,
                 const std::string& what) {
  if (index < origins.size()) return origins[index];
  Origin o = fallback;
  o.path = (o.path.empty() ? "" : o.path + ".") + what + "[" + std::to_string(index) + "]";
  return o;
}

Origin section_origin(const SectionSpec& spec, std::size_t index, const Origin& pipe) {
  if (!spec.origin.path.empty() || spec.origin.where.line > 0) return spec.origin;
  return origin_of({}, index, pipe, "sections");
}

bool positive_finite(double v) { return std::isfinite(v) && v > 0; }

std::string mm(double metres) {
  std::ostringstream out;
  out.precision(6);
  out << metres * 1000.0 << " mm";
  return out.str();
}

// Closest distance between segments p0–p1 and q0–q1 (Ericson, Real-Time Collision Detection
// §5.1.9), robust for parallel segments.
double segment_distance(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                        const Eigen::Vector3d& q0, const Eigen::Vector3d& q1) {
  const Eigen::Vector3d d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  const double c = d1.dot(r), b = d1.dot(d2);
  const double denom = a * e - b * b;
  double s = denom > 1e-18 * a * e ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
  double t = (b * s + f) / e;
  if (t < 0.0) {
    t = 0.0;
    s = std::clamp(-c / a, 0.0, 1.0);
  } else if (t > 1.0) {
    t = 1.0;
    s = std::clamp((b - c) / a, 0.0, 1.0);
  }
  return ((p0 + s * d1) - (q0 + t * d2)).norm();
}

}  // namespace

PipeFrame PipeFrame::build(const PipeSpec& spec) {
  PipeFrame frame;
  if (spec.sections.empty()) fail(spec.origin, "expected at least one section");

  std::map<std::string, int> material_index;
  for (std::size_t i = 0; i < spec.materials.size(); ++i) {
    const Material& m = spec.materials[i];
    const Origin origin = origin_of(spec.material_origins, i, spec.origin, "materials");
    if (!material_index.emplace(m.name, static_cast<int>(i)).second) {
      fail(origin, "duplicate material name '" + m.name + "'");
    }
    if (!positive_finite(m.density_kg_m3) || !positive_finite(m.youngs_modulus_pa) ||
        !positive_finite(m.shear_modulus_pa)) {
      fail(origin, "material '" + m.name + "': density and moduli must be positive and finite");
    }
    frame.materials_.push_back(m);
  }

  std::map<std::string, int> node_index;
  for (std::size_t i = 0; i < spec.nodes.size(); ++i) {
    const Node& n = spec.nodes[i];
    const Origin origin = origin_of(spec.node_origins, i, spec.origin, "nodes");
    if (!n.position.allFinite()) fail(origin, "node '" + n.id + "': coordinates must be finite");
    if (!node_index.emplace(n.id, static_cast<int>(i)).second) {
      fail(origin, "duplicate node id '" + n.id + "'");
    }
    frame.nodes_.push_back(n);
  }

  std::map<std::string, int> section_ids;
  std::map<std::pair<int, int>, int> node_pairs;
  for (std::size_t i = 0; i < spec.sections.size(); ++i) {
    const SectionSpec& s = spec.sections[i];
    const Origin origin = section_origin(s, i, spec.origin);
    if (!section_ids.emplace(s.id, static_cast<int>(i)).second) {
      fail(origin, "duplicate section id '" + s.id + "'");
    }
    auto node_of = [&](const std::string& id, const char* field) {
      auto found = node_index.find(id);
      if (found == node_index.end()) {
        fail(origin, "section '" + s.id + "': " + field + " names unknown node '" + id + "'");
      }
      return found->second;
    };
    Section section;
    section.id = s.id;
    section.from = node_of(s.from, "from");
    section.to = node_of(s.to, "to");
    auto material = material_index.find(s.material);
    if (material == material_index.end()) {
      fail(origin, "section '" + s.id + "': unknown material '" + s.material + "'");
    }
    section.material = material->second;
    if (!positive_finite(s.outer_diameter_m) || !positive_finite(s.inner_diameter_m)) {
      fail(origin, "section '" + s.id + "': diameters must be positive and finite");
    }
    if (!(s.outer_diameter_m > s.inner_diameter_m)) {
      fail(origin, "section '" + s.id + "': outer diameter " + mm(s.outer_diameter_m) +
                       " must exceed inner diameter " + mm(s.inner_diameter_m));
    }
    section.outer_diameter_m = s.outer_diameter_m;
    section.inner_diameter_m = s.inner_diameter_m;
    const Eigen::Vector3d span =
        frame.nodes_[static_cast<std::size_t>(section.to)].position -
        frame.nodes_[static_cast<std::size_t>(section.from)].position;
    section.length_m = span.norm();
    if (!(section.length_m >= 1e-6)) {
      fail(origin, "section '" + s.id + "' has zero length (" + s.from + " and " + s.to +
                       " coincide)");
    }
    const auto key = std::minmax(section.from, section.to);
    if (auto [it, fresh] = node_pairs.emplace(key, static_cast<int>(i)); !fresh) {
      fail(origin, "section '" + s.id + "' joins the same nodes as section '" +
                       spec.sections[static_cast<std::size_t>(it->second)].id + "'");
    }
    section.direction = span / section.length_m;
    const double D = s.outer_diameter_m, d = s.inner_diameter_m;
    section.area_m2 = kPi * (D * D - d * d) / 4.0;
    section.second_moment_m4 = kPi * (D * D * D * D - d * d * d * d) / 64.0;
    section.mass_per_length_kg_m = frame.materials_[static_cast<std::size_t>(section.material)]
                                       .density_kg_m3 * section.area_m2;
    frame.sections_.push_back(section);
  }

  const std::size_t node_count = frame.nodes_.size();
  frame.ends_at_node_.assign(node_count, {});
  for (std::size_t i = 0; i < frame.sections_.size(); ++i) {
    const Section& s = frame.sections_[i];
    frame.ends_at_node_[static_cast<std::size_t>(s.from)].push_back({static_cast<int>(i), true});
    frame.ends_at_node_[static_cast<std::size_t>(s.to)].push_back({static_cast<int>(i), false});
  }
  for (std::size_t n = 0; n < node_count; ++n) {
    if (frame.ends_at_node_[n].empty()) {
      fail(origin_of(spec.node_origins, n, spec.origin, "nodes"),
           "node '" + frame.nodes_[n].id + "' is not used by any section");
    }
  }

  // Connectivity: union-find over nodes.
  std::vector<std::size_t> parent(node_count);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](std::size_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (const Section& s : frame.sections_) {
    parent[find(static_cast<std::size_t>(s.from))] = find(static_cast<std::size_t>(s.to));
  }
  for (std::size_t i = 0; i < frame.sections_.size(); ++i) {
    if (find(static_cast<std::size_t>(frame.sections_[i].from)) !=
        find(static_cast<std::size_t>(frame.sections_[0].from))) {
      fail(section_origin(spec.sections[i], i, spec.origin),
           "the pipe is not connected: section '" + frame.sections_[i].id +
               "' is not joined to section '" + frame.sections_[0].id + "'");
    }
  }

  // Overlap: solid tubes cannot pass through one another.
  const double fold_cos = std::cos(deg_to_rad(1.0));
  for (std::size_t i = 0; i < frame.sections_.size(); ++i) {
    const Section& a = frame.sections_[i];
    for (std::size_t j = i + 1; j < frame.sections_.size(); ++j) {
      const Section& b = frame.sections_[j];
      int shared = -1;
      if (a.from == b.from || a.from == b.to) shared = a.from;
      if (a.to == b.from || a.to == b.to) shared = a.to;
      std::string problem;
      if (shared >= 0) {
        const Eigen::Vector3d out_a = shared == a.from ? a.direction : Eigen::Vector3d(-a.direction);
        const Eigen::Vector3d out_b = shared == b.from ? b.direction : Eigen::Vector3d(-b.direction);
        if (out_a.dot(out_b) > fold_cos) problem = "runs along";
      } else {
        const double gap = segment_distance(frame.point_on(static_cast<int>(i), 0), frame.point_on(static_cast<int>(i), a.length_m),
                                            frame.point_on(static_cast<int>(j), 0), frame.point_on(static_cast<int>(j), b.length_m));
        if (gap < (a.outer_diameter_m + b.outer_diameter_m) / 2.0) problem = "passes through";
      }
      if (!problem.empty()) {
        fail(section_origin(spec.sections[j], j, spec.origin),
             "section '" + b.id + "' overlaps section '" + a.id + "' (it " + problem + " it)");
      }
    }
  }

  frame.neighbours_at_start_.assign(frame.sections_.size(), {});
  frame.neighbours_at_end_.assign(frame.sections_.size(), {});
  for (std::size_t i = 0; i < frame.sections_.size(); ++i) {
    const Section& s = frame.sections_[i];
    for (const SectionEnd& end : frame.ends_at_node_[static_cast<std::size_t>(s.from)]) {
      if (end.section != static_cast<int>(i)) frame.neighbours_at_start_[i].push_back(end);
    }
    for (const SectionEnd& end : frame.ends_at_node_[static_cast<std::size_t>(s.to)]) {
      if (end.section != static_cast<int>(i)) frame.neighbours_at_end_[i].push_back(end);
    }
  }
  return frame;
}

int PipeFrame::section_index(const std::string& id) const {
  for (std::size_t i = 0; i < sections_.size(); ++i) {
    if (sections_[i].id == id) return static_cast<int>(i);
  }
  return -1;
}

std::span<const SectionEnd> PipeFrame::ends_at_node(int node) const {
  return ends_at_node_.at(static_cast<std::size_t>(node));
}

std::span<const SectionEnd> PipeFrame::neighbours(int section, bool at_start) const {
  const auto index = static_cast<std::size_t>(section);
  return at_start ? neighbours_at_start_.at(index) : neighbours_at_end_.at(index);
}

double PipeFrame::total_mass_kg() const {
  double mass = 0;
  for (const Section& s : sections_) mass += s.mass_per_length_kg_m * s.length_m;
  return mass;
}

Eigen::Vector3d PipeFrame::centre_of_mass_m() const {
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  for (const Section& s : sections_) {
    const Eigen::Vector3d middle =
        0.5 * (nodes_[static_cast<std::size_t>(s.from)].position + nodes_[static_cast<std::size_t>(s.to)].position);
    moment += s.mass_per_length_kg_m * s.length_m * middle;
  }
  return moment / total_mass_kg();
}

Eigen::Vector3d PipeFrame::point_on(int section, double len_m) const {
  const Section& s = sections_.at(static_cast<std::size_t>(section));
  return nodes_[static_cast<std::size_t>(s.from)].position + len_m * s.direction;
}

Eigen::Vector3d grasp_reference_direction(const Eigen::Vector3d& e) {
  const Eigen::Vector3d y = Eigen::Vector3d::UnitY();
  if (e.cross(y).norm() < 1e-9) return Eigen::Vector3d::UnitZ();
  return (y - y.dot(e) * e).normalized();
}

Eigen::Isometry3d grasp_pose(const PipeFrame& frame, const Grasp& grasp) {
  const Section& s = frame.section(grasp.section);
  const Eigen::Vector3d& e = s.direction;
  const Eigen::Vector3d r0 = grasp_reference_direction(e);
  const Eigen::Vector3d approach = std::cos(grasp.phi_rad) * r0 + std::sin(grasp.phi_rad) * e.cross(r0);
  const Eigen::Vector3d x = grasp.flipped ? Eigen::Vector3d(-e) : e;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear().col(0) = x;
  pose.linear().col(1) = approach.cross(x);
  pose.linear().col(2) = approach;
  pose.translation() = frame.point_on(grasp.section, grasp.len_m);
  return pose;
}

GraspGrid::GraspGrid(const PipeFrame& frame, double len_step_mm, double phi_step_deg)
    : len_step_mm_(len_step_mm), phi_step_deg_(phi_step_deg) {
  if (!(len_step_mm > 0) || !(phi_step_deg > 0) || !std::isfinite(len_step_mm) ||
      !std::isfinite(phi_step_deg)) {
    throw std::invalid_argument("grasp grid steps must be positive and finite");
  }
  // φ = +180° is the same grasp as −180°, so the φ grid is half-open. The 1e-9 tolerances keep
  // a 200 mm section at 1 mm steps at 201 positions despite rounding in node coordinates.
  phi_count_ = std::max(1, static_cast<int>(std::floor(360.0 / phi_step_deg - 1e-9)) + 1);
  for (const Section& s : frame.sections()) {
    const int count = static_cast<int>(std::floor(s.length_m * 1000.0 / len_step_mm + 1e-9)) + 1;
    offsets_.push_back(size_);
    position_offsets_.push_back(position_count_);
    len_counts_.push_back(count);
    size_ += static_cast<std::uint64_t>(count) * static_cast<std::uint64_t>(phi_count_) * 2u;
    position_count_ += static_cast<std::uint64_t>(count);
  }
}

std::uint64_t GraspGrid::position_index(const GridGrasp& g) const {
  return position_offsets_.at(static_cast<std::size_t>(g.section)) +
         static_cast<std::uint64_t>(g.len_index);
}

GridGrasp GraspGrid::position_at(std::uint64_t index) const {
  if (index >= position_count_) throw std::out_of_range("grasp position index out of range");
  const auto section = static_cast<std::size_t>(
      std::upper_bound(position_offsets_.begin(), position_offsets_.end(), index) - position_offsets_.begin() - 1);
  return GridGrasp{static_cast<int>(section), static_cast<int>(index - position_offsets_[section]), 0, 0};
}

std::optional<GridGrasp> GraspGrid::position_of(int section, double len_m) const {
  if (section < 0 || static_cast<std::size_t>(section) >= len_counts_.size()) return std::nullopt;
  const double len_index = std::round(len_m * 1000.0 / len_step_mm_);
  if (!(len_index >= 0 && len_index < len_count(section))) return std::nullopt;
  const GridGrasp position{section, static_cast<int>(len_index), 0, 0};
  if (std::bit_cast<std::uint64_t>(grasp(position).len_m) != std::bit_cast<std::uint64_t>(len_m)) return std::nullopt;
  return position;
}

std::uint64_t GraspGrid::index_of(const GridGrasp& g) const {
  return offsets_.at(static_cast<std::size_t>(g.section)) +
         (static_cast<std::uint64_t>(g.len_index) * static_cast<std::uint64_t>(phi_count_) +
          static_cast<std::uint64_t>(g.phi_index)) * 2u +
         static_cast<std::uint64_t>(g.theta_index);
}

GridGrasp GraspGrid::at(std::uint64_t index) const {
  if (index >= size_) throw std::out_of_range("grasp grid index out of range");
  const auto section = static_cast<std::size_t>(
      std::upper_bound(offsets_.begin(), offsets_.end(), index) - offsets_.begin() - 1);
  std::uint64_t rest = index - offsets_[section];
  GridGrasp g;
  g.section = static_cast<int>(section);
  g.theta_index = static_cast<int>(rest % 2u);
  rest /= 2u;
  g.phi_index = static_cast<int>(rest % static_cast<std::uint64_t>(phi_count_));
  g.len_index = static_cast<int>(rest / static_cast<std::uint64_t>(phi_count_));
  return g;
}

Grasp GraspGrid::grasp(const GridGrasp& g) const {
  return Grasp{g.section, len_mm(g) / 1000.0, deg_to_rad(phi_deg(g)), g.theta_index == 1};
}

std::string GraspGrid::label(const PipeFrame& frame, const GridGrasp& g) const {
  std::ostringstream out;
  out << frame.section(g.section).id << ':' << len_mm(g) << ':' << phi_deg(g) << ':'
      << (g.theta_index ? 180 : 0);
  return out.str();
}

}  // namespace pipegrasp::frame
