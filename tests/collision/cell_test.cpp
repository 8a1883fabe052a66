#include "collision_fixture.hpp"

namespace pipegrasp::collision::test {
namespace {

std::string load_error(const TempDir& dir, const std::string& text) {
  try {
    Cell::load(dir.write("cell.yaml", text), dir.path());
  } catch (const InputError& e) {
    return e.what();
  }
  return "accepted";
}

const char* kCubeStl = R"(solid cube
facet normal 0 0 -1
 outer loop
  vertex 0 0 0
  vertex 100 100 0
  vertex 100 0 0
 endloop
endfacet
facet normal 0 0 -1
 outer loop
  vertex 0 0 0
  vertex 0 100 0
  vertex 100 100 0
 endloop
endfacet
facet normal 0 0 1
 outer loop
  vertex 0 0 100
  vertex 100 0 100
  vertex 100 100 100
 endloop
endfacet
facet normal 0 0 1
 outer loop
  vertex 0 0 100
  vertex 100 100 100
  vertex 0 100 100
 endloop
endfacet
facet normal 0 -1 0
 outer loop
  vertex 0 0 0
  vertex 100 0 0
  vertex 100 0 100
 endloop
endfacet
facet normal 0 -1 0
 outer loop
  vertex 0 0 0
  vertex 100 0 100
  vertex 0 0 100
 endloop
endfacet
facet normal 0 1 0
 outer loop
  vertex 0 100 0
  vertex 100 100 100
  vertex 100 100 0
 endloop
endfacet
facet normal 0 1 0
 outer loop
  vertex 0 100 0
  vertex 0 100 100
  vertex 100 100 100
 endloop
endfacet
facet normal -1 0 0
 outer loop
  vertex 0 0 0
  vertex 0 0 100
  vertex 0 100 100
 endloop
endfacet
facet normal -1 0 0
 outer loop
  vertex 0 0 0
  vertex 0 100 100
  vertex 0 100 0
 endloop
endfacet
facet normal 1 0 0
 outer loop
  vertex 100 0 0
  vertex 100 100 0
  vertex 100 100 100
 endloop
endfacet
facet normal 1 0 0
 outer loop
  vertex 100 0 0
  vertex 100 100 100
  vertex 100 0 100
 endloop
endfacet
endsolid cube
)";

TEST(Cell, LoadsTheFiabCell) {
  const Cell cell = Cell::load(source_jobs() / "cells" / "fiab.yaml", source_jobs());
  EXPECT_EQ(cell.id(), "fiab");
  EXPECT_GE(cell.obstacles().size(), 15u);
  ASSERT_EQ(cell.fixture().size(), 2u);
  EXPECT_EQ(cell.obstacles()[static_cast<std::size_t>(cell.fixture()[0])].name, "fixture_support_a");
  EXPECT_TRUE(cell.robot_mount().translation().isApprox(Eigen::Vector3d(2.0, 0, 2.25)));
  // The container's clear inside: 5.90 x 2.35 x 2.39 m between the inner faces of the shell.
  const auto& floor = cell.obstacles()[static_cast<std::size_t>(cell.obstacle_index("floor"))];
  const auto& ceiling = cell.obstacles()[static_cast<std::size_t>(cell.obstacle_index("ceiling"))];
  EXPECT_NEAR((ceiling.world_pose.translation().z() - ceiling.box_size.z() / 2) -
                  (floor.world_pose.translation().z() + floor.box_size.z() / 2), 2.39, 1e-12);
}

TEST(Cell, LoadsAMeshObstacleFromStl) {
  TempDir dir;
  std::filesystem::create_directories(dir.path() / "meshes");
  dir.write("meshes/cube.stl", kCubeStl);
  // A 100 mm cube centred on the TCP of `inside`; `outside` swings the arm to the other side.
  const kinematics::Joints inside{1.5707963267948966, 0, 0, 0, -1.5707963267948966, 0};
  kinematics::Joints outside = inside;
  outside[0] = -inside[0];
  const Cell probe = Cell::load(dir.write("probe.yaml", cell_with("")), dir.path());
  const Eigen::Vector3d corner = abb_robot(probe).tcp_pose(inside).translation() * 1000 - Eigen::Vector3d::Constant(50);
  std::ostringstream line;
  line.precision(17);
  line << "  - {name: mesh_cube, mesh: {file: meshes/cube.stl}, pose: {position_mm: [" << corner.x()
       << ", " << corner.y() << ", " << corner.z() << "], rpy_deg: [0, 0, 0]}}\n";
  const Cell cell = Cell::load(dir.write("cell.yaml", cell_with(line.str())), dir.path());
  const auto& cube = cell.obstacles()[1];
  EXPECT_EQ(cube.shape, Obstacle::Shape::mesh);
  EXPECT_EQ(cube.triangle_count, 12u);
  const kinematics::Robot robot = abb_robot(cell);
  const CollisionModel model(robot, cell, pipe_through({{0, 0, 0}, {100, 0, 0}}), {});
  CollisionWorkspace workspace(model);
  workspace.detach_pipe();
  Contact contact;
  EXPECT_FALSE(workspace.configuration_free(inside, Phase::carrying, &contact));
  EXPECT_NE(model.describe(contact).find(" vs mesh_cube"), std::string::npos) << model.describe(contact);
  EXPECT_TRUE(workspace.configuration_free(outside, Phase::carrying, &contact))
      << model.describe(contact);
}

TEST(Cell, BadFilesAreClearErrors) {
  TempDir dir;
  const auto pose = std::string("pose: {position_mm: [0, 0, 0], rpy_deg: [0, 0, 0]}");
  EXPECT_NE(load_error(dir, cell_with("  - {name: c, cone: {radius_mm: 5}, " + pose + "}\n"))
                .find("obstacles[1].cone: unknown field 'cone'"), std::string::npos);
  EXPECT_NE(load_error(dir, cell_with("  - {name: c, box: {size_mm: [10, -1, 10]}, " + pose + "}\n"))
                .find("obstacles[1].box.size_mm[1]: expected a value > 0, got -1"), std::string::npos);
  EXPECT_NE(load_error(dir, cell_with("  - {name: c, " + pose + "}\n"))
                .find("obstacles[1]: expected box, cylinder, sphere or mesh"), std::string::npos);
  EXPECT_NE(load_error(dir, cell_with("  - {name: c, mesh: {file: none.stl}, " + pose + "}\n"))
                .find("obstacles[1].mesh.file: file not found: 'none.stl'"), std::string::npos);
  // A mesh of points and a line only: readable, but nothing with volume in it.
  dir.write("lines.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2\n");
  EXPECT_NE(load_error(dir, cell_with("  - {name: c, mesh: {file: lines.obj}, " + pose + "}\n"))
                .find("obstacles[1].mesh.file: mesh has no triangles: 'lines.obj'"), std::string::npos);
  // No faces at all: assimp refuses the file itself.
  dir.write("empty.stl", "solid flat\nendsolid flat\n");
  EXPECT_NE(load_error(dir, cell_with("  - {name: c, mesh: {file: empty.stl}, " + pose + "}\n"))
                .find("obstacles[1].mesh.file: cannot read mesh"), std::string::npos);
  EXPECT_NE(load_error(dir, cell_with("  - {name: rest, sphere: {radius_mm: 1}, " + pose + "}\n"))
                .find("obstacles[1].name: duplicate obstacle name 'rest'"), std::string::npos);
  std::string bad_fixture = cell_with("");
  bad_fixture.replace(bad_fixture.find("fixture: [rest]"), 15, "fixture: [table]");
  EXPECT_NE(load_error(dir, bad_fixture).find("fixture[0]: the fixture names no obstacle called 'table'"),
            std::string::npos);
}

}  // namespace
}  // namespace pipegrasp::collision::test
