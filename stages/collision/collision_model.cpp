#include "collision/collision_model.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <sstream>

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include "core/input_error.hpp"

namespace pipegrasp::collision {

using Geometry = std::shared_ptr<const fcl::CollisionGeometry<double>>;

struct BodyShape {
  Eigen::Isometry3d local = Eigen::Isometry3d::Identity();  ///< in the owner's frame
  Geometry exact;
  Geometry inflated;
  bool inflation_exact = false;  ///< the inflated twin is exactly the d-neighbourhood
};

struct CollisionModel::Impl {
  kinematics::Robot robot;
  Cell cell;
  CollisionSettings settings;
  std::vector<Body> bodies;
  std::vector<BodyShape> shapes;
  std::vector<std::uint8_t> obstacle_allowed;  ///< bodies × obstacles
  std::vector<std::uint8_t> fixture;           ///< per obstacle
  std::vector<std::pair<int, int>> body_pairs;  ///< checked moving–moving pairs
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> obstacle_objects;
  // A cell of a few dozen obstacles is scanned flat: FCL's tree costs more than it saves there
  // (measured: 20.4 µs against 12.9 µs per configuration in the FIAB cell). Larger cells, such
  // as meshes split into many obstacles, go through the tree.
  static constexpr std::size_t kTreeFromObstacles = 64;
  fcl::DynamicAABBTreeCollisionManagerd environment;
  bool use_tree = false;

  Impl(const kinematics::Robot& r, const Cell& c, const CollisionSettings& s)
      : robot(r), cell(c), settings(s) {}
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
  for (const auto& primitive : robot.gripper_collision()) {
    impl->bodies.push_back({primitive.name, primitive.name, BodyKind::gripper,
                            static_cast<int>(links.size()) - 1, kinematics::kDof - 1, -1,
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
    impl->bodies.push_back({"pipe:" + section.id, "pipe", BodyKind::pipe, -1, kinematics::kDof - 1,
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
  for (const auto& [a, b] : cell.allowed_pairs()) {
    for (const std::string& name : {a, b}) {
      if (cell.obstacle_index(name) < 0 && !names_body(name) && name != "pipe") {
        throw InputError({cell.file().string()}, "allowed_collisions",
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
  impl->fixture.assign(obstacles.size(), 0);
  for (int f : cell.fixture()) impl->fixture[static_cast<std::size_t>(f)] = 1;

  for (std::size_t a = 0; a < impl->bodies.size(); ++a) {
    for (std::size_t b = a + 1; b < impl->bodies.size(); ++b) {
      const Body& x = impl->bodies[a];
      const Body& y = impl->bodies[b];
      if (x.kind == BodyKind::pipe && y.kind == BodyKind::pipe) continue;  // one rigid part
      const bool robot_pair = x.kind != BodyKind::pipe && y.kind != BodyKind::pipe;
      if (robot_pair && std::abs(x.joint - y.joint) <= 1) continue;
      // The links behind joints 4–6 meet at the spherical wrist: its joint limits keep them
      // apart by design, and their primitives only approximate the real castings there.
      const bool wrist_links = x.kind == BodyKind::link && y.kind == BodyKind::link &&
                               x.joint >= kinematics::kDof - 3 && y.joint >= kinematics::kDof - 3;
      if (wrist_links) continue;
      if (robot_pair && x.link == y.link) continue;
      if (allowed_by_cell(x.acm_name, y.acm_name)) continue;
      impl->body_pairs.emplace_back(static_cast<int>(a), static_cast<int>(b));
    }
  }

  for (std::size_t o = 0; o < obstacles.size(); ++o) {
    auto object = std::make_unique<fcl::CollisionObjectd>(
        std::const_pointer_cast<fcl::CollisionGeometry<double>>(obstacles[o].geometry),
        obstacles[o].world_pose);
    object->setUserData(index_tag(static_cast<int>(o)));
    object->computeAABB();
    impl->environment.registerObject(object.get());
    impl->obstacle_objects.push_back(std::move(object));
  }
  impl->environment.setup();
  impl->use_tree = obstacles.size() >= Impl::kTreeFromObstacles;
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
  Eigen::Isometry3d tcp_T_pipe = Eigen::Isometry3d::Identity();
  int grasped_section = -1;
  bool pipe_attached = false;

  std::vector<int> bisection_order;  // reused by segment_free

  // Scratch for the broadphase callback.
  int current_body = 0;
  Phase phase = Phase::carrying;
  Contact found;
  bool collided = false;

  explicit State(const CollisionModel::Impl& m) : model(&m), link_poses(m.robot.links().size()) {
    exact.reserve(m.shapes.size());
    inflated.reserve(m.shapes.size());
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

  void place(const kinematics::Joints& q) {
    model->robot.link_poses(q, link_poses);
    const Eigen::Isometry3d tcp = link_poses.back() * model->robot.flange_T_tcp();
    const Eigen::Isometry3d pipe = tcp * tcp_T_pipe;
    for (std::size_t b = 0; b < model->bodies.size(); ++b) {
      if (!body_active(b)) continue;
      const auto& body = model->bodies[b];
      const Eigen::Isometry3d& owner =
          body.kind == CollisionModel::BodyKind::pipe ? pipe : link_poses[static_cast<std::size_t>(body.link)];
      const Eigen::Isometry3d world = owner * model->shapes[b].local;
      exact[b].setTransform(world);
      inflated[b].setTransform(world);
      inflated[b].computeAABB();
    }
  }

  // Distance check of body b (inflated and exact objects) against `other` with margin.
  // Returns true when the pair is closer than the margin (contact filled in).
  bool too_close(std::size_t b, const fcl::CollisionObjectd& other, bool with_margin,
                 Contact& contact) const {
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

  static bool environment_callback(fcl::CollisionObjectd* a, fcl::CollisionObjectd* b, void* data) {
    auto* state = static_cast<State*>(data);
    // FCL passes the query object and the tree object in either order.
    const fcl::CollisionObjectd* obstacle_object =
        a == &state->inflated[static_cast<std::size_t>(state->current_body)] ? b : a;
    const int obstacle = tag_index(obstacle_object);
    const int body = state->current_body;
    const bool is_pipe = state->model->bodies[static_cast<std::size_t>(body)].kind == CollisionModel::BodyKind::pipe;
    if (state->model->obstacle_pair_allowed(body, obstacle)) return false;
    bool with_margin = true;
    if (is_pipe && state->model->fixture[static_cast<std::size_t>(obstacle)]) {
      if (state->phase == Phase::at_fixture) return false;
      with_margin = state->phase == Phase::carrying;
    }
    Contact contact{body, obstacle, true, 0};
    if (!state->too_close(static_cast<std::size_t>(body), *obstacle_object, with_margin, contact)) return false;
    state->found = contact;
    state->collided = true;
    return true;  // stop the traversal
  }

  bool check(Phase check_phase, Contact* contact) {
    phase = check_phase;
    collided = false;
    for (std::size_t b = 0; b < model->bodies.size() && !collided; ++b) {
      if (!body_active(b)) continue;
      current_body = static_cast<int>(b);
      if (model->use_tree) {
        model->environment.collide(&inflated[b], this, &State::environment_callback);
        continue;
      }
      const auto& box = inflated[b].getAABB();
      for (const auto& obstacle : model->obstacle_objects) {
        if (!box.overlap(obstacle->getAABB())) continue;
        if (environment_callback(&inflated[b], obstacle.get(), this)) break;
      }
    }
    if (!collided) {
      for (const auto& [a, b] : model->body_pairs) {
        const auto ua = static_cast<std::size_t>(a), ub = static_cast<std::size_t>(b);
        if (!body_active(ua) || !body_active(ub)) continue;
        const auto& body_b = model->bodies[ub];
        if (body_b.kind == CollisionModel::BodyKind::pipe && model->bodies[ua].finger &&
            body_b.section == grasped_section) {
          continue;
        }
        if (!inflated[ua].getAABB().overlap(inflated[ub].getAABB())) continue;
        // The twin of b only serves as a prefilter above; the test is a's twin against b.
        Contact c{a, b, false, 0};
        if (too_close(ua, exact[ub], true, c)) {
          found = c;
          collided = true;
          break;
        }
      }
    }
    if (collided && contact) *contact = found;
    return !collided;
  }
};

CollisionWorkspace::CollisionWorkspace(const CollisionModel& model)
    : state_(std::make_unique<State>(model.impl())) {}
CollisionWorkspace::~CollisionWorkspace() = default;
CollisionWorkspace::CollisionWorkspace(CollisionWorkspace&&) noexcept = default;

void CollisionWorkspace::attach_pipe(const Eigen::Isometry3d& tcp_T_pipe, int grasped_section) {
  state_->tcp_T_pipe = tcp_T_pipe;
  state_->grasped_section = grasped_section;
  state_->pipe_attached = true;
}

void CollisionWorkspace::detach_pipe() {
  state_->pipe_attached = false;
  state_->grasped_section = -1;
}

bool CollisionWorkspace::configuration_free(const kinematics::Joints& q, Phase phase,
                                            Contact* contact) {
  state_->place(q);
  return state_->check(phase, contact);
}

bool CollisionWorkspace::segment_free(const kinematics::Joints& q0, const kinematics::Joints& q1,
                                      Phase phase, Contact* contact, int* states_checked) {
  double largest = 0;
  for (int j = 0; j < kinematics::kDof; ++j) {
    largest = std::max(largest, std::fabs(q1[static_cast<std::size_t>(j)] - q0[static_cast<std::size_t>(j)]));
  }
  const int steps = std::max(1, static_cast<int>(std::ceil(largest / state_->model->settings.max_joint_step_rad - 1e-12)));
  // Interior states coarse to fine (every 2^m-th state first, then the ones between): a
  // collision between two free end states lies away from both ends more often than not, so a
  // failing segment is usually found after a few states. Every state k/steps, 0 < k < steps,
  // is checked exactly once.
  auto& order = state_->bisection_order;
  order.clear();
  for (int stride = 1 << 30; stride >= 1; stride /= 2) {
    if (stride >= steps) continue;
    for (int k = stride; k < steps; k += 2 * stride) order.push_back(k);
  }
  int checked = 0;
  kinematics::Joints q;
  for (int k : order) {
    ++checked;
    const double t = static_cast<double>(k) / steps;
    for (std::size_t j = 0; j < q.size(); ++j) q[j] = q0[j] + (q1[j] - q0[j]) * t;
    if (!configuration_free(q, phase, contact)) {
      if (states_checked) *states_checked = checked;
      return false;
    }
  }
  if (states_checked) *states_checked = checked;
  return true;
}

}  // namespace pipegrasp::collision
