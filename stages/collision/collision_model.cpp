#include "collision/collision_model.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <sstream>

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/utility.h>
#include <fcl/math/bv/OBB.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include "collision/closed_form.hpp"
#include "core/input_error.hpp"

namespace pipegrasp::collision {

using Geometry = std::shared_ptr<const fcl::CollisionGeometry<double>>;
constexpr std::size_t kMaxJoints = kinematics::Joints::kCapacity;
// The gripper and the carried pipe ride on the arm's last joint, the flange's.
constexpr int kFlangeJoint = static_cast<int>(kinematics::kArmJoints) - 1;

struct BodyShape {
  Eigen::Isometry3d local = Eigen::Isometry3d::Identity();  ///< in the owner's frame
  Geometry exact;
  Geometry inflated;
  bool inflation_exact = false;  ///< the inflated twin is exactly the d-neighbourhood
};

struct CollisionModel::Impl {
  kinematics::Robot robot;
  std::size_t joint_count = 0;  ///< robot.joint_count()
  /// The arm's joints, whose axes the sweep's lever arms are about (joint_count without a rail).
  std::size_t revolute_count = 0;
  bool on_rail = false;  ///< joint kArmJoints is the carriage, which translates every body
  Cell cell;
  CollisionSettings settings;
  std::vector<Body> bodies;
  std::vector<BodyShape> shapes;
  std::vector<std::uint8_t> obstacle_allowed;  ///< bodies × obstacles
  std::vector<std::uint8_t> fixture;           ///< per obstacle
  std::vector<std::pair<int, int>> body_pairs;  ///< checked moving–moving pairs
  /// Per body pair: both bodies ride on the same joint, so their relative pose, and the
  /// pair's answer, are the same in every configuration (the carried pipe against the gripper).
  std::vector<std::uint8_t> rigid_pair;
  /// Body–obstacle pairs the cell does not allow, bodies × obstacles in check order; body b's
  /// are obstacle_pairs[obstacle_pairs_begin[b] .. obstacle_pairs_begin[b + 1]).
  std::vector<std::pair<int, int>> obstacle_pairs;
  std::vector<std::size_t> obstacle_pairs_begin;
  /// Per pair, obstacle pairs first: the body whose motion the sweep bounds and the first joint
  /// that moves it relative to the other side (0 against obstacles; relative to a body on the
  /// link of joint i, i + 1).
  std::vector<int> pair_moving, pair_from;
  /// lever_m[b][j]: a bound on the distance of any point of body b's inflated twin from the
  /// axis of joint j, over all configurations (0 for joints after the body's own). Pipe
  /// bodies get theirs per grasp (CollisionWorkspace::attach_pipe).
  std::vector<std::array<double, kMaxJoints>> lever_m;
  /// Each joint's axis (a point on it and its direction) at the zero configuration, world.
  std::array<Eigen::Vector3d, kMaxJoints> axis_point{}, axis_direction{};
  /// The same axis in the frame of the link it turns (axis_link), whose origin lies on it.
  std::array<int, kMaxJoints> axis_link{};
  std::array<Eigen::Vector3d, kMaxJoints> axis_local{};
  Eigen::Isometry3d flange_T_world_at_zero = Eigen::Isometry3d::Identity();

  /// lever_m of a sphere (centre at the zero configuration, world; radius) carried by joint
  /// `joint`; see the constructor.
  std::array<double, kMaxJoints> levers(int joint, const Eigen::Vector3d& centre, double radius) const {
    auto from_axis = [&](int j, const Eigen::Vector3d& p) {
      const Eigen::Vector3d r = p - axis_point[static_cast<std::size_t>(j)];
      return (r - r.dot(axis_direction[static_cast<std::size_t>(j)]) * axis_direction[static_cast<std::size_t>(j)]).norm();
    };
    std::array<double, kMaxJoints> lever{};
    const auto own = static_cast<std::size_t>(joint);
    lever[own] = from_axis(joint, centre) + radius;
    double along_chain = (centre - axis_point[own]).norm() + radius;  // |p − o_{j+1}| bound
    for (int j = joint - 1; j >= 0; --j) {
      const auto uj = static_cast<std::size_t>(j);
      lever[uj] = from_axis(j, axis_point[uj + 1]) + along_chain;
      along_chain += (axis_point[uj + 1] - axis_point[uj]).norm();
    }
    return lever;
  }
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> obstacle_objects;
  std::vector<fcl::AABBd> obstacle_boxes;  ///< tight world AABB per obstacle
  /// Oriented boxes of the primitive obstacles (has_obstacle_obb 0 for meshes): a pair whose
  /// oriented boxes are apart passes without FCL's narrow phase, which costs about as much
  /// as the rest of a configuration's check together (libccd's MPR for most shape pairs).
  std::vector<fcl::OBBd> obstacle_obbs;
  std::vector<std::uint8_t> has_obstacle_obb;
  // A cell of a few dozen obstacles is scanned flat: FCL's tree costs more than it saves there
  // (measured: 20.4 µs against 12.9 µs per configuration in the FIAB cell). Larger cells, such
  // as meshes split into many obstacles, go through the tree.
  static constexpr std::size_t kTreeFromObstacles = 64;
  fcl::DynamicAABBTreeCollisionManagerd environment;
  bool use_tree = false;

  Impl(const kinematics::Robot& r, const Cell& c, const CollisionSettings& s)
      : robot(r),
        joint_count(r.joint_count()),
        revolute_count(std::min(r.joint_count(), kinematics::kArmJoints)),
        on_rail(r.rail().has_value()),
        cell(c),
        settings(s) {}
  bool obstacle_pair_allowed(int body, int obstacle) const {
    return obstacle_allowed[static_cast<std::size_t>(body) * cell.obstacles().size() +
                            static_cast<std::size_t>(obstacle)] != 0;
  }
};

namespace {

void* index_tag(int index) { return reinterpret_cast<void*>(static_cast<std::intptr_t>(index)); }
int tag_index(const fcl::CollisionObjectd* object) {
  return static_cast<int>(reinterpret_cast<std::intptr_t>(object->getUserData()));
}

// FCL's CollisionObject::computeAABB() bounds a rotated shape by the cube around its bounding
// sphere: a 5.9 m cable duct then spans the whole container and every pair near anything goes
// to the narrow phase (measured: 38 narrow-phase calls per configuration in the FIAB cell).
// These are the exact boxes of the primitives (closed_form.hpp), and for meshes the box of the
// transformed vertices.
// Fills `box` in place: the segment sweep rebuilds the boxes of every placed state.
void tight_aabb(const fcl::CollisionGeometryd& geometry, const Eigen::Isometry3d& pose, fcl::AABBd& box) {
  if (primitive_box(geometry, pose, box)) return;
  const fcl::Transform3d tf(pose.matrix());
  if (geometry.getObjectType() == fcl::OT_BVH) {
    const auto& mesh = static_cast<const fcl::BVHModel<fcl::OBBRSSd>&>(geometry);
    if (mesh.num_vertices > 0) {
      box = fcl::AABBd(tf * mesh.vertices[0]);
      for (int v = 1; v < mesh.num_vertices; ++v) box += tf * mesh.vertices[v];
      return;
    }
  }
  // Any other geometry: the cube around its bounding sphere, as FCL does.
  const Eigen::Vector3d center = tf * geometry.aabb_center;
  const Eigen::Vector3d half = Eigen::Vector3d::Constant(geometry.aabb_radius);
  box = fcl::AABBd(center - half, center + half);
}

// The oriented box of a primitive shape; false for meshes, which keep only their AABB.
bool oriented_box(const fcl::CollisionGeometryd& geometry, const Eigen::Isometry3d& pose, fcl::OBBd& box) {
  const fcl::Transform3d tf(pose.matrix());
  switch (geometry.getNodeType()) {
    case fcl::GEOM_BOX: fcl::computeBV(static_cast<const fcl::Boxd&>(geometry), tf, box); return true;
    case fcl::GEOM_CAPSULE: fcl::computeBV(static_cast<const fcl::Capsuled&>(geometry), tf, box); return true;
    case fcl::GEOM_CYLINDER: fcl::computeBV(static_cast<const fcl::Cylinderd&>(geometry), tf, box); return true;
    case fcl::GEOM_SPHERE: fcl::computeBV(static_cast<const fcl::Sphered&>(geometry), tf, box); return true;
    default: return false;
  }
}

// Box tests inline: these run hundreds of times per configuration, and FCL's are out of line.
bool boxes_overlap(const fcl::AABBd& a, const fcl::AABBd& b) {
  return a.min_.x() <= b.max_.x() && b.min_.x() <= a.max_.x() && a.min_.y() <= b.max_.y() &&
         b.min_.y() <= a.max_.y() && a.min_.z() <= b.max_.z() && b.min_.z() <= a.max_.z();
}
// Squared distance between two boxes (0 when they overlap).
inline double box_gap_squared(const fcl::AABBd& a, const fcl::AABBd& b) {
  double sum = 0;
  for (int i = 0; i < 3; ++i) {
    const double separation = std::max(a.min_[i] - b.max_[i], b.min_[i] - a.max_[i]);
    if (separation > 0) sum += separation * separation;
  }
  return sum;
}
// Distance between two boxes (0 when they overlap): a lower bound on their contents' distance.
inline double box_gap(const fcl::AABBd& a, const fcl::AABBd& b) { return std::sqrt(box_gap_squared(a, b)); }
// Whether the boxes lie more than d apart along one of the axes (so their gap exceeds d).
inline bool apart_on_an_axis(const fcl::AABBd& a, const fcl::AABBd& b, double d) {
  for (int i = 0; i < 3; ++i) {
    if (a.min_[i] - b.max_[i] > d || b.min_[i] - a.max_[i] > d) return true;
  }
  return false;
}

BodyShape shape_of(const kinematics::CollisionPrimitive& p, double d) {
  BodyShape shape;
  shape.local = p.pose;
  switch (p.shape) {
    case kinematics::CollisionPrimitive::Shape::box:
      shape.exact = std::make_shared<fcl::Boxd>(p.box_size);
      shape.inflated = std::make_shared<fcl::Boxd>(p.box_size + Eigen::Vector3d::Constant(2 * d));
      shape.inflation_exact = d == 0;
      break;
    case kinematics::CollisionPrimitive::Shape::cylinder:
      shape.exact = std::make_shared<fcl::Cylinderd>(p.radius, p.length);
      shape.inflated = std::make_shared<fcl::Cylinderd>(p.radius + d, p.length + 2 * d);
      shape.inflation_exact = d == 0;
      break;
    case kinematics::CollisionPrimitive::Shape::sphere:
      shape.exact = std::make_shared<fcl::Sphered>(p.radius);
      shape.inflated = std::make_shared<fcl::Sphered>(p.radius + d);
      shape.inflation_exact = true;
      break;
  }
  return shape;
}

}  // namespace

CollisionModel::CollisionModel(const kinematics::Robot& robot, const Cell& cell,
                               const frame::PipeFrame& pipe, const CollisionSettings& settings) {
  auto impl = std::make_shared<Impl>(robot, cell, settings);
  const double d = settings.safety_distance_m;

  const auto& links = robot.links();
  for (std::size_t l = 0; l < links.size(); ++l) {
    for (const auto& primitive : links[l].collision) {
      impl->bodies.push_back({links[l].name, links[l].name, BodyKind::link, static_cast<int>(l),
                              links[l].joint, -1, false});
      impl->shapes.push_back(shape_of(primitive, d));
    }
  }
  if (robot.rail() && cell.rail()) {
    // The carriage rides with the base link: its shapes in the base frame at position 0.
    const Eigen::Isometry3d base_T_world = robot.world_T_base().inverse(Eigen::Isometry);
    for (const Obstacle& part : cell.rail()->carriage) {
      kinematics::CollisionPrimitive primitive;
      primitive.name = part.name;
      primitive.shape = part.shape == Obstacle::Shape::box        ? kinematics::CollisionPrimitive::Shape::box
                        : part.shape == Obstacle::Shape::cylinder ? kinematics::CollisionPrimitive::Shape::cylinder
                                                                  : kinematics::CollisionPrimitive::Shape::sphere;
      primitive.box_size = part.box_size;
      primitive.radius = part.radius;
      primitive.length = part.length;
      primitive.pose = base_T_world * part.world_pose;
      impl->bodies.push_back({part.name, part.name, BodyKind::link, 0, links.front().joint, -1, false});
      impl->shapes.push_back(shape_of(primitive, d));
    }
  }
  for (const auto& primitive : robot.gripper_collision()) {
    impl->bodies.push_back({primitive.name, primitive.name, BodyKind::gripper,
                            static_cast<int>(links.size()) - 1, kFlangeJoint, -1,
                            primitive.name.rfind("finger", 0) == 0});
    impl->shapes.push_back(shape_of(primitive, d));
  }
  for (std::size_t s = 0; s < pipe.sections().size(); ++s) {
    const frame::Section& section = pipe.sections()[s];
    const double radius = section.outer_diameter_m / 2;
    BodyShape shape;
    shape.local.translation() = pipe.point_on(static_cast<int>(s), section.length_m / 2);
    shape.local.linear() =
        Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), section.direction).toRotationMatrix();
    shape.exact = std::make_shared<fcl::Capsuled>(radius, section.length_m);
    shape.inflated = std::make_shared<fcl::Capsuled>(radius + d, section.length_m);
    shape.inflation_exact = true;
    impl->bodies.push_back({"pipe:" + section.id, "pipe", BodyKind::pipe, -1, kFlangeJoint,
                            static_cast<int>(s), false});
    impl->shapes.push_back(std::move(shape));
  }

  // Allowed pairs by name.
  const auto& obstacles = cell.obstacles();
  auto names_body = [&](const std::string& name) {
    return std::any_of(impl->bodies.begin(), impl->bodies.end(),
                       [&](const Body& b) { return b.acm_name == name; }) ||
           std::any_of(links.begin(), links.end(), [&](const auto& l) { return l.name == name; });
  };
  for (std::size_t p = 0; p < cell.allowed_pairs().size(); ++p) {
    const auto& [a, b] = cell.allowed_pairs()[p];
    for (std::size_t k = 0; k < 2; ++k) {
      const std::string& name = k == 0 ? a : b;
      const bool carriage_part =
          cell.rail() && std::any_of(cell.rail()->carriage.begin(), cell.rail()->carriage.end(),
                                     [&](const Obstacle& part) { return part.name == name; });
      if (cell.obstacle_index(name) < 0 && !names_body(name) && !carriage_part && name != "pipe") {
        const frame::Origin& origin = cell.allowed_pair_origins()[p][k];
        throw InputError(origin.where, origin.path,
                         "'" + name + "' is neither an obstacle, a link of robot '" +
                             robot.name() + "', a gripper part nor 'pipe'");
      }
    }
  }
  auto allowed_by_cell = [&](const std::string& a, const std::string& b) {
    return std::any_of(cell.allowed_pairs().begin(), cell.allowed_pairs().end(), [&](const auto& p) {
      return (p.first == a && p.second == b) || (p.first == b && p.second == a);
    });
  };

  impl->obstacle_allowed.assign(impl->bodies.size() * obstacles.size(), 0);
  for (std::size_t b = 0; b < impl->bodies.size(); ++b) {
    for (std::size_t o = 0; o < obstacles.size(); ++o) {
      impl->obstacle_allowed[b * obstacles.size() + o] =
          allowed_by_cell(impl->bodies[b].acm_name, obstacles[o].name) ? 1 : 0;
    }
  }
  // A robot file's list is the whole rule; without one, the rule robot files had before.
  const auto& disabled = robot.self_collision_disabled();
  auto self_pair_disabled = [&](const Body& x, const Body& y) {
    if (!disabled) {
      if (std::abs(x.joint - y.joint) <= 1) return true;
      // The links behind joints 4–6 meet at the spherical wrist: its joint limits keep them
      // apart by design, and their primitives only approximate the real castings there.
      return x.kind == BodyKind::link && y.kind == BodyKind::link && x.joint >= kFlangeJoint - 2 &&
             y.joint >= kFlangeJoint - 2;
    }
    const auto names = [](const Body& body, const std::string& name) {
      return body.acm_name == name || (name == "gripper" && body.kind == BodyKind::gripper);
    };
    return std::any_of(disabled->begin(), disabled->end(), [&](const kinematics::Robot::DisabledPair& p) {
      return (names(x, p.first) && names(y, p.second)) || (names(x, p.second) && names(y, p.first));
    });
  };
  impl->fixture.assign(obstacles.size(), 0);
  for (int f : cell.fixture()) impl->fixture[static_cast<std::size_t>(f)] = 1;

  for (std::size_t a = 0; a < impl->bodies.size(); ++a) {
    for (std::size_t b = a + 1; b < impl->bodies.size(); ++b) {
      const Body& x = impl->bodies[a];
      const Body& y = impl->bodies[b];
      if (x.kind == BodyKind::pipe && y.kind == BodyKind::pipe) continue;  // one rigid part
      const bool robot_pair = x.kind != BodyKind::pipe && y.kind != BodyKind::pipe;
      if (robot_pair && (x.link == y.link || self_pair_disabled(x, y))) continue;
      if (allowed_by_cell(x.acm_name, y.acm_name)) continue;
      impl->body_pairs.emplace_back(static_cast<int>(a), static_cast<int>(b));
      impl->rigid_pair.push_back(x.joint == y.joint ? 1 : 0);
    }
  }

  for (std::size_t o = 0; o < obstacles.size(); ++o) {
    auto object = std::make_unique<fcl::CollisionObjectd>(
        std::const_pointer_cast<fcl::CollisionGeometry<double>>(obstacles[o].geometry),
        obstacles[o].world_pose);
    object->setUserData(index_tag(static_cast<int>(o)));
    object->computeAABB();
    tight_aabb(*obstacles[o].geometry, obstacles[o].world_pose, impl->obstacle_boxes.emplace_back());
    fcl::OBBd obb;
    impl->has_obstacle_obb.push_back(oriented_box(*obstacles[o].geometry, obstacles[o].world_pose, obb) ? 1 : 0);
    impl->obstacle_obbs.push_back(obb);
    impl->environment.registerObject(object.get());
    impl->obstacle_objects.push_back(std::move(object));
  }
  impl->environment.setup();
  impl->use_tree = obstacles.size() >= Impl::kTreeFromObstacles;

  for (std::size_t b = 0; b < impl->bodies.size(); ++b) {
    impl->obstacle_pairs_begin.push_back(impl->obstacle_pairs.size());
    for (std::size_t o = 0; o < obstacles.size(); ++o) {
      if (!impl->obstacle_pair_allowed(static_cast<int>(b), static_cast<int>(o))) {
        impl->obstacle_pairs.emplace_back(static_cast<int>(b), static_cast<int>(o));
      }
    }
  }
  impl->obstacle_pairs_begin.push_back(impl->obstacle_pairs.size());
  for (const auto& [body, obstacle] : impl->obstacle_pairs) {
    impl->pair_moving.push_back(body);
    impl->pair_from.push_back(0);
  }
  for (const auto& [a, b] : impl->body_pairs) {
    const int joint_a = impl->bodies[static_cast<std::size_t>(a)].joint;
    const int joint_b = impl->bodies[static_cast<std::size_t>(b)].joint;
    impl->pair_moving.push_back(joint_a <= joint_b ? b : a);
    impl->pair_from.push_back(std::min(joint_a, joint_b) + 1);
  }
  // Lever arms, measured at the zero configuration. Joint j's axis is fixed in the links on
  // both sides of it and passes through the origin o_j of its child link's frame. So the
  // distance of o_{j+1} from axis j, of o_{m+1} from o_m, and of a point of a link from the
  // origin and the axis of the joint that carries it rigidly are the same in every
  // configuration; a point's distance from axis j is at most the sum of those along the chain.
  {
    std::vector<Eigen::Isometry3d> poses(links.size());
    robot.link_poses(robot.zero_configuration(), poses);
    kinematics::Jacobian jacobian;
    robot.jacobian(robot.zero_configuration(), jacobian);
    std::array<bool, kMaxJoints> seen{};
    for (std::size_t l = 0; l < links.size(); ++l) {
      const int j = links[l].joint;
      if (j >= 0 && !seen[static_cast<std::size_t>(j)]) {
        seen[static_cast<std::size_t>(j)] = true;
        impl->axis_point[static_cast<std::size_t>(j)] = poses[l].translation();
        impl->axis_direction[static_cast<std::size_t>(j)] = jacobian.block<3, 1>(3, j).normalized();
        impl->axis_link[static_cast<std::size_t>(j)] = static_cast<int>(l);
        impl->axis_local[static_cast<std::size_t>(j)] =
            poses[l].linear().transpose() * impl->axis_direction[static_cast<std::size_t>(j)];
      }
    }
    impl->flange_T_world_at_zero = poses.back().inverse();
    impl->lever_m.assign(impl->bodies.size(), {});
    for (std::size_t b = 0; b < impl->bodies.size(); ++b) {
      const Body& body = impl->bodies[b];
      if (body.kind == BodyKind::pipe || body.joint < 0) continue;
      const BodyShape& shape = impl->shapes[b];
      const Eigen::Vector3d centre = poses[static_cast<std::size_t>(body.link)] * shape.local * shape.inflated->aabb_center;
      impl->lever_m[b] = impl->levers(body.joint, centre, shape.inflated->aabb_radius);
    }
    // The carriage moves every point of every body by exactly its own travel.
    if (impl->on_rail) {
      for (auto& lever : impl->lever_m) lever[kinematics::kArmJoints] = 1.0;
    }
  }
  impl_ = std::move(impl);
}

const std::vector<CollisionModel::Body>& CollisionModel::bodies() const noexcept { return impl_->bodies; }
const Cell& CollisionModel::cell() const noexcept { return impl_->cell; }
const kinematics::Robot& CollisionModel::robot() const noexcept { return impl_->robot; }
const CollisionSettings& CollisionModel::settings() const noexcept { return impl_->settings; }

std::size_t CollisionModel::checked_pair_count() const {
  std::size_t allowed = 0;
  for (auto a : impl_->obstacle_allowed) allowed += a;
  return impl_->body_pairs.size() + impl_->obstacle_allowed.size() - allowed;
}

std::string CollisionModel::describe(const Contact& contact) const {
  if (contact.body < 0) return "no contact";
  std::ostringstream out;
  out << impl_->bodies[static_cast<std::size_t>(contact.body)].name << " vs "
      << (contact.other_is_obstacle ? impl_->cell.obstacles()[static_cast<std::size_t>(contact.other)].name
                                    : impl_->bodies[static_cast<std::size_t>(contact.other)].name);
  out.precision(3);
  if (contact.distance_m > 0) out << " (" << std::fixed << contact.distance_m * 1000 << " mm)";
  else out << " (intersecting)";
  return out.str();
}

// ---------------------------------------------------------------------------------------------

struct CollisionWorkspace::State {
  const CollisionModel::Impl* model;
  std::vector<Eigen::Isometry3d> link_poses;
  std::vector<fcl::CollisionObjectd> exact, inflated;
  std::vector<fcl::AABBd> inflated_boxes;  // tight world AABB of each inflated twin
  // World pose of each body; handed to its FCL objects only when a narrow phase needs them.
  std::vector<Eigen::Isometry3d> world;
  std::vector<std::uint8_t> placed, synced;
  // Oriented box of each inflated twin, computed on demand per placement (obb_state: 0 not
  // yet, 1 valid, 2 none).
  std::vector<fcl::OBBd> obbs;
  std::vector<std::uint8_t> obb_state;
  // Rigid pairs found clear since the pipe was attached: clear in every configuration.
  std::vector<std::uint8_t> rigid_clear;
  Eigen::Isometry3d pipe_pose = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d flange_T_pipe = Eigen::Isometry3d::Identity();
  int grasped_section = -1;
  bool pipe_attached = false;

  // segment_free's scratch: the lever arms with the carried pipe's filled in, each pair's next
  // state to evaluate, and each body's motion bound per unit of the segment parameter from
  // joint j on.
  std::vector<std::array<double, kMaxJoints>> lever_m;
  std::vector<std::vector<int>> due_at;
  std::vector<int> middle_lo, middle_hi;
  std::vector<std::array<double, kMaxJoints + 1>> speed_from;
  // Per body, from joint j on: Σ_{i ≥ j} |q1_i − q0_i| · speed_from[b][i + 1] (how fast the
  // lever arms can grow), and Σ_{i ≥ j} |q1_i − q0_i| · (the lever arms at the placed state).
  std::vector<std::array<double, kMaxJoints + 1>> growth_from, near_speed_from;
  std::vector<std::uint8_t> near_ready;
  // The joint axes at the placed state, world (axes_ready once computed).
  std::array<Eigen::Vector3d, kMaxJoints> axis_origin{}, axis_world{};
  bool axes_ready = false;
  std::array<double, kMaxJoints> step_abs{};

  // Scratch for the broadphase callback.
  int current_body = 0;
  Phase phase = Phase::carrying;
  Contact found;
  bool collided = false;

  explicit State(const CollisionModel::Impl& m)
      : model(&m),
        link_poses(m.robot.links().size()),
        lever_m(m.lever_m),
        speed_from(m.bodies.size()),
        growth_from(m.bodies.size()),
        near_speed_from(m.bodies.size()),
        near_ready(m.bodies.size(), 0) {
    exact.reserve(m.shapes.size());
    inflated.reserve(m.shapes.size());
    inflated_boxes.resize(m.shapes.size());
    world.resize(m.shapes.size(), Eigen::Isometry3d::Identity());
    placed.resize(m.shapes.size(), 0);
    obbs.resize(m.shapes.size());
    obb_state.resize(m.shapes.size(), 0);
    rigid_clear.resize(m.body_pairs.size(), 0);
    synced.resize(m.shapes.size(), 0);
    for (std::size_t b = 0; b < m.shapes.size(); ++b) {
      exact.emplace_back(std::const_pointer_cast<fcl::CollisionGeometry<double>>(m.shapes[b].exact));
      inflated.emplace_back(std::const_pointer_cast<fcl::CollisionGeometry<double>>(m.shapes[b].inflated));
      exact.back().setUserData(index_tag(static_cast<int>(b)));
      inflated.back().setUserData(index_tag(static_cast<int>(b)));
    }
  }

  bool body_active(std::size_t b) const {
    return model->bodies[b].kind != CollisionModel::BodyKind::pipe || pipe_attached;
  }

  // Link poses for q; each body's pose and box follow on demand (box(b)), since a segment's
  // certified sweep needs only the bodies of the pairs that are due.
  void place_links(const kinematics::Joints& q) {
    model->robot.link_poses(q, link_poses);
    pipe_pose = link_poses.back() * flange_T_pipe;
    std::fill(placed.begin(), placed.end(), 0);
    std::fill(near_ready.begin(), near_ready.end(), 0);
    axes_ready = false;
  }

  const fcl::AABBd& box(std::size_t b) {
    if (!placed[b]) {
      placed[b] = 1;
      synced[b] = 0;
      obb_state[b] = 0;
      const auto& body = model->bodies[b];
      const Eigen::Isometry3d& owner =
          body.kind == CollisionModel::BodyKind::pipe ? pipe_pose : link_poses[static_cast<std::size_t>(body.link)];
      world[b] = owner * model->shapes[b].local;
      tight_aabb(*model->shapes[b].inflated, world[b], inflated_boxes[b]);
    }
    return inflated_boxes[b];
  }

  void place(const kinematics::Joints& q) {
    place_links(q);
    for (std::size_t b = 0; b < model->bodies.size(); ++b) {
      if (body_active(b)) box(b);
    }
  }

  // near_speed_from of body b at the placed state (box(b) first): its bounding sphere's
  // distance from each joint axis there instead of the bound over every configuration.
  const std::array<double, kMaxJoints + 1>& near_speed(std::size_t b) {
    if (!near_ready[b]) {
      near_ready[b] = 1;
      if (!axes_ready) {
        axes_ready = true;
        for (std::size_t j = 0; j < model->revolute_count; ++j) {
          const Eigen::Isometry3d& frame = link_poses[static_cast<std::size_t>(model->axis_link[j])];
          axis_origin[j] = frame.translation();
          axis_world[j] = frame.linear() * model->axis_local[j];
        }
      }
      const BodyShape& shape = model->shapes[b];
      const Eigen::Vector3d centre = world[b] * shape.inflated->aabb_center;
      const int own = model->bodies[b].joint;
      auto& near = near_speed_from[b];
      const int n = static_cast<int>(model->joint_count);
      near[static_cast<std::size_t>(n)] = 0;
      for (int j = n - 1; j >= 0; --j) {
        const auto uj = static_cast<std::size_t>(j);
        double lever = 0;
        if (uj >= model->revolute_count) {
          lever = 1.0;  // the carriage translates the body
        } else if (j <= own) {
          const Eigen::Vector3d r = centre - axis_origin[uj];
          lever = (r - r.dot(axis_world[uj]) * axis_world[uj]).norm() + shape.inflated->aabb_radius;
        }
        near[uj] = near[uj + 1] + step_abs[uj] * lever;
      }
    }
    return near_speed_from[b];
  }

  const fcl::OBBd* obb(std::size_t b) {
    if (obb_state[b] == 0) obb_state[b] = oriented_box(*model->shapes[b].inflated, world[b], obbs[b]) ? 1 : 2;
    return obb_state[b] == 1 ? &obbs[b] : nullptr;
  }

  void sync(std::size_t b) {
    if (synced[b]) return;
    synced[b] = 1;
    exact[b].setTransform(world[b]);
    inflated[b].setTransform(world[b]);
    if (model->use_tree) inflated[b].computeAABB();
  }

  // Distance check of body b (inflated and exact objects) against `other` with margin.
  // Returns true when the pair is closer than the margin (contact filled in).
  bool too_close(std::size_t b, const fcl::CollisionObjectd& other, bool with_margin,
                 Contact& contact) {
    // Clearly beyond the margin in closed form (closed_form.hpp): every test below passes it.
    constexpr double kClearlyApart_m = 1e-5;
    const double margin_m = with_margin ? model->settings.safety_distance_m : 0.0;
    const std::optional<double> bound =
        distance_lower_bound(*model->shapes[b].exact, world[b], *other.collisionGeometry(), other.getTransform());
    if (bound && *bound > margin_m + kClearlyApart_m) return false;
    sync(b);
    fcl::CollisionRequestd request;
    fcl::CollisionResultd result;
    if (!with_margin) {
      fcl::collide(&exact[b], &other, request, result);
      if (!result.isCollision()) return false;
      contact.distance_m = 0;
      return true;
    }
    const bool by_distance = model->settings.margin_method == MarginMethod::distance_queries;
    if (!by_distance) {
      fcl::collide(&inflated[b], &other, request, result);
      if (!result.isCollision()) return false;
      result.clear();
      fcl::collide(&exact[b], &other, request, result);
      if (result.isCollision()) {
        contact.distance_m = 0;
        return true;
      }
    }
    fcl::DistanceRequestd distance_request;
    fcl::DistanceResultd distance_result;
    fcl::distance(&exact[b], &other, distance_request, distance_result);
    contact.distance_m = std::max(0.0, distance_result.min_distance);
    if (!by_distance && model->shapes[b].inflation_exact) return true;
    return distance_result.min_distance < model->settings.safety_distance_m;
  }

  // Whether the pipe–fixture rule exempts the pair in `phase`, and whether it keeps the margin.
  bool obstacle_pair_exempt(int body, int obstacle, bool& with_margin) const {
    with_margin = true;
    if (model->bodies[static_cast<std::size_t>(body)].kind != CollisionModel::BodyKind::pipe ||
        !model->fixture[static_cast<std::size_t>(obstacle)]) {
      return false;
    }
    if (phase == Phase::at_fixture) return true;
    with_margin = phase == Phase::carrying;
    return false;
  }

  // The narrow phase of a body–obstacle pair whose boxes overlap; records a failure.
  bool obstacle_pair_fails(int body, int obstacle) {
    bool with_margin = true;
    if (obstacle_pair_exempt(body, obstacle, with_margin)) return false;
    const auto o = static_cast<std::size_t>(obstacle);
    if (model->has_obstacle_obb[o]) {
      const fcl::OBBd* own = obb(static_cast<std::size_t>(body));
      if (own != nullptr && !own->overlap(model->obstacle_obbs[o])) return false;
    }
    Contact contact{body, obstacle, true, 0};
    if (!too_close(static_cast<std::size_t>(body), *model->obstacle_objects[static_cast<std::size_t>(obstacle)],
                   with_margin, contact)) {
      return false;
    }
    found = contact;
    collided = true;
    return true;
  }

  // The narrow phase of a checked body pair whose boxes overlap; records a failure.
  bool body_pair_fails(int a, int b) {
    // The twin of b only serves as a prefilter; the test is a's twin against b.
    const fcl::OBBd* box_a = obb(static_cast<std::size_t>(a));
    const fcl::OBBd* box_b = obb(static_cast<std::size_t>(b));
    if (box_a != nullptr && box_b != nullptr && !box_a->overlap(*box_b)) return false;
    Contact c{a, b, false, 0};
    sync(static_cast<std::size_t>(b));
    if (!too_close(static_cast<std::size_t>(a), exact[static_cast<std::size_t>(b)], true, c)) return false;
    found = c;
    collided = true;
    return true;
  }

  bool body_pair_exempt(int a, int b) const {
    const auto ua = static_cast<std::size_t>(a), ub = static_cast<std::size_t>(b);
    if (!body_active(ua) || !body_active(ub)) return true;
    const auto& body_b = model->bodies[ub];
    return body_b.kind == CollisionModel::BodyKind::pipe && model->bodies[ua].finger &&
           body_b.section == grasped_section;
  }

  // For segment certificates: how far body b stays beyond `margin_m` from `other`, less a
  // tolerance for the distance query's accuracy; 0 when that is not clearly positive. Where
  // it is positive the pair passes the narrow phase, whichever way the margin is tested.
  double clearance(std::size_t b, const fcl::CollisionObjectd& other, double margin_m) {
    // In closed form where the shapes allow (closed_form.hpp); GJK only where that bound is
    // not clearly positive.
    constexpr double kRoundoff_m = 1e-9;
    const std::optional<double> bound =
        distance_lower_bound(*model->shapes[b].exact, world[b], *other.collisionGeometry(), other.getTransform());
    if (bound && *bound - margin_m - kRoundoff_m > 0) return *bound - margin_m - kRoundoff_m;
    sync(b);
    constexpr double kDistanceTolerance_m = 1e-5;
    fcl::DistanceRequestd request;
    fcl::DistanceResultd result;
    fcl::distance(&exact[b], &other, request, result);
    return std::max(0.0, result.min_distance - margin_m - kDistanceTolerance_m);
  }

  static bool environment_callback(fcl::CollisionObjectd* a, fcl::CollisionObjectd* b, void* data) {
    auto* state = static_cast<State*>(data);
    // FCL passes the query object and the tree object in either order.
    const fcl::CollisionObjectd* obstacle_object =
        a == &state->inflated[static_cast<std::size_t>(state->current_body)] ? b : a;
    const int obstacle = tag_index(obstacle_object);
    const int body = state->current_body;
    if (state->model->obstacle_pair_allowed(body, obstacle)) return false;
    return state->obstacle_pair_fails(body, obstacle);  // true stops the traversal
  }

  bool check(Phase check_phase, Contact* contact, bool fixed_bodies_only = false) {
    phase = check_phase;
    collided = false;
    for (std::size_t b = 0; b < model->bodies.size() && !collided; ++b) {
      if (!body_active(b)) continue;
      if (fixed_bodies_only && model->bodies[b].joint >= 0) continue;
      current_body = static_cast<int>(b);
      if (model->use_tree) {
        sync(b);
        model->environment.collide(&inflated[b], this, &State::environment_callback);
        continue;
      }
      const auto& box = inflated_boxes[b];
      for (std::size_t o = 0; o < model->obstacle_objects.size(); ++o) {
        if (!boxes_overlap(box, model->obstacle_boxes[o])) continue;
        if (model->obstacle_pair_allowed(static_cast<int>(b), static_cast<int>(o))) continue;
        if (obstacle_pair_fails(static_cast<int>(b), static_cast<int>(o))) break;
      }
    }
    if (!collided && !fixed_bodies_only) {
      for (std::size_t p = 0; p < model->body_pairs.size(); ++p) {
        if (rigid_clear[p]) continue;
        const auto [a, b] = model->body_pairs[p];
        if (body_pair_exempt(a, b)) continue;
        if (boxes_overlap(inflated_boxes[static_cast<std::size_t>(a)], inflated_boxes[static_cast<std::size_t>(b)]) &&
            body_pair_fails(a, b)) {
          break;
        }
        if (model->rigid_pair[p]) rigid_clear[p] = 1;
      }
    }
    if (collided && contact) *contact = found;
    return !collided;
  }
};

CollisionWorkspace::CollisionWorkspace(const CollisionModel& model)
    : state_(std::make_unique<State>(*model.impl_)) {}
CollisionWorkspace::~CollisionWorkspace() = default;
CollisionWorkspace::CollisionWorkspace(CollisionWorkspace&&) noexcept = default;

void CollisionWorkspace::attach_pipe(const Eigen::Isometry3d& tcp_T_pipe, int grasped_section) {
  State& s = *state_;
  std::fill(s.rigid_clear.begin(), s.rigid_clear.end(), 0);
  const CollisionModel::Impl& m = *s.model;
  s.flange_T_pipe = m.robot.flange_T_tcp() * tcp_T_pipe;
  s.grasped_section = grasped_section;
  s.pipe_attached = true;
  // The pipe's bodies at the zero configuration, for their lever arms.
  const Eigen::Isometry3d world_T_pipe = m.flange_T_world_at_zero.inverse() * s.flange_T_pipe;
  for (std::size_t b = 0; b < m.bodies.size(); ++b) {
    if (m.bodies[b].kind != CollisionModel::BodyKind::pipe) continue;
    const BodyShape& shape = m.shapes[b];
    s.lever_m[b] = m.levers(m.bodies[b].joint, world_T_pipe * shape.local * shape.inflated->aabb_center,
                            shape.inflated->aabb_radius);
    if (m.on_rail) s.lever_m[b][kinematics::kArmJoints] = 1.0;
  }
}

void CollisionWorkspace::detach_pipe() {
  std::fill(state_->rigid_clear.begin(), state_->rigid_clear.end(), 0);
  state_->pipe_attached = false;
  state_->grasped_section = -1;
}

std::optional<Contact> CollisionWorkspace::fixed_body_contact() {
  State& s = *state_;
  if (s.model->on_rail) return std::nullopt;
  detach_pipe();
  s.place(s.model->robot.zero_configuration());
  Contact contact;
  if (s.check(Phase::carrying, &contact, true)) return std::nullopt;
  return contact;
}

bool CollisionWorkspace::configuration_free(const kinematics::Joints& q, Phase phase,
                                            Contact* contact) {
  state_->place(q);
  return state_->check(phase, contact);
}

bool CollisionWorkspace::segment_free(const kinematics::Joints& q0, const kinematics::Joints& q1,
                                      Phase phase, Contact* contact, int* states_checked, SweepHint* hint) {
  State& s = *state_;
  const CollisionModel::Impl& m = *s.model;
  const std::size_t joints = m.joint_count;
  kinematics::Joints step(joints);
  double largest = 0;
  for (std::size_t j = 0; j < joints; ++j) {
    step[j] = q1[j] - q0[j];
    largest = std::max(largest, std::fabs(step[j]));
  }
  if (m.on_rail) {  // the carriage's travel in joint steps of its own resolution
    largest = 0;
    for (std::size_t j = 0; j < m.revolute_count; ++j) largest = std::max(largest, std::fabs(step[j]));
    largest = std::max(largest, std::fabs(step[kinematics::kArmJoints]) / m.settings.max_carriage_step_m *
                                    m.settings.max_joint_step_rad);
  }
  const int steps = std::max(1, static_cast<int>(std::ceil(largest / m.settings.max_joint_step_rad - 1e-12)));
  // Certified sweep. Along q(t) = q0 + t·(q1 − q0) a point of body b moves, relative to a
  // body on the link of joint i (or to the world, i = −1), at most
  //   speed_from[b][i + 1] = Σ_{j > i} |q1_j − q0_j| · lever_m[b][j]
  // per unit of t: each joint turns the point about its axis, at most lever_m away. Tighter,
  // from a placed state k: the point's distance r_j from axis j changes only through the
  // joints after j, so by at most |t − t_k|·speed_from[b][j + 1], and over a span τ on either
  // side of k the point moves at most
  //   near·τ + growth·τ²/2,  near = Σ_{j > i} |q1_j − q0_j|·r_j(t_k),
  //   growth = Σ_{j > i} |q1_j − q0_j|·speed_from[b][j + 1].
  // So a pair whose inflated boxes are g apart at state k stays apart, and passes, over every
  // state where either bound stays below g. Each pair is evaluated only at the states where
  // its last clearance runs out; the others pass without FK or narrow phase. Every interior
  // state k/steps, 0 < k < steps, gets the same answer as configuration_free would give it.
  // The contact reported is configuration_free's at the middle state (steps ≥ 4) when that one
  // fails, else the first failing state's first failing pair in configuration_free's order.
  for (std::size_t j = 0; j < joints; ++j) s.step_abs[j] = std::fabs(step[j]);
  for (std::size_t b = 0; b < m.bodies.size(); ++b) {
    auto& speed = s.speed_from[b];
    auto& growth = s.growth_from[b];
    speed[joints] = 0;
    growth[joints] = 0;
    for (int j = static_cast<int>(joints) - 1; j >= 0; --j) {
      const auto uj = static_cast<std::size_t>(j);
      speed[uj] = speed[uj + 1] + s.step_abs[uj] * s.lever_m[b][uj];
      growth[uj] = growth[uj + 1] + s.step_abs[uj] * speed[uj + 1];
    }
  }
  const std::size_t obstacle_pairs = m.obstacle_pairs.size();
  const std::size_t pair_count = obstacle_pairs + m.body_pairs.size();
  // States pair p, placed with clearance `gap_m`, certifies on either side of the placed
  // state, up to `horizon` (the states left to certify).
  auto certified_states = [&](std::size_t p, double gap_m, int horizon) {
    constexpr double kRoundoff_m = 1e-9;
    const double gap = gap_m - kRoundoff_m;
    if (gap <= 0) return 0;
    const auto moving = static_cast<std::size_t>(m.pair_moving[p]);
    const auto from = static_cast<std::size_t>(m.pair_from[p]);
    const double far = s.speed_from[moving][from];
    const double reach = static_cast<double>(horizon) / steps;
    if (far * reach < gap) return horizon;
    const double near = s.near_speed(moving)[from];
    const double growth = s.growth_from[moving][from];
    if ((near + growth * reach / 2) * reach < gap) return horizon;
    // The larger span of the two bounds; near·τ + growth·τ²/2 = gap solved stably.
    const double span = std::max(gap / far, 2 * gap / (near + std::sqrt(near * near + 2 * growth * gap)));
    const double states = std::ceil(span * steps) - 1;
    return states <= 0 ? 0 : static_cast<int>(std::min<double>(states, horizon));
  };
  s.phase = phase;
  s.collided = false;
  // bucket[k]: the pairs (obstacle pairs first, then body pairs) due at state k; a state
  // with an empty bucket passes as a whole.
  auto& bucket = s.due_at;
  if (bucket.size() < static_cast<std::size_t>(steps) + 1) bucket.resize(static_cast<std::size_t>(steps) + 1);
  for (int k = 0; k <= steps; ++k) bucket[static_cast<std::size_t>(k)].clear();
  // The states around the middle that its box gaps certify per pair (empty: lo > hi).
  auto& middle_lo = s.middle_lo;
  auto& middle_hi = s.middle_hi;
  middle_lo.assign(pair_count, 1);
  middle_hi.assign(pair_count, 0);
  auto reschedule = [&](int p, int k, double gap_m) {
    const auto up = static_cast<std::size_t>(p);
    int due = k + 1 + certified_states(up, gap_m, steps - 1 - k);
    if (due >= middle_lo[up] && due <= middle_hi[up]) due = middle_hi[up] + 1;
    if (due < steps) bucket[static_cast<std::size_t>(due)].push_back(p);
  };
  int evaluated = 0;
  kinematics::Joints q(joints);
  auto fails_at = [&](int k) {
    if (contact) *contact = s.found;
    if (states_checked) *states_checked = evaluated;
    if (hint) hint->failed_at_t = static_cast<double>(k) / steps;
    return false;
  };
  if (hint) {
    hint->failed_at_t = -1;
    // Where a neighbouring motion failed, this one often fails too: a state checked in full
    // there first saves the sweep up to it (tens of states in the IK graph's cut segments).
    if (hint->try_first_t > 0 && hint->try_first_t < 1 && steps > 1) {
      const int k = std::clamp(static_cast<int>(std::lround(hint->try_first_t * steps)), 1, steps - 1);
      if (steps < 4 || k != steps / 2) {
        ++evaluated;
        const double t = static_cast<double>(k) / steps;
        for (std::size_t j = 0; j < q.size(); ++j) q[j] = q0[j] + step[j] * t;
        s.place(q);
        if (!s.check(phase, nullptr)) return fails_at(k);
      }
    }
  }
  if (steps >= 4) {
    // The middle state first, in full: a collision between two free end states lies away from
    // both more often than not, and a sweep would reach it only after half the segment — the
    // IK graph's cut segments, where every motion collides, cost tens of such sweeps. Its box
    // gaps then certify most pairs over the whole segment, or over a span around the middle,
    // before any other state is placed. Pairs whose boxes overlap get their narrow phase in
    // the same pass, in configuration_free's order (through the tree in large cells).
    ++evaluated;
    const int middle = steps / 2;
    const double t = static_cast<double>(middle) / steps;
    for (std::size_t j = 0; j < q.size(); ++j) q[j] = q0[j] + step[j] * t;
    s.place(q);
    auto middle_fails = [&] { return fails_at(middle); };
    if (m.use_tree && !s.check(phase, nullptr)) return middle_fails();
    s.collided = false;
    const int horizon = std::max(middle - 1, steps - 1 - middle);
    auto schedule = [&](std::size_t p, double gap_m) {
      const int span = certified_states(p, gap_m, horizon);
      if (middle - span <= 1 && middle + span >= steps - 1) return;
      middle_lo[p] = middle - span;
      middle_hi[p] = middle + span;
      bucket[static_cast<std::size_t>(middle - span > 1 ? 1 : middle + span + 1)].push_back(static_cast<int>(p));
    };
    // How far each body may move from its middle pose, either way, over the whole segment:
    // an obstacle whose box is farther from the body's box passes every state at once. The
    // bound over every configuration rejects most obstacles on a single axis; the tighter one
    // from the middle state's lever arms is worked out once an obstacle comes within that.
    const double tau = static_cast<double>(horizon) / steps;
    for (std::size_t b = 0; b < m.bodies.size(); ++b) {
      if (!s.body_active(b)) continue;
      const fcl::AABBd& box = s.inflated_boxes[b];
      const double far = s.speed_from[b][0] * tau + 1e-9;
      double reach = -1;
      for (std::size_t p = m.obstacle_pairs_begin[b]; p < m.obstacle_pairs_begin[b + 1]; ++p) {
        const int obstacle = m.obstacle_pairs[p].second;
        const fcl::AABBd& other = m.obstacle_boxes[static_cast<std::size_t>(obstacle)];
        if (apart_on_an_axis(box, other, far)) continue;
        bool with_margin = true;
        if (s.obstacle_pair_exempt(static_cast<int>(b), obstacle, with_margin)) continue;  // the whole segment
        const double gap_squared = box_gap_squared(box, other);
        if (gap_squared == 0 && !m.use_tree && s.obstacle_pair_fails(static_cast<int>(b), obstacle)) {
          return middle_fails();
        }
        if (reach < 0) reach = std::min(far, (s.near_speed(b)[0] + s.growth_from[b][0] * tau / 2) * tau + 1e-9);
        if (gap_squared > reach * reach) continue;
        schedule(p, std::sqrt(gap_squared));
      }
    }
    for (std::size_t pair = 0; pair < m.body_pairs.size(); ++pair) {
      if (s.rigid_clear[pair]) continue;  // settled for every configuration
      const auto [a, b] = m.body_pairs[pair];
      if (s.body_pair_exempt(a, b)) continue;
      const double gap_m =
          box_gap(s.inflated_boxes[static_cast<std::size_t>(a)], s.inflated_boxes[static_cast<std::size_t>(b)]);
      if (gap_m == 0 && !m.use_tree && s.body_pair_fails(a, b)) return middle_fails();
      if (m.rigid_pair[pair]) {
        s.rigid_clear[pair] = 1;
        continue;
      }
      schedule(obstacle_pairs + pair, gap_m);
    }
  } else if (steps > 1) {
    for (std::size_t p = 0; p < pair_count; ++p) bucket[1].push_back(static_cast<int>(p));
  }
  for (int k = 1; k < steps; ++k) {
    auto& due = bucket[static_cast<std::size_t>(k)];
    if (due.empty()) continue;
    // Pairs in configuration_free's order, so that a failing state reports the same pair.
    if (contact) std::sort(due.begin(), due.end());
    ++evaluated;
    const double t = static_cast<double>(k) / steps;
    for (std::size_t j = 0; j < q.size(); ++j) q[j] = q0[j] + step[j] * t;
    s.place_links(q);
    for (const int p : due) {
      if (static_cast<std::size_t>(p) < obstacle_pairs) {
        const auto [body, obstacle] = m.obstacle_pairs[static_cast<std::size_t>(p)];
        bool with_margin = true;
        if (!s.body_active(static_cast<std::size_t>(body)) || s.obstacle_pair_exempt(body, obstacle, with_margin)) {
          continue;  // exempt for the whole segment
        }
        const fcl::AABBd& box = s.box(static_cast<std::size_t>(body));
        const fcl::AABBd& other = m.obstacle_boxes[static_cast<std::size_t>(obstacle)];
        double gap_m = 0;
        if (boxes_overlap(box, other)) {
          gap_m = s.clearance(static_cast<std::size_t>(body), *m.obstacle_objects[static_cast<std::size_t>(obstacle)],
                              with_margin ? m.settings.safety_distance_m : 0.0);
          if (gap_m <= 0 && s.obstacle_pair_fails(body, obstacle)) break;
        } else {
          gap_m = box_gap(box, other);
        }
        reschedule(p, k, gap_m);
        continue;
      }
      const std::size_t pair = static_cast<std::size_t>(p) - obstacle_pairs;
      if (s.rigid_clear[pair]) continue;  // clear for the whole segment
      const auto [a, b] = m.body_pairs[pair];
      if (s.body_pair_exempt(a, b)) continue;
      const auto ua = static_cast<std::size_t>(a), ub = static_cast<std::size_t>(b);
      double gap_m = 0;
      if (boxes_overlap(s.box(ua), s.box(ub))) {
        s.sync(ub);
        gap_m = s.clearance(ua, s.exact[ub], m.settings.safety_distance_m);
        if (gap_m <= 0 && s.body_pair_fails(a, b)) break;
      } else {
        gap_m = box_gap(s.inflated_boxes[ua], s.inflated_boxes[ub]);
      }
      if (m.rigid_pair[pair]) {
        s.rigid_clear[pair] = 1;
        continue;
      }
      reschedule(p, k, gap_m);
    }
    if (s.collided) return fails_at(k);
  }
  if (states_checked) *states_checked = evaluated;
  return true;
}

}  // namespace pipegrasp::collision
