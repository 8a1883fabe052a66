#include "frame/pipe_frame.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/pose.hpp"
#include "support/paper_pipes.hpp"

namespace pipegrasp::frame {
namespace {


PipeSpec pipe1() { return test::paper_pipe1_spec(); }

std::string build_error(const PipeSpec& spec) {
  try {
    PipeFrame::build(spec);
  } catch (const InputError& e) {
    return e.message();
  }
  return "accepted";
}

TEST(PipeFrame, BuildsThePapersPipe1) {
  const PipeFrame frame = PipeFrame::build(pipe1());
  ASSERT_EQ(frame.sections().size(), 6u);
  EXPECT_NEAR(frame.section(4).length_m, 0.400, 1e-15);
  const double area = kPi * (0.012 * 0.012 - 0.010 * 0.010) / 4;
  EXPECT_NEAR(frame.section(0).area_m2, area, 1e-18);
  EXPECT_NEAR(frame.section(0).second_moment_m4, kPi * (std::pow(0.012, 4) - std::pow(0.010, 4)) / 64, 1e-22);
  EXPECT_NEAR(frame.total_mass_kg(), 8960 * area * 1.25, 1e-12);  // 1250 mm of tube
}

TEST(PipeFrame, AdjacencyAtATJunction) {
  const PipeFrame frame = PipeFrame::build(pipe1());
  // S3 ends at N4, where S4 and S5 start.
  const auto at_end = frame.neighbours(2, false);
  ASSERT_EQ(at_end.size(), 2u);
  EXPECT_EQ(at_end[0].section, 3);
  EXPECT_TRUE(at_end[0].at_start);
  EXPECT_EQ(at_end[1].section, 4);
  // S4 starts at N4: its neighbours there are S3 (at S3's end) and S5.
  const auto s4_start = frame.neighbours(3, true);
  ASSERT_EQ(s4_start.size(), 2u);
  EXPECT_EQ(s4_start[0].section, 2);
  EXPECT_FALSE(s4_start[0].at_start);
  EXPECT_EQ(frame.neighbours(0, true).size(), 0u);  // N1 is a free end
  EXPECT_EQ(frame.ends_at_node(3).size(), 3u);
}

TEST(PipeFrame, RefusesBadPipes) {
  PipeSpec spec = pipe1();
  spec.sections[2].to = "N9";
  EXPECT_EQ(build_error(spec), "section 'S3': to names unknown node 'N9'");

  spec = pipe1();
  spec.sections[1].inner_diameter_m = 0.012;
  EXPECT_EQ(build_error(spec), "section 'S2': outer diameter 12 mm must exceed inner diameter 12 mm");

  spec = pipe1();
  spec.sections[1].outer_diameter_m = std::nan("");
  EXPECT_EQ(build_error(spec), "section 'S2': diameters must be positive and finite");

  spec = pipe1();
  spec.sections[5].id = "S1";
  EXPECT_EQ(build_error(spec), "duplicate section id 'S1'");

  spec = pipe1();
  spec.nodes[6].id = "N1";
  EXPECT_EQ(build_error(spec), "duplicate node id 'N1'");

  spec = pipe1();
  spec.sections.push_back({"S7", "N2", "N1", 0.012, 0.010, "copper", {}});
  EXPECT_EQ(build_error(spec), "section 'S7' joins the same nodes as section 'S1'");

  spec = pipe1();
  spec.nodes[6].position = spec.nodes[5].position;
  EXPECT_EQ(build_error(spec), "section 'S6' has zero length (N6 and N7 coincide)");

  spec = pipe1();
  spec.nodes.push_back({"N8", Eigen::Vector3d(1, 1, 1)});
  spec.nodes.push_back({"N9", Eigen::Vector3d(1, 1, 1.1)});
  spec.sections.push_back({"S7", "N8", "N9", 0.012, 0.010, "copper", {}});
  EXPECT_EQ(build_error(spec), "the pipe is not connected: section 'S7' is not joined to section 'S1'");

  spec = pipe1();
  spec.nodes.push_back({"N8", Eigen::Vector3d(1, 1, 1)});
  EXPECT_EQ(build_error(spec), "node 'N8' is not used by any section");

  spec = pipe1();
  spec.materials[0].youngs_modulus_pa = -1;
  EXPECT_EQ(build_error(spec), "material 'copper': density and moduli must be positive and finite");

  spec = pipe1();
  spec.sections[3].material = "steel";
  EXPECT_EQ(build_error(spec), "section 'S4': unknown material 'steel'");

  spec = pipe1();
  spec.sections.clear();
  EXPECT_EQ(build_error(spec), "expected at least one section");
}

TEST(PipeFrame, RefusesOverlappingSections) {
  // A section crossing S1 in the middle without a shared node.
  PipeSpec spec = pipe1();
  spec.nodes.push_back({"N8", Eigen::Vector3d(0.1, -0.1, 0.0)});
  spec.nodes.push_back({"N9", Eigen::Vector3d(0.1, 0.1, 0.005)});
  spec.sections.push_back({"S7", "N8", "N9", 0.012, 0.010, "copper", {}});
  spec.sections.push_back({"S8", "N7", "N8", 0.012, 0.010, "copper", {}});
  EXPECT_EQ(build_error(spec), "section 'S7' overlaps section 'S1' (it passes through it)");

  // A section folding back along S1 from N2.
  spec = pipe1();
  spec.nodes.push_back({"N8", Eigen::Vector3d(0.1, 0.0005, 0)});
  spec.sections.push_back({"S7", "N2", "N8", 0.012, 0.010, "copper", {}});
  EXPECT_EQ(build_error(spec), "section 'S7' overlaps section 'S1' (it runs along it)");

  // Parallel tubes 13 mm apart do not overlap; 11 mm apart they do.
  for (double gap_mm : {13.0, 11.0}) {
    spec = pipe1();
    spec.nodes.push_back({"N8", Eigen::Vector3d(0.05, gap_mm / 1000, 0)});
    spec.nodes.push_back({"N9", Eigen::Vector3d(0.15, gap_mm / 1000, 0)});
    spec.sections.push_back({"S7", "N8", "N9", 0.012, 0.010, "copper", {}});
    spec.sections.push_back({"S8", "N9", "N3", 0.012, 0.010, "copper", {}});
    const std::string error = build_error(spec);
    if (gap_mm > 12) EXPECT_EQ(error, "accepted");
    else EXPECT_EQ(error, "section 'S7' overlaps section 'S1' (it passes through it)");
  }
}

TEST(PipeFrame, ErrorsCarryTheirOrigin) {
  PipeSpec spec = pipe1();
  spec.sections[2].origin.where.file = "order.yaml";
  spec.sections[2].origin.where.line = 20;
  spec.sections[2].origin.where.column = 7;
  spec.sections[2].origin.path = "pipe.sections[2]";
  spec.sections[2].to = "N9";
  try {
    PipeFrame::build(spec);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "order.yaml:20:7: pipe.sections[2]: section 'S3': to names unknown node 'N9'");
  }
}

TEST(GraspPose, FollowsTheDocumentedConvention) {
  const PipeFrame frame = PipeFrame::build(pipe1());
  // S1 runs along +x: φ = 0 approaches along +y, φ = 90° along +z (x × y).
  Eigen::Isometry3d pose = grasp_pose(frame, {0, 0.079, 0.0, false});
  EXPECT_TRUE(pose.translation().isApprox(Eigen::Vector3d(0.079, 0, 0), 1e-15));
  EXPECT_TRUE(pose.linear().col(2).isApprox(Eigen::Vector3d::UnitY(), 1e-15));
  EXPECT_TRUE(pose.linear().col(0).isApprox(Eigen::Vector3d::UnitX(), 1e-15));
  pose = grasp_pose(frame, {0, 0.0, deg_to_rad(90), false});
  EXPECT_TRUE(pose.linear().col(2).isApprox(Eigen::Vector3d::UnitZ(), 1e-15));
  // S2 runs along +y: the reference is +z, and φ = 90° approaches along y × z = +x.
  pose = grasp_pose(frame, {1, 0.0, 0.0, false});
  EXPECT_TRUE(pose.linear().col(2).isApprox(Eigen::Vector3d::UnitZ(), 1e-15));
  pose = grasp_pose(frame, {1, 0.0, deg_to_rad(90), false});
  EXPECT_TRUE(pose.linear().col(2).isApprox(Eigen::Vector3d::UnitX(), 1e-15));
  // S3 runs along +z: reference +y.
  pose = grasp_pose(frame, {2, 0.05, 0.0, false});
  EXPECT_TRUE(pose.linear().col(2).isApprox(Eigen::Vector3d::UnitY(), 1e-15));
  EXPECT_TRUE(pose.translation().isApprox(Eigen::Vector3d(0.2, 0.2, 0.05), 1e-15));
}

TEST(GraspPose, IsARotationAndFlipTurnsAboutTheApproach) {
  const PipeFrame frame = PipeFrame::build(pipe1());
  for (int s = 0; s < 6; ++s) {
    for (double phi_deg = -180; phi_deg < 180; phi_deg += 37) {
      const Eigen::Isometry3d a = grasp_pose(frame, {s, 0.01, deg_to_rad(phi_deg), false});
      const Eigen::Isometry3d b = grasp_pose(frame, {s, 0.01, deg_to_rad(phi_deg), true});
      EXPECT_TRUE((a.linear().transpose() * a.linear()).isIdentity(1e-14));
      EXPECT_NEAR(a.linear().determinant(), 1.0, 1e-14);
      EXPECT_NEAR(a.linear().col(2).dot(frame.section(s).direction), 0.0, 1e-15);
      const Eigen::Matrix3d turn = a.linear().transpose() * b.linear();
      EXPECT_TRUE(turn.isApprox(Eigen::Vector3d(-1, -1, 1).asDiagonal().toDenseMatrix(), 1e-14));
      EXPECT_TRUE(a.translation().isApprox(b.translation(), 1e-15));
    }
  }
}

TEST(GraspGrid, EnumeratesEveryGraspOnce) {
  const PipeFrame frame = PipeFrame::build(pipe1());
  const GraspGrid grid(frame, 1.0, 1.0);
  EXPECT_EQ(grid.phi_count(), 360);
  EXPECT_EQ(grid.len_count(0), 201);  // 0 … 200 mm
  EXPECT_EQ(grid.len_count(4), 401);
  // Sections 200, 200, 150, 200, 400, 100 mm: 1256 positions.
  EXPECT_EQ(grid.size(), 1256u * 360u * 2u);
  for (std::uint64_t i = 0; i < grid.size(); i += 9973) EXPECT_EQ(grid.index_of(grid.at(i)), i);
  EXPECT_EQ(grid.index_of(grid.at(grid.size() - 1)), grid.size() - 1);
  const GridGrasp g{3, 79, 25, 1};  // S4, 79 mm, −155°, 180°
  EXPECT_EQ(grid.label(frame, g), "S4:79:-155:180");
  EXPECT_EQ(grid.at(grid.index_of(g)), g);
  EXPECT_THROW(grid.at(grid.size()), std::out_of_range);

  const GraspGrid coarse(frame, 30.0, 7.0);
  EXPECT_EQ(coarse.phi_count(), 52);  // −180 … 177
  EXPECT_EQ(coarse.len_count(0), 7);  // 0 … 180 mm
  EXPECT_EQ(coarse.len_count(2), 6);  // 150 mm: 0 … 150
}

TEST(GraspGrid, NumbersPositionsLikeTheGridWithoutPhiAndTheta) {
  const PipeFrame frame = PipeFrame::build(pipe1());
  const GraspGrid grid(frame, 1.0, 1.0);
  EXPECT_EQ(grid.position_count(), 1256u);
  for (std::uint64_t i = 0; i < grid.size(); i += 997) {
    EXPECT_EQ(grid.position_index(grid.at(i)), i / (2u * 360u)) << i;
  }
  EXPECT_EQ(grid.position_index(grid.at(grid.size() - 1)), grid.position_count() - 1);
  EXPECT_EQ(grid.position_index({1, 0, 0, 0}), 201u);
  EXPECT_EQ(grid.position_index({1, 0, 0, 0}), grid.position_index({1, 0, 359, 1}));
  EXPECT_THROW((void)grid.position_index({6, 0, 0, 0}), std::out_of_range);
}

TEST(GraspGrid, PositionsFromIndexAndFromLen) {
  const PipeFrame frame = PipeFrame::build(pipe1());
  const GraspGrid grid(frame, 0.7, 5.0);
  for (std::uint64_t p = 0; p < grid.position_count(); ++p) {
    const GridGrasp position = grid.position_at(p);
    EXPECT_EQ(grid.position_index(position), p);
    EXPECT_EQ(position.phi_index, 0);
    EXPECT_EQ(position.theta_index, 0);
    const Grasp grasp = grid.grasp(position);
    EXPECT_EQ(grid.position_of(grasp.section, grasp.len_m), position) << p;
    // A len off the grid by one bit, or past the section's end, is no position.
    EXPECT_FALSE(grid.position_of(grasp.section, std::nextafter(grasp.len_m, 1.0))) << p;
  }
  EXPECT_THROW((void)grid.position_at(grid.position_count()), std::out_of_range);
  EXPECT_FALSE(grid.position_of(0, 0.5));
  EXPECT_FALSE(grid.position_of(6, 0.0));
}

}  // namespace
}  // namespace pipegrasp::frame
