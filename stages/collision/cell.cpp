#include "collision/cell.hpp"

#include <set>

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/Importer.hpp>
#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBBRSS.h>

#include "core/document.hpp"
#include "core/pose.hpp"
#include "core/safe_path.hpp"

namespace pipegrasp::collision {
namespace {

std::shared_ptr<const fcl::CollisionGeometry<double>> load_mesh(const Field& mesh,
                                                               const std::filesystem::path& file,
                                                               double scale,
                                                               std::size_t& triangle_count) {
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(
      file.string(), aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                         aiProcess_SortByPType | aiProcess_PreTransformVertices);
  if (!scene) mesh["file"].fail(std::string("cannot read mesh: ") + importer.GetErrorString());
  auto model = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  std::vector<fcl::Vector3d> vertices;
  std::vector<fcl::Triangle> triangles;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* part = scene->mMeshes[m];
    const auto base = vertices.size();
    for (unsigned v = 0; v < part->mNumVertices; ++v) {
      const aiVector3D& p = part->mVertices[v];
      vertices.emplace_back(p.x * scale, p.y * scale, p.z * scale);
    }
    for (unsigned f = 0; f < part->mNumFaces; ++f) {
      const aiFace& face = part->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines carry no volume
      triangles.emplace_back(base + face.mIndices[0], base + face.mIndices[1],
                             base + face.mIndices[2]);
    }
  }
  if (triangles.empty()) mesh["file"].fail("mesh has no triangles: '" + mesh["file"].as_string() + "'");
  triangle_count = triangles.size();
  model->beginModel(static_cast<int>(triangles.size()), static_cast<int>(vertices.size()));
  model->addSubModel(vertices, triangles);
  model->endModel();
  model->computeLocalAABB();
  return model;
}

// The primitive shape of an obstacle or carriage entry `o` (box, cylinder or sphere).
bool read_primitive(const Field& o, Obstacle& obstacle) {
  if (o.has("box")) {
    obstacle.shape = Obstacle::Shape::box;
    obstacle.box_size = read_point_mm(o["box"]["size_mm"]);
    obstacle.geometry = std::make_shared<fcl::Boxd>(obstacle.box_size);
  } else if (o.has("cylinder")) {
    obstacle.shape = Obstacle::Shape::cylinder;
    obstacle.radius = o["cylinder"]["radius_mm"].as_double() / 1000.0;
    obstacle.length = o["cylinder"]["length_mm"].as_double() / 1000.0;
    obstacle.geometry = std::make_shared<fcl::Cylinderd>(obstacle.radius, obstacle.length);
  } else if (o.has("sphere")) {
    obstacle.shape = Obstacle::Shape::sphere;
    obstacle.radius = o["sphere"]["radius_mm"].as_double() / 1000.0;
    obstacle.geometry = std::make_shared<fcl::Sphered>(obstacle.radius);
  } else {
    return false;
  }
  return true;
}

Rail read_rail(const Field& r, const Eigen::Isometry3d& robot_mount, std::set<std::string>& names) {
  Rail rail;
  rail.location = r.location();
  rail.name = r["name"].as_string();
  const Eigen::Vector3d direction(r["direction"][0].as_double(), r["direction"][1].as_double(),
                                  r["direction"][2].as_double());
  if (!(direction.norm() > 1e-9)) r["direction"].fail("expected a direction, not the zero vector");
  rail.direction = direction.normalized();
  rail.lower_m = r["travel_mm"][0].as_double() / 1000.0;
  rail.upper_m = r["travel_mm"][1].as_double() / 1000.0;
  if (!(rail.lower_m < rail.upper_m)) r["travel_mm"].fail("expected [lowest, highest] with lowest < highest");
  if (!(rail.lower_m <= 0 && rail.upper_m >= 0)) {
    r["travel_mm"].fail("expected a travel that contains 0, where robot_mount stands");
  }
  rail.max_speed_m_s = r["max_speed_mm_s"].as_double() / 1000.0;
  rail.max_acceleration_m_s2 = r["max_acceleration_mm_s2"].as_double() / 1000.0;
  const Field carriage = r["carriage"];
  for (std::size_t i = 0; i < carriage.size(); ++i) {
    const Field c = carriage[i];
    Obstacle shape;
    shape.name = c["name"].as_string();
    if (!names.insert(shape.name).second) c["name"].fail("duplicate name '" + shape.name + "' (obstacles and carriage shapes share names)");
    shape.world_pose = robot_mount * read_pose(c["pose"]);
    read_primitive(c, shape);
    rail.carriage.push_back(std::move(shape));
  }
  return rail;
}

}  // namespace

Eigen::Isometry3d Rail::offset(double position_m) const {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = direction * position_m;
  return t;
}

Cell Cell::with_carriage_locked_at(double position_m) const {
  Cell cell = *this;
  const Eigen::Isometry3d offset = rail_->offset(position_m);
  if (position_m != 0) cell.robot_mount_ = offset * robot_mount_;
  for (Obstacle shape : rail_->carriage) {
    shape.world_pose = offset * shape.world_pose;
    cell.obstacles_.push_back(std::move(shape));
  }
  return cell;
}

Cell Cell::load(const std::filesystem::path& file, const std::filesystem::path& allowed_root) {
  const Document doc = Document::load(file, "cell");
  const Field root = root_field(doc);
  Cell cell;
  cell.id_ = root["id"].as_string();
  cell.file_ = file;
  cell.robot_mount_ = read_pose(root["robot_mount"]);
  cell.robot_mount_location_ = root["robot_mount"].location();
  const Field obstacles = root["obstacles"];
  std::set<std::string> names;
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    const Field o = obstacles[i];
    Obstacle obstacle;
    obstacle.name = o["name"].as_string();
    if (!names.insert(obstacle.name).second) {
      o["name"].fail("duplicate obstacle name '" + obstacle.name + "'");
    }
    obstacle.world_pose = read_pose(o["pose"]);
    if (!read_primitive(o, obstacle)) {
      const Field mesh = o["mesh"];
      obstacle.shape = Obstacle::Shape::mesh;
      obstacle.mesh_file = resolve_reference(mesh["file"], allowed_root);
      obstacle.geometry = load_mesh(mesh, obstacle.mesh_file, mesh["scale"].as_double(),
                                    obstacle.triangle_count);
    }
    cell.obstacles_.push_back(std::move(obstacle));
  }
  if (root.has("rail")) cell.rail_ = read_rail(root["rail"], cell.robot_mount_, names);
  const Field fixture = root["fixture"];
  for (std::size_t i = 0; i < fixture.size(); ++i) {
    const int index = cell.obstacle_index(fixture[i].as_string());
    if (index < 0) fixture[i].fail("the fixture names no obstacle called '" + fixture[i].as_string() + "'");
    cell.fixture_.push_back(index);
  }
  const Field allowed = root["allowed_collisions"];
  for (std::size_t i = 0; i < allowed.size(); ++i) {
    cell.allowed_pairs_.emplace_back(allowed[i][0].as_string(), allowed[i][1].as_string());
    cell.allowed_pair_origins_.push_back({frame::Origin{allowed[i][0].location(), allowed[i][0].path()},
                                          frame::Origin{allowed[i][1].location(), allowed[i][1].path()}});
  }
  return cell;
}

int Cell::obstacle_index(const std::string& name) const {
  for (std::size_t i = 0; i < obstacles_.size(); ++i) {
    if (obstacles_[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

}  // namespace pipegrasp::collision
