#include "fea/beam_model.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace pipegrasp::fea {

namespace {

Eigen::Matrix3d cross_matrix(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return s;
}

// Appends the chain of `count` equal elements from node `start` to node `end` along the
// segment p0 → p1; interior nodes are appended to out.nodes.
void append_chain(BeamModel& out, int start, int end, const Eigen::Vector3d& p0,
                  const Eigen::Vector3d& p1, int count, const TubeProperties& props, int group) {
  int previous = start;
  for (int j = 1; j <= count; ++j) {
    int next = end;
    if (j < count) {
      // Interpolating between the ends (not stepping) keeps the last interior node exactly
      // on the segment and the element lengths equal to rounding.
      const double t = static_cast<double>(j) / count;
      out.nodes.push_back(p0 + t * (p1 - p0));
      next = static_cast<int>(out.nodes.size()) - 1;
    }
    out.elements.push_back(BeamElement{previous, next, props, group});
    previous = next;
  }
}

}  // namespace

double shear_coefficient(double diameter_ratio, double poisson) {
  const double m2 = diameter_ratio * diameter_ratio;
  const double a = (1.0 + m2) * (1.0 + m2);
  return 6.0 * (1.0 + poisson) * a / ((7.0 + 6.0 * poisson) * a + (20.0 + 12.0 * poisson) * m2);
}

TubeProperties tube_properties(const frame::PipeFrame& frame, int section, bool shear) {
  const frame::Section& s = frame.section(section);
  const frame::Material& m = frame.materials().at(static_cast<std::size_t>(s.material));
  TubeProperties p;
  p.ea_n = m.youngs_modulus_pa * s.area_m2;
  p.ei_nm2 = m.youngs_modulus_pa * s.second_moment_m4;
  p.gj_nm2 = m.shear_modulus_pa * 2.0 * s.second_moment_m4;
  p.mass_per_length_kg_m = s.mass_per_length_kg_m;
  if (shear) {
    // E and G > 0 give ν > −1, and so κ > 0.
    const double poisson = m.youngs_modulus_pa / (2.0 * m.shear_modulus_pa) - 1.0;
    p.shear_rigidity_n = shear_coefficient(s.inner_diameter_m / s.outer_diameter_m, poisson) *
                         m.shear_modulus_pa * s.area_m2;
  }
  return p;
}

FeaModel::FeaModel(const frame::PipeFrame& frame, FeaSettings settings)
    : settings_(std::move(settings)) {
  static std::atomic<std::uint64_t> next_uid{1};
  uid_ = next_uid.fetch_add(1, std::memory_order_relaxed);
  if (!(settings_.max_element_m > 0) || !std::isfinite(settings_.max_element_m)) {
    throw std::invalid_argument("fea: max_element_m must be a positive finite length");
  }
  nodes_.reserve(frame.nodes().size());
  for (const frame::Node& n : frame.nodes()) nodes_.push_back(n.position);
  sections_.reserve(frame.sections().size());
  for (int s = 0; s < static_cast<int>(frame.sections().size()); ++s) {
    const frame::Section& fs = frame.section(s);
    SectionData d;
    d.from = fs.from;
    d.to = fs.to;
    d.length_m = fs.length_m;
    d.props = tube_properties(frame, s, settings_.shear);
    d.elements = elements_for(fs.length_m);
    total_mass_kg_ += d.props.mass_per_length_kg_m * d.length_m;
    sections_.push_back(d);
  }
}

double FeaModel::section_length_m(int section) const { return this->section(section).length_m; }

int FeaModel::elements_for(double length_m) const {
  // The small allowance keeps 200 mm / 25 mm at 8 elements despite rounding of the quotient.
  const double q = length_m / settings_.max_element_m;
  return std::max(1, static_cast<int>(std::ceil(q * (1.0 - 1e-12))));
}

void build_beam_model(const FeaModel& model, int section, double len_m, BeamModel& out) {
  if (section < 0 || section >= model.section_count()) {
    throw std::out_of_range("fea: grasp section index " + std::to_string(section) +
                            " out of range");
  }
  const FeaModel::SectionData& gs = model.section(section);
  if (!std::isfinite(len_m) || len_m < -kNodeSnap_m || len_m > gs.length_m + kNodeSnap_m) {
    throw std::out_of_range("fea: grasp len " + std::to_string(len_m) +
                            " m outside section of length " + std::to_string(gs.length_m) + " m");
  }
  const auto& frame_nodes = model.frame_nodes();
  out.nodes.assign(frame_nodes.begin(), frame_nodes.end());
  out.elements.clear();
  out.model_uid = model.uid();

  int group = 0;
  for (int s = 0; s < model.section_count(); ++s) {
    const FeaModel::SectionData& d = model.section(s);
    const Eigen::Vector3d& p0 = frame_nodes[static_cast<std::size_t>(d.from)];
    const Eigen::Vector3d& p1 = frame_nodes[static_cast<std::size_t>(d.to)];
    if (s != section) {
      append_chain(out, d.from, d.to, p0, p1, d.elements, d.props, group++);
      continue;
    }
    if (len_m <= kNodeSnap_m) {
      append_chain(out, d.from, d.to, p0, p1, d.elements, d.props, group++);
      out.clamped_node = d.from;
      out.topology_key = {section, 0, d.elements};
    } else if (len_m >= d.length_m - kNodeSnap_m) {
      append_chain(out, d.from, d.to, p0, p1, d.elements, d.props, group++);
      out.clamped_node = d.to;
      out.topology_key = {section, d.elements, 0};
    } else {
      const int n1 = model.elements_for(len_m);
      const int n2 = model.elements_for(d.length_m - len_m);
      const Eigen::Vector3d pg = p0 + (len_m / d.length_m) * (p1 - p0);
      // Part 1 (start → grasp): its interior nodes, then the grasp node, so that numbering
      // runs from the section's start to its end.
      int previous = d.from;
      int grasp_node = -1;
      for (int j = 1; j <= n1; ++j) {
        out.nodes.push_back(j < n1 ? Eigen::Vector3d(p0 + (static_cast<double>(j) / n1) * (pg - p0))
                                   : pg);
        const int next = static_cast<int>(out.nodes.size()) - 1;
        out.elements.push_back(BeamElement{previous, next, d.props, group});
        previous = next;
        grasp_node = next;
      }
      ++group;
      append_chain(out, grasp_node, d.to, pg, p1, n2, d.props, group++);
      out.clamped_node = grasp_node;
      out.topology_key = {section, n1, n2};
    }
  }
}

BeamModel build_beam_model(const FeaModel& model, int section, double len_m) {
  BeamModel m;
  build_beam_model(model, section, len_m, m);
  return m;
}

Eigen::Matrix<double, 12, 12> element_stiffness(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                                const TubeProperties& p) {
  // With I_y = I_z every 3×3 block of the local matrix is a combination of the axial
  // projector P = êêᵀ, its complement Q and the cross matrix [ê]×, which rotate into the pipe
  // frame unchanged in form: far cheaper than Tᵀ K T and exact to rounding.
  const Eigen::Vector3d d = b - a;
  const double L = d.norm();
  const Eigen::Vector3d e = d / L;
  const Eigen::Matrix3d P = e * e.transpose();
  const Eigen::Matrix3d Q = Eigen::Matrix3d::Identity() - P;
  const Eigen::Matrix3d S = cross_matrix(e);
  // Φ, the shear flexibility over the bending flexibility, is +0 for a tube rigid in shear:
  // then every factor below is the Euler–Bernoulli one to the bit (multiplied by 1, 4 + 0, …).
  const double phi = 12.0 * p.ei_nm2 / (p.shear_rigidity_n * L * L);
  const double c = 6.0 * p.ei_nm2 / (L * L * (1.0 + phi));
  const Eigen::Matrix3d kuu = (p.ea_n / L) * P + (12.0 * p.ei_nm2 / (L * L * L * (1.0 + phi))) * Q;
  const Eigen::Matrix3d ktt1 = (p.gj_nm2 / L) * P + ((4.0 + phi) * p.ei_nm2 / (L * (1.0 + phi))) * Q;
  const Eigen::Matrix3d ktt2 = (-p.gj_nm2 / L) * P + ((2.0 - phi) * p.ei_nm2 / (L * (1.0 + phi))) * Q;
  const Eigen::Matrix3d cs = c * S;
  Eigen::Matrix<double, 12, 12> k;
  k.block<3, 3>(0, 0) = kuu;
  k.block<3, 3>(0, 3) = -cs;
  k.block<3, 3>(0, 6) = -kuu;
  k.block<3, 3>(0, 9) = -cs;
  k.block<3, 3>(3, 0) = cs;
  k.block<3, 3>(3, 3) = ktt1;
  k.block<3, 3>(3, 6) = -cs;
  k.block<3, 3>(3, 9) = ktt2;
  k.block<3, 3>(6, 0) = -kuu;
  k.block<3, 3>(6, 3) = cs;
  k.block<3, 3>(6, 6) = kuu;
  k.block<3, 3>(6, 9) = cs;
  k.block<3, 3>(9, 0) = cs;
  k.block<3, 3>(9, 3) = ktt2;
  k.block<3, 3>(9, 6) = -cs;
  k.block<3, 3>(9, 9) = ktt1;
  return k;
}

Eigen::Matrix<double, 12, 1> element_gravity_load(const Eigen::Vector3d& a,
                                                  const Eigen::Vector3d& b, const TubeProperties& p,
                                                  const Eigen::Vector3d& g) {
  const Eigen::Vector3d d = b - a;
  const double L = d.norm();
  const Eigen::Vector3d e = d / L;
  const Eigen::Vector3d w = p.mass_per_length_kg_m * g;
  // Only the transverse part of w bends the element; ê × w already discards the axial part.
  const Eigen::Vector3d m = (L * L / 12.0) * e.cross(w);
  Eigen::Matrix<double, 12, 1> f;
  f << 0.5 * L * w, m, 0.5 * L * w, -m;
  return f;
}

Eigen::SparseMatrix<double> assemble_full_stiffness(const BeamModel& model) {
  const int n = 6 * static_cast<int>(model.nodes.size());
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(model.elements.size() * 144);
  for (const BeamElement& el : model.elements) {
    const auto k = element_stiffness(model.nodes[static_cast<std::size_t>(el.node_a)],
                                     model.nodes[static_cast<std::size_t>(el.node_b)], el.props);
    const int base[2] = {6 * el.node_a, 6 * el.node_b};
    for (int r = 0; r < 12; ++r)
      for (int c = 0; c < 12; ++c)
        t.emplace_back(base[r / 6] + r % 6, base[c / 6] + c % 6, k(r, c));
  }
  Eigen::SparseMatrix<double> K(n, n);
  K.setFromTriplets(t.begin(), t.end());
  return K;
}

Eigen::VectorXd assemble_full_gravity_load(const BeamModel& model, const Eigen::Vector3d& g) {
  Eigen::VectorXd f = Eigen::VectorXd::Zero(6 * static_cast<Eigen::Index>(model.nodes.size()));
  for (const BeamElement& el : model.elements) {
    const auto fe =
        element_gravity_load(model.nodes[static_cast<std::size_t>(el.node_a)],
                             model.nodes[static_cast<std::size_t>(el.node_b)], el.props, g);
    f.segment<6>(6 * el.node_a) += fe.head<6>();
    f.segment<6>(6 * el.node_b) += fe.tail<6>();
  }
  return f;
}

}  // namespace pipegrasp::fea
