#include "kinematics/robot.hpp"

#include <console_bridge/console.h>
#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <fstream>
#include <iterator>
#include <mutex>
#include <optional>
#include <random>
#include <set>
#include <sstream>

#include "core/document.hpp"
#include "core/pose.hpp"
#include "core/safe_path.hpp"

namespace pipegrasp::kinematics {
namespace fs = std::filesystem;
namespace {

constexpr std::size_t kMaxUrdfBytes = 16u << 20;
constexpr double kConsistencyTolerance = 1e-9;  // m and rad
constexpr std::uint64_t kConsistencySeed = 0x5eed'0003'c0ffee11ULL;

// ----- small geometry helpers -----------------------------------------------------------------

Eigen::Isometry3d to_isometry(const urdf::Pose& pose) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() =
      Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z)
          .normalized()
          .toRotationMatrix();
  t.translation() << pose.position.x, pose.position.y, pose.position.z;
  return t;
}

// ±1, ±2, ±3 when `axis` is exactly ±x, ±y, ±z (URDF axes almost always are), else 0.
int axis_code(const Eigen::Vector3d& axis) {
  for (int k = 0; k < 3; ++k) {
    Eigen::Vector3d unit = Eigen::Vector3d::Zero();
    unit[k] = 1.0;
    if (axis == unit) return k + 1;
    if (axis == -unit) return -(k + 1);
  }
  return 0;
}

double rotation_angle(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle();
}

std::string format_joints(const Joints& q) {
  std::ostringstream s;
  s.precision(6);
  s << '[';
  for (std::size_t i = 0; i < q.size(); ++i) s << (i ? ", " : "") << q[i];
  s << ']';
  return s.str();
}

std::string ordinal(std::size_t index) {
  static const char* names[] = {"1st", "2nd", "3rd", "4th", "5th", "6th"};
  return names[index];
}

// ----- URDF reading ----------------------------------------------------------------------------

// Collects urdfdom's console_bridge messages so that they end up in the InputError instead of
// on stderr. console_bridge's handler is global, hence the lock.
class CapturingHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) messages.push_back(text);
  }
  std::vector<std::string> messages;
};

std::mutex& urdf_mutex() {
  static std::mutex mutex;
  return mutex;
}

struct UrdfText {
  std::string text;
  std::string display;  // path as shown in messages
};

// 1-based line of the first `name="…"` attribute naming `name`, or 0.
int line_of(const UrdfText& urdf, const std::string& name) {
  for (const char quote : {'"', '\''}) {
    const std::string needle = std::string("name=") + quote + name + quote;
    const auto at = urdf.text.find(needle);
    if (at != std::string::npos) {
      return 1 + static_cast<int>(std::count(urdf.text.begin(),
                                             urdf.text.begin() + static_cast<long>(at), '\n'));
    }
  }
  return 0;
}

[[noreturn]] void urdf_fail(const UrdfText& urdf, const std::string& element,
                            const std::string& message) {
  const int line = line_of(urdf, element);
  throw InputError({urdf.display, line, line > 0 ? 1 : 0}, "", message);
}

urdf::ModelInterfaceSharedPtr parse_urdf(const Field& reference, const fs::path& path,
                                         UrdfText& urdf) {
  std::error_code ec;
  const auto size = fs::file_size(path, ec);
  if (ec) reference.fail("cannot read URDF '" + path.string() + "': " + ec.message());
  if (size > kMaxUrdfBytes) {
    reference.fail("URDF '" + path.string() + "' is larger than 16 MiB");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) reference.fail("cannot open URDF '" + path.string() + "'");
  urdf.text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  urdf.display = path.string();
  if (urdf.text.find('\0') != std::string::npos) {
    reference.fail("URDF '" + path.string() + "' is not a text file");
  }

  std::lock_guard lock(urdf_mutex());
  CapturingHandler handler;
  console_bridge::useOutputHandler(&handler);
  urdf::ModelInterfaceSharedPtr model;
  std::string exception_text;
  try {
    model = urdf::parseURDF(urdf.text);
  } catch (const std::exception& e) {
    exception_text = e.what();
  }
  console_bridge::restorePreviousOutputHandler();
  if (!model) {
    std::string detail = exception_text;
    for (const auto& m : handler.messages) detail += (detail.empty() ? "" : "; ") + m;
    if (detail.empty()) detail = "urdfdom could not parse it";
    reference.fail("URDF '" + path.string() + "' is malformed: " + detail);
  }
  return model;
}

std::vector<CollisionPrimitive> link_collision(const UrdfText& urdf, const urdf::Link& link) {
  std::vector<CollisionPrimitive> result;
  const auto& array = link.collision_array;
  for (std::size_t i = 0; i < array.size(); ++i) {
    const urdf::Collision& c = *array[i];
    if (!c.geometry)
      urdf_fail(urdf, link.name, "link '" + link.name + "': collision without geometry");
    CollisionPrimitive prim;
    prim.name = link.name;
    if (!c.name.empty()) {
      prim.name += "/" + c.name;
    } else if (array.size() > 1) {
      prim.name += "#" + std::to_string(i);
    }
    prim.pose = to_isometry(c.origin);
    switch (c.geometry->type) {
      case urdf::Geometry::BOX: {
        const auto& box = static_cast<const urdf::Box&>(*c.geometry);
        prim.shape = CollisionPrimitive::Shape::box;
        prim.box_size << box.dim.x, box.dim.y, box.dim.z;
        if (!(prim.box_size.minCoeff() > 0.0)) {
          urdf_fail(urdf, link.name, "link '" + link.name + "': box sizes must be positive");
        }
        break;
      }
      case urdf::Geometry::CYLINDER: {
        const auto& cyl = static_cast<const urdf::Cylinder&>(*c.geometry);
        prim.shape = CollisionPrimitive::Shape::cylinder;
        prim.radius = cyl.radius;
        prim.length = cyl.length;
        if (!(prim.radius > 0.0 && prim.length > 0.0)) {
          urdf_fail(urdf, link.name,
                    "link '" + link.name + "': cylinder radius and length must be positive");
        }
        break;
      }
      case urdf::Geometry::SPHERE: {
        prim.shape = CollisionPrimitive::Shape::sphere;
        prim.radius = static_cast<const urdf::Sphere&>(*c.geometry).radius;
        if (!(prim.radius > 0.0)) {
          urdf_fail(urdf, link.name, "link '" + link.name + "': sphere radius must be positive");
        }
        break;
      }
      default:
        urdf_fail(urdf, link.name,
                  "link '" + link.name +
                      "': collision geometry is a mesh; pipegrasp needs primitives (box, "
                      "cylinder, sphere)");
    }
    result.push_back(std::move(prim));
  }
  return result;
}

std::string joint_type_name(int type) {
  switch (type) {
    case urdf::Joint::CONTINUOUS:
      return "continuous";
    case urdf::Joint::PRISMATIC:
      return "prismatic";
    case urdf::Joint::FLOATING:
      return "floating";
    case urdf::Joint::PLANAR:
      return "planar";
    default:
      return "unknown";
  }
}

// ----- robot file fields -----------------------------------------------------------------------

CollisionPrimitive read_primitive(const Field& f) {
  CollisionPrimitive prim;
  prim.name = f["name"].as_string();
  prim.pose = read_pose(f["pose"]);
  if (f.has("box")) {
    prim.shape = CollisionPrimitive::Shape::box;
    prim.box_size = read_point_mm(f["box"]["size_mm"]);
  } else if (f.has("cylinder")) {
    prim.shape = CollisionPrimitive::Shape::cylinder;
    prim.radius = f["cylinder"]["radius_mm"].as_double() / 1000.0;
    prim.length = f["cylinder"]["length_mm"].as_double() / 1000.0;
  } else {
    prim.shape = CollisionPrimitive::Shape::sphere;
    prim.radius = f["sphere"]["radius_mm"].as_double() / 1000.0;
  }
  return prim;
}

void read_signs_offsets(const Field& f, std::array<double, kArmJoints>& sign,
                        std::array<double, kArmJoints>& offset) {
  for (std::size_t index = 0; index < kArmJoints; ++index) {
    sign[index] = static_cast<double>(f["joint_signs"][index].as_int());
    offset[index] = deg_to_rad(f["joint_offsets_deg"][index].as_double());
  }
}

AnalyticModel read_model(const Field& ik) {
  const std::string kind = ik["model"].as_string();
  const auto mm = [](const Field& f, const char* key) { return f[key].as_double() / 1000.0; };
  if (kind == "opw") {
    if (!ik.has("opw")) ik.fail("model opw needs an 'opw' parameter block");
    if (ik.has("ur")) ik["ur"].fail("model is opw: remove the 'ur' block");
    const Field p = ik["opw"];
    OpwModel m;
    m.geometry = {mm(p, "a1_mm"), mm(p, "a2_mm"), mm(p, "b_mm"), mm(p, "c1_mm"),
                  mm(p, "c2_mm"), mm(p, "c3_mm"), mm(p, "c4_mm")};
    if (!(m.geometry.c2 > 0.0)) p["c2_mm"].fail("the upper arm length c2 must be positive");
    if (!(m.geometry.c3 > 0.0)) p["c3_mm"].fail("the forearm length c3 must be positive");
    read_signs_offsets(ik, m.sign, m.offset);
    return m;
  }
  if (kind == "ur") {
    if (!ik.has("ur")) ik.fail("model ur needs a 'ur' parameter block");
    if (ik.has("opw")) ik["opw"].fail("model is ur: remove the 'opw' block");
    const Field p = ik["ur"];
    UrModel m;
    m.geometry = {mm(p, "d1_mm"), mm(p, "a2_mm"), mm(p, "a3_mm"),
                  mm(p, "d4_mm"), mm(p, "d5_mm"), mm(p, "d6_mm")};
    if (m.geometry.a2 == 0.0) p["a2_mm"].fail("a2 must not be 0");
    if (m.geometry.a3 == 0.0) p["a3_mm"].fail("a3 must not be 0");
    if (m.geometry.d6 == 0.0) p["d6_mm"].fail("d6 must not be 0");
    read_signs_offsets(ik, m.sign, m.offset);
    return m;
  }
  ik["model"].fail("expected one of opw, ur, got '" + kind + "'");
}

ControllerConvention read_controller(const Field& c) {
  ControllerConvention conv;
  const Field vendor = c["vendor"];
  const std::string name = vendor.as_string();
  if (name == "abb") {
    conv.vendor = ControllerConvention::Vendor::abb;
  } else if (name == "kuka") {
    conv.vendor = ControllerConvention::Vendor::kuka;
  } else if (name == "ur") {
    conv.vendor = ControllerConvention::Vendor::ur;
  } else {
    vendor.fail("expected one of abb, kuka, ur, got '" + name + "'");
  }
  read_signs_offsets(c, conv.sign, conv.offset);
  conv.gripper_output = static_cast<int>(c["gripper_output"].as_int());
  conv.gripper_signal = c.has("gripper_signal") ? c["gripper_signal"].as_string()
                                                : "doGripper" + std::to_string(conv.gripper_output);
  return conv;
}

// Spatial twist (ω, v at the base origin) of joint i at q, by central differences of `fk`.
template <typename Fk>
Eigen::Matrix<double, 6, 1> numeric_twist(const Fk& fk, Joints q, std::size_t index) {
  constexpr double h = 1e-6;
  const double q0 = q[index];
  q[index] = q0 + h;
  const Eigen::Isometry3d plus = fk(q);
  q[index] = q0 - h;
  const Eigen::Isometry3d minus = fk(q);
  q[index] = q0;
  const Eigen::Isometry3d mid = fk(q);
  const Eigen::Matrix3d dr = (plus.linear() - minus.linear()) / (2 * h);
  const Eigen::Vector3d dp = (plus.translation() - minus.translation()) / (2 * h);
  const Eigen::Matrix3d w = dr * mid.linear().transpose();
  const Eigen::Vector3d omega(w(2, 1), w(0, 2), w(1, 0));
  Eigen::Matrix<double, 6, 1> twist;
  twist << omega, dp - omega.cross(mid.translation());
  return twist;
}

// One joint's sign and offset that make the analytic model reproduce the chain: the usual
// mistake in a robot file. An offset wrong at joint j leaves the axes of joints 1..j where they
// were and moves those after it, so the first axis that differs is not the joint to fix; this
// tests the hypothesis itself instead. `chain` and the model are compared at the TCP.
struct ConventionFix {
  int joint = -1;
  double sign = 1;    ///< the model's sign that fits
  double offset = 0;  ///< the model's offset that fits (rad, in (−π, π])
};

template <typename Chain>
std::optional<ConventionFix> find_convention_fix(const AnalyticModel& model, const Chain& chain,
                                                 const Eigen::Isometry3d& flange_T_tcp,
                                                 const std::vector<Joints>& configurations) {
  constexpr double kTolerance = 1e-8;  // the fit's own precision is about 1e-12
  const auto distance = [&](const AnalyticModel& m, const Joints& q) {
    const Eigen::Isometry3d a = chain(q), b = analytic_forward(m, q.arm()) * flange_T_tcp;
    return (a.translation() - b.translation()).norm() + rotation_angle(a.linear(), b.linear());
  };
  // Sets the sign or offset of joint `index` of whichever family m holds.
  const auto set_sign = [](AnalyticModel& m, std::size_t index, double sign) {
    std::visit([&](auto& arm) { arm.sign[index] = sign; }, m);
  };
  const auto set_offset = [](AnalyticModel& m, std::size_t index, double offset) {
    std::visit([&](auto& arm) { arm.offset[index] = offset; }, m);
  };
  const Joints& q = configurations.front();
  for (int j = 0; j < static_cast<int>(kArmJoints); ++j) {
    const auto index = static_cast<std::size_t>(j);
    const double given = model_signs(model)[index];
    for (const double sign : {given, -given}) {
      AnalyticModel m = model;
      set_sign(m, index, sign);
      const auto at = [&](double offset) {
        set_offset(m, index, offset);
        return distance(m, q);
      };
      // A coarse scan, then golden sections around its three lowest local minima.
      constexpr int kSteps = 720;
      constexpr double kStep = 2 * kPi / kSteps;
      std::vector<double> scan(kSteps);
      for (int k = 0; k < kSteps; ++k) scan[static_cast<std::size_t>(k)] = at(-kPi + k * kStep);
      std::vector<int> minima;
      for (int k = 0; k < kSteps; ++k) {
        const double here = scan[static_cast<std::size_t>(k)];
        if (here <= scan[static_cast<std::size_t>((k + kSteps - 1) % kSteps)] &&
            here <= scan[static_cast<std::size_t>((k + 1) % kSteps)]) {
          minima.push_back(k);
        }
      }
      std::sort(minima.begin(), minima.end(), [&](int a, int b) {
        return scan[static_cast<std::size_t>(a)] < scan[static_cast<std::size_t>(b)];
      });
      if (minima.size() > 3) minima.resize(3);
      for (const int k : minima) {
        double lo = -kPi + (k - 1) * kStep, hi = -kPi + (k + 1) * kStep;
        constexpr double kGolden = 0.6180339887498949;
        for (int iteration = 0; iteration < 80; ++iteration) {
          const double a = hi - kGolden * (hi - lo), b = lo + kGolden * (hi - lo);
          if (at(a) < at(b)) hi = b;
          else lo = a;
        }
        const double offset = std::remainder(0.5 * (lo + hi), 2 * kPi);
        set_offset(m, index, offset);
        const bool fits = std::all_of(configurations.begin(), configurations.end(),
                                      [&](const Joints& x) { return distance(m, x) <= kTolerance; });
        if (fits) return ConventionFix{j, sign, offset};
      }
    }
  }
  return std::nullopt;
}

std::string format_degrees(double rad) {
  double deg = std::round(rad_to_deg(rad) * 1e6) / 1e6;
  if (deg == 0) deg = 0;  // no "-0"
  std::ostringstream s;
  s.precision(10);
  s << deg;
  return s.str();
}

}  // namespace

// ----- loading -----------------------------------------------------------------------------------

Robot Robot::load(const fs::path& file, const RobotLoadOptions& options) {
  const Document doc = Document::load(file, "robot");
  const Field root = root_field(doc);
  Robot robot;
  robot.name_ = root["name"].as_string();
  robot.file_ = file;
  robot.world_T_mount_ = options.world_T_mount;

  const Field urdf_field = root["urdf"];
  robot.urdf_file_ = resolve_reference(urdf_field, allowed_root_for(file, options.allowed_root));
  UrdfText urdf;
  const urdf::ModelInterfaceSharedPtr model = parse_urdf(urdf_field, robot.urdf_file_, urdf);

  const Field base_field = root["base_link"], tip_field = root["tip_link"];
  const std::string base_name = base_field.as_string(), tip_name = tip_field.as_string();
  std::vector<std::string> link_names;
  for (const auto& [name, link] : model->links_) link_names.push_back(name);
  const auto known_links = [&] {
    std::string list;
    for (const auto& n : link_names) list += (list.empty() ? "" : ", ") + n;
    return list;
  };
  urdf::LinkConstSharedPtr base = model->getLink(base_name), tip = model->getLink(tip_name);
  if (!base)
    base_field.fail("no link '" + base_name + "' in " + urdf.display + " (links: " + known_links() +
                    ")");
  if (!tip)
    tip_field.fail("no link '" + tip_name + "' in " + urdf.display + " (links: " + known_links() +
                   ")");

  // Walk up from the tip: in a URDF tree the path to the base is unique if it exists.
  std::vector<urdf::LinkConstSharedPtr> chain_links{tip};
  std::vector<urdf::JointConstSharedPtr> chain_joints;
  for (urdf::LinkConstSharedPtr link = tip; link->name != base_name;) {
    const urdf::JointConstSharedPtr joint = link->parent_joint;
    urdf::LinkConstSharedPtr parent = link->getParent();
    if (!joint || !parent) {
      tip_field.fail("link '" + tip_name + "' is not below base link '" + base_name + "' in " +
                     urdf.display + ": there is no serial chain from base to tip");
    }
    chain_joints.push_back(joint);
    chain_links.push_back(parent);
    link = parent;
  }
  std::reverse(chain_links.begin(), chain_links.end());
  std::reverse(chain_joints.begin(), chain_joints.end());

  int moving = 0;
  for (const auto& joint : chain_joints) {
    Step step;
    step.origin = to_isometry(joint->parent_to_joint_origin_transform);
    step.pure_translation = step.origin.linear() == Eigen::Matrix3d::Identity();
    if (joint->mimic)
      urdf_fail(
          urdf, joint->name,
          "joint '" + joint->name + "' is a mimic joint; the chain needs six independent joints");
    if (joint->type == urdf::Joint::REVOLUTE) {
      if (moving == static_cast<int>(kArmJoints)) {
        urdf_fail(urdf, joint->name,
                  "the chain " + base_name + " → " + tip_name +
                      " has more than six moving joints; pipegrasp needs a 6-axis arm");
      }
      const Eigen::Vector3d axis(joint->axis.x, joint->axis.y, joint->axis.z);
      if (!(axis.norm() > 1e-9))
        urdf_fail(urdf, joint->name, "joint '" + joint->name + "' has a zero axis");
      step.axis = axis.normalized();
      step.axis_code = axis_code(step.axis);
      step.joint = moving;
      if (!joint->limits)
        urdf_fail(urdf, joint->name, "joint '" + joint->name + "' has no <limit>");
      JointInfo info{joint->name,
                     {joint->limits->lower, joint->limits->upper, joint->limits->velocity}};
      if (!(info.limit.upper > info.limit.lower)) {
        std::ostringstream m;
        m << "joint '" << joint->name << "' has an empty or negative range: lower "
          << info.limit.lower << " rad, upper " << info.limit.upper << " rad";
        urdf_fail(urdf, joint->name, m.str());
      }
      if (info.limit.upper - info.limit.lower > 3.0 * kTwoPi) {
        urdf_fail(urdf, joint->name,
                  "joint '" + joint->name + "' has a range wider than 6π (three turns)");
      }
      if (!(info.limit.max_velocity > 0.0)) {
        urdf_fail(urdf, joint->name, "joint '" + joint->name + "' needs a positive velocity limit");
      }
      robot.joints_.push_back(std::move(info));
      ++moving;
    } else if (joint->type != urdf::Joint::FIXED) {
      urdf_fail(urdf, joint->name,
                "joint '" + joint->name + "' is " + joint_type_name(joint->type) +
                    "; the chain may hold only revolute joints (with limits) and fixed joints");
    }
    robot.steps_.push_back(step);
  }
  if (moving != static_cast<int>(kArmJoints)) {
    tip_field.fail("the chain " + base_name + " → " + tip_name + " in " + urdf.display + " has " +
                   std::to_string(moving) + " moving joints; pipegrasp needs a 6-axis arm");
  }

  std::set<std::string> names;
  int last_joint = -1;
  for (std::size_t k = 0; k < chain_links.size(); ++k) {
    if (k > 0 && robot.steps_[k - 1].joint >= 0) last_joint = robot.steps_[k - 1].joint;
    LinkInfo info{chain_links[k]->name, link_collision(urdf, *chain_links[k]), last_joint};
    for (const auto& p : info.collision) names.insert(p.name);
    robot.links_.push_back(std::move(info));
  }

  robot.mounting_ = read_pose(root["mounting"]);
  robot.flange_T_tcp_ = read_pose(root["flange_to_tcp"]);
  const Field shapes = root["gripper"]["collision"];
  for (std::size_t i = 0; i < shapes.size(); ++i) {
    CollisionPrimitive prim = read_primitive(shapes[i]);
    if (!names.insert(prim.name).second) {
      shapes[i]["name"].fail("the name '" + prim.name +
                             "' is already used by another collision shape");
    }
    robot.gripper_.push_back(std::move(prim));
  }
  if (root["gripper"].has("pipe_od_mm")) {
    const Field range = root["gripper"]["pipe_od_mm"];
    const PipeRange r{range["min"].as_double() / 1000.0, range["max"].as_double() / 1000.0};
    if (!(r.max_od_m >= r.min_od_m)) range["max"].fail("expected max >= min");
    robot.gripper_range_ = r;
  }
  if (root.has("self_collision")) {
    const Field disabled = root["self_collision"]["disabled"];
    auto& pairs = robot.self_collision_disabled_.emplace();
    for (std::size_t i = 0; i < disabled.size(); ++i) {
      const Field links = disabled[i]["links"];
      for (std::size_t k = 0; k < 2; ++k) {
        const std::string name = links[k].as_string();
        const auto named = [&](const auto& body) { return body.name == name; };
        if (name != "gripper" && std::none_of(robot.gripper_.begin(), robot.gripper_.end(), named) &&
            std::none_of(robot.links_.begin(), robot.links_.end(), named)) {
          links[k].fail("'" + name + "' is neither a link of the chain " + base_name + " → " +
                        tip_name + ", a gripper part nor 'gripper'");
        }
      }
      if (links[0].as_string() == links[1].as_string())
        links[1].fail("expected two different bodies; a body is never checked against itself");
      pairs.push_back({links[0].as_string(), links[1].as_string(), disabled[i]["reason"].as_string()});
    }
  }
  robot.gripper_load_.mass_kg = root["gripper"]["mass_kg"].as_double();
  robot.gripper_load_.cog_flange_m = read_point_mm(root["gripper"]["cog_mm"]);
  robot.model_ = read_model(root["ik"]);
  robot.controller_ = read_controller(root["controller"]);
  robot.rebuild_fast_path();
  if (root.has("home_deg")) {
    const Field home = root["home_deg"];
    Joints q = robot.zero_configuration();
    for (std::size_t i = 0; i < kArmJoints; ++i) q[i] = deg_to_rad(home[i].as_double());
    for (std::size_t i = 0; i < kArmJoints; ++i) {
      const JointLimit& lim = robot.joints_[i].limit;
      if (!(q[i] >= lim.lower && q[i] <= lim.upper))
        home[i].fail("joint '" + robot.joints_[i].name + "' of the home pose is outside its URDF limits");
    }
    robot.home_ = q;
  }

  // The analytic model must be the URDF chain: sample configurations across the joint ranges.
  const Field ik_field = root["ik"];
  std::mt19937_64 rng(kConsistencySeed);
  const int samples = std::max(200, options.consistency_samples);
  for (int s = 0; s < samples; ++s) {
    Joints q = robot.zero_configuration();
    for (std::size_t i = 0; s > 0 && i < kArmJoints; ++i) {  // sample 0 is the zero configuration
      const JointLimit& lim = robot.joints_[i].limit;
      q[i] = std::uniform_real_distribution<double>(lim.lower, lim.upper)(rng);
    }
    const Eigen::Isometry3d chain = robot.chain_pose(q) * robot.flange_T_tcp_;
    const Eigen::Isometry3d analytic = analytic_forward(robot.model_, q.arm()) * robot.flange_T_tcp_;
    const double dp = (chain.translation() - analytic.translation()).norm();
    const double dr = rotation_angle(chain.linear(), analytic.linear());
    if (dp <= kConsistencyTolerance && dr <= kConsistencyTolerance) continue;

    const auto chain_fk = [&](const Joints& x) { return robot.chain_pose(x); };
    const auto model_fk = [&](const Joints& x) { return analytic_forward(robot.model_, x.arm()); };
    std::string where = "the fixed transform to tip link '" + tip_name + "' (c4 / flange)";
    // Field holds a YAML::Node, whose assignment would write into the document: emplaced, not assigned.
    std::optional<Field> at;
    // First the mistake a file usually makes, one joint's sign or offset, named with the value
    // that fits; failing that, the first joint whose axis differs.
    std::vector<Joints> configurations{q};
    std::mt19937_64 check_rng(kConsistencySeed + 1);
    for (int c = 0; c < 32; ++c) {
      Joints x = robot.zero_configuration();
      for (std::size_t i = 0; i < kArmJoints; ++i) {
        const JointLimit& lim = robot.joints_[i].limit;
        x[i] = std::uniform_real_distribution<double>(lim.lower, lim.upper)(check_rng);
      }
      configurations.push_back(x);
    }
    const auto tcp_chain = [&](const Joints& x) { return robot.chain_pose(x) * robot.flange_T_tcp_; };
    if (const auto fix = find_convention_fix(robot.model_, tcp_chain, robot.flange_T_tcp_, configurations)) {
      const auto j = static_cast<std::size_t>(fix->joint);
      where = "joint '" + robot.joints_[j].name + "' (" + ordinal(j) + " joint): ";
      const bool reversed = fix->sign != model_signs(robot.model_)[j];
      const bool moved = std::fabs(std::remainder(fix->offset - model_offsets(robot.model_)[j], 2 * kPi)) > 1e-9;
      const std::string index = "[" + std::to_string(j) + "]";
      const std::string sign_text = fix->sign > 0 ? "1" : "-1";
      if (reversed) {
        at.emplace(ik_field["joint_signs"][j]);
        where += "its direction is reversed: joint_signs" + index + " should be " + sign_text;
        if (moved) where += " and joint_offsets_deg" + index + " " + format_degrees(fix->offset);
      } else {
        at.emplace(ik_field["joint_offsets_deg"][j]);
        where += "its zero differs: joint_offsets_deg" + index + " should be " + format_degrees(fix->offset) +
                 ", not " + format_degrees(model_offsets(robot.model_)[j]);
      }
    } else {
      for (std::size_t i = 0; i < kArmJoints; ++i) {
        const auto difference =
            (numeric_twist(chain_fk, q, i) - numeric_twist(model_fk, q, i)).norm();
        if (difference > 1e-6) {
          where = "joint '" + robot.joints_[i].name + "' (" + ordinal(i) + " joint): its axis differs";
          break;
        }
      }
    }
    std::ostringstream m;
    m.precision(3);
    m << "the " << ik_field["model"].as_string() << " model disagrees with the URDF chain of "
      << urdf.display << " first at " << where << "; at q = " << format_joints(q)
      << " rad the TCP differs by " << std::scientific << dp << " m and " << dr
      << " rad (allowed 1e-9); check the parameters, joint_signs and joint_offsets_deg";
    (at ? *at : ik_field).fail(m.str());
  }
  return robot;
}

Robot Robot::placed_at(const Eigen::Isometry3d& world_T_mount) const {
  Robot copy = *this;
  copy.world_T_mount_ = world_T_mount;
  copy.rebuild_fast_path();
  return copy;
}

Robot Robot::on_rail(const LinearAxis& axis) const {
  assert(!rail_ && joints_.size() == kArmJoints);
  Robot copy = *this;
  copy.rail_ = axis;
  copy.joints_.push_back(JointInfo{axis.name, axis.limit});
  if (copy.home_) {
    Joints home(copy.joints_.size());
    std::copy(home_->begin(), home_->end(), home.begin());
    home[kArmJoints] = std::clamp(0.0, axis.limit.lower, axis.limit.upper);
    copy.home_ = home;
  }
  return copy;
}

void Robot::rebuild_fast_path() {
  world_T_base_ = world_T_mount_ * mounting_;
  Eigen::Isometry3d pending = Eigen::Isometry3d::Identity();
  int j = 0;
  for (const Step& step : steps_) {
    pending = pending * step.origin;
    if (step.joint < 0) continue;
    Step folded = step;
    folded.origin = pending;
    folded.pure_translation = pending.linear() == Eigen::Matrix3d::Identity();
    if (j == 0) base_T_joint0_ = pending;
    moving_[static_cast<std::size_t>(j++)] = folded;
    pending = Eigen::Isometry3d::Identity();
  }
  last_T_flange_ = pending;
  last_T_tcp_ = pending * flange_T_tcp_;
  reach_bound_m_ = last_T_tcp_.translation().norm();
  for (std::size_t i = 1; i < kArmJoints; ++i) reach_bound_m_ += moving_[i].origin.translation().norm();
  world_T_joint0_ = world_T_base_ * base_T_joint0_;
  base_T_world_ = world_T_base_.inverse(Eigen::Isometry);
  tcp_T_flange_ = flange_T_tcp_.inverse(Eigen::Isometry);
}

// ----- queries -----------------------------------------------------------------------------------

bool Robot::within_limits(const Joints& q) const noexcept {
  for (std::size_t i = 0; i < joints_.size(); ++i) {
    if (!(q[i] >= joints_[i].limit.lower && q[i] <= joints_[i].limit.upper)) return false;
  }
  return true;
}

void Robot::rotate_columns(Eigen::Matrix3d& r, const Step& step, double angle) noexcept {
  if (step.axis_code == 0) {
    r = r * Eigen::AngleAxisd(angle, step.axis).toRotationMatrix();
    return;
  }
  const double a = step.axis_code > 0 ? angle : -angle;
  const double c = std::cos(a), s = std::sin(a);
  const int k = std::abs(step.axis_code) - 1;
  const int i = (k + 1) % 3, j = (k + 2) % 3;  // Rot_k maps e_i → c e_i + s e_j
  const Eigen::Vector3d ci = r.col(i), cj = r.col(j);
  r.col(i) = c * ci + s * cj;
  r.col(j) = c * cj - s * ci;
}

void Robot::compose(Eigen::Matrix3d& r, Eigen::Vector3d& p, const Step& step) noexcept {
  p += r * step.origin.translation();
  if (!step.pure_translation) r = r * step.origin.linear();
}

template <bool kWithJacobian>
Eigen::Isometry3d Robot::evaluate(const Joints& q, const Eigen::Isometry3d& start_T_joint0,
                                  const Eigen::Isometry3d& last_T_end,
                                  Jacobian* jacobian) const noexcept {
  Eigen::Matrix3d r = start_T_joint0.linear();
  Eigen::Vector3d p = start_T_joint0.translation();
  [[maybe_unused]] Eigen::Vector3d axes[kArmJoints], points[kArmJoints];
  for (std::size_t i = 0; i < kArmJoints; ++i) {
    const Step& step = moving_[i];
    if (i > 0) compose(r, p, step);
    if constexpr (kWithJacobian) {
      axes[i] = step.axis_code == 0 ? Eigen::Vector3d(r * step.axis)
                                    : Eigen::Vector3d(r.col(std::abs(step.axis_code) - 1) *
                                                      (step.axis_code > 0 ? 1.0 : -1.0));
      points[i] = p;
    }
    rotate_columns(r, step, q[i]);
  }
  Eigen::Isometry3d end = Eigen::Isometry3d::Identity();
  end.translation() = p + r * last_T_end.translation();
  end.linear() = r * last_T_end.linear();
  if constexpr (kWithJacobian) {
    for (std::size_t i = 0; i < kArmJoints; ++i) {
      const auto column = static_cast<Eigen::Index>(i);
      jacobian->template block<3, 1>(0, column) = axes[i].cross(end.translation() - points[i]);
      jacobian->template block<3, 1>(3, column) = axes[i];
    }
  }
  return end;
}

Eigen::Isometry3d Robot::world_T_joint0(const Joints& q) const noexcept {
  if (!rail_) return world_T_joint0_;
  Eigen::Isometry3d start = world_T_joint0_;
  start.translation() += rail_->direction * q[kArmJoints];
  return start;
}

Eigen::Isometry3d Robot::tcp_pose(const Joints& q) const noexcept {
  return evaluate<false>(q, world_T_joint0(q), last_T_tcp_, nullptr);
}

Eigen::Isometry3d Robot::flange_pose(const Joints& q) const noexcept {
  return evaluate<false>(q, world_T_joint0(q), last_T_flange_, nullptr);
}

Eigen::Isometry3d Robot::chain_pose(const Joints& q) const noexcept {
  return evaluate<false>(q, base_T_joint0_, last_T_flange_, nullptr);
}

void Robot::jacobian(const Joints& q, Jacobian& out) const noexcept {
  evaluate<true>(q, world_T_joint0(q), last_T_tcp_, &out);
}

Eigen::Isometry3d Robot::tcp_pose_and_jacobian(const Joints& q, Jacobian& out) const noexcept {
  return evaluate<true>(q, world_T_joint0(q), last_T_tcp_, &out);
}

void Robot::link_poses(const Joints& q, std::span<Eigen::Isometry3d> out) const noexcept {
  if (out.empty() || links_.empty()) return;
  Eigen::Matrix3d r = world_T_base_.linear();
  Eigen::Vector3d p = world_T_base_.translation();
  if (rail_) p += rail_->direction * q[kArmJoints];
  const std::size_t n = std::min(out.size(), links_.size());
  out[0].linear() = r;
  out[0].translation() = p;
  out[0].makeAffine();
  for (std::size_t k = 1; k < n; ++k) {
    const Step& step = steps_[k - 1];
    compose(r, p, step);
    if (step.joint >= 0) rotate_columns(r, step, q[static_cast<std::size_t>(step.joint)]);
    out[k].linear() = r;
    out[k].translation() = p;
    out[k].makeAffine();
  }
}

}  // namespace pipegrasp::kinematics
