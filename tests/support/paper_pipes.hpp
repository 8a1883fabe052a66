#pragma once
// The paper's Pipe1 (§3.2, Fig. 5) as a PipeSpec for tests: nodes in the pipe frame, six copper
// sections OD 12 / ID 10 mm (Table 4), unless another material is given.

#include <string>

#include "frame/pipe_frame.hpp"

namespace pipegrasp::test {

inline frame::Material paper_copper() { return {"copper", 8960, 110e9, 40e9}; }

/// Pipe1 with every section of `material` (its name is used for the sections).
inline frame::PipeSpec paper_pipe1_spec(const frame::Material& material = paper_copper()) {
  frame::PipeSpec spec;
  spec.materials = {material};
  const double xyz_mm[][3] = {{0, 0, 0},       {200, 0, 0},      {200, 200, 0},  {200, 200, 150},
                              {400, 200, 150}, {200, -200, 150}, {200, -200, 250}};
  for (int i = 0; i < 7; ++i) {
    spec.nodes.push_back({"N" + std::to_string(i + 1),
                          Eigen::Vector3d(xyz_mm[i][0], xyz_mm[i][1], xyz_mm[i][2]) / 1000.0});
  }
  const char* ends[][2] = {{"N1", "N2"}, {"N2", "N3"}, {"N3", "N4"},
                           {"N4", "N5"}, {"N4", "N6"}, {"N6", "N7"}};
  for (int i = 0; i < 6; ++i) {
    spec.sections.push_back({"S" + std::to_string(i + 1), ends[i][0], ends[i][1], 0.012, 0.010,
                             material.name, {}});
  }
  return spec;
}

}  // namespace pipegrasp::test
