#pragma once
// Small pipes for the FEA tests, built through PipeFrame::build like an order would be.

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "fea/beam_model.hpp"
#include "frame/pipe_frame.hpp"
#include "support/paper_pipes.hpp"

namespace pipegrasp::fea::test {

inline constexpr double kG = 9.80665;
inline constexpr double kPiT = 3.14159265358979323846;

inline frame::Material copper() { return {"copper", 8960.0, 110e9, 40e9}; }
inline frame::Material pvc() { return {"pvc", 1380.0, 3.0e9, 1.1e9}; }

struct TubeSection {
  std::string from, to;
  double od_mm = 12, id_mm = 10;
  std::string material = "copper";
};

/// nodes: id and position in mm.
inline frame::PipeFrame make_pipe(const std::vector<std::pair<std::string, Eigen::Vector3d>>& nodes,
                                  const std::vector<TubeSection>& sections,
                                  std::vector<frame::Material> materials = {copper()}) {
  frame::PipeSpec spec;
  spec.materials = std::move(materials);
  for (const auto& [id, p_mm] : nodes) spec.nodes.push_back({id, p_mm / 1000.0});
  int i = 0;
  for (const TubeSection& s : sections) {
    frame::SectionSpec ss;
    ss.id = "S" + std::to_string(++i);
    ss.from = s.from;
    ss.to = s.to;
    ss.outer_diameter_m = s.od_mm / 1000.0;
    ss.inner_diameter_m = s.id_mm / 1000.0;
    ss.material = s.material;
    spec.sections.push_back(ss);
  }
  return frame::PipeFrame::build(spec);
}

/// Closed-form tube constants, computed independently of the library.
struct Tube {
  double A, I, J, w_per_g;  // w_per_g = ρA (N/m per m/s²)
  double E, G;
  Tube(double od_mm, double id_mm, const frame::Material& m) {
    const double D = od_mm / 1000.0, d = id_mm / 1000.0;
    A = kPiT * (D * D - d * d) / 4.0;
    I = kPiT * (D * D * D * D - d * d * d * d) / 64.0;
    J = 2.0 * I;
    w_per_g = m.density_kg_m3 * A;
    E = m.youngs_modulus_pa;
    G = m.shear_modulus_pa;
  }
};

/// The paper's Pipe1 (copper OD 12 / ID 10 unless told otherwise).
inline frame::PipeFrame pipe1(const frame::Material& material = copper()) {
  return frame::PipeFrame::build(pipegrasp::test::paper_pipe1_spec(material));
}

inline double rel_err(double got, double want) { return std::abs(got - want) / std::abs(want); }

}  // namespace pipegrasp::fea::test
