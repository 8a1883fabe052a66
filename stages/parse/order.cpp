#include "parse/order.hpp"

#include <cstdlib>

#include "core/pose.hpp"
#include "parse/ahp.hpp"
#include "core/safe_path.hpp"

namespace pipegrasp::parse {
namespace {

frame::Origin origin_of(const Field& field) { return {field.location(), field.path()}; }

frame::PipeFrame read_pipe(const Field& pipe) {
  frame::PipeSpec spec;
  spec.origin = origin_of(pipe);
  const Field materials = pipe["materials"];
  for (std::size_t i = 0; i < materials.size(); ++i) {
    const Field m = materials[i];
    spec.materials.push_back({m["name"].as_string(), m["density_kg_m3"].as_double(),
                              m["youngs_modulus_gpa"].as_double() * 1e9,
                              m["shear_modulus_gpa"].as_double() * 1e9});
    spec.material_origins.push_back(origin_of(m));
  }
  const Field nodes = pipe["nodes"];
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const Field n = nodes[i];
    spec.nodes.push_back({n["id"].as_string(), read_point_mm(n["xyz_mm"])});
    spec.node_origins.push_back(origin_of(n));
  }
  const Field sections = pipe["sections"];
  for (std::size_t i = 0; i < sections.size(); ++i) {
    const Field s = sections[i];
    spec.sections.push_back({s["id"].as_string(), s["from"].as_string(), s["to"].as_string(),
                             s["od_mm"].as_double() / 1000.0, s["id_mm"].as_double() / 1000.0,
                             s["material"].as_string(), origin_of(s)});
  }
  return frame::PipeFrame::build(spec);
}

double ahp_entry(const Field& entry) {
  if (scalar_kind(entry.node()) != ScalarKind::string) return entry.as_double();
  const std::string text = entry.as_string();
  const auto slash = text.find('/');
  const double numerator = std::strtod(text.substr(0, slash).c_str(), nullptr);
  const double denominator = std::strtod(text.substr(slash + 1).c_str(), nullptr);
  if (!(numerator > 0) || !(denominator > 0)) entry.fail("expected a positive fraction, got '" + text + "'");
  return numerator / denominator;
}

ObjectiveSettings read_objective(const Field& objective) {
  ObjectiveSettings settings;
  if (objective.has("weights")) {
    const Field w = objective["weights"];
    double sum = 0;
    for (const auto& item : w.node()) {
      const std::string key = item.first.Scalar();
      settings.named_weights.emplace_back(key, w[key].as_double());
      sum += settings.named_weights.back().second;
    }
    if (sum <= 0) w.fail("expected at least one positive weight");
  } else {
    const Field m = objective["ahp"];
    const auto n = static_cast<Eigen::Index>(m.size());
    Eigen::MatrixXd matrix(n, n);
    for (Eigen::Index r = 0; r < n; ++r) {
      const Field row = m[static_cast<std::size_t>(r)];
      if (static_cast<Eigen::Index>(row.size()) != n) row.fail("expected a row of " + std::to_string(n) + " entries");
      for (Eigen::Index c = 0; c < n; ++c) matrix(r, c) = ahp_entry(row[static_cast<std::size_t>(c)]);
    }
    AhpResult ahp;
    if (const std::string problem = ahp_weights(matrix, ahp); !problem.empty()) m.fail(problem);
    settings.ahp = matrix;
    settings.ahp_weights.assign(ahp.weights.data(), ahp.weights.data() + ahp.weights.size());
    settings.ahp_consistency_ratio = ahp.consistency_ratio;
  }
  return settings;
}

OptimiserSettings read_optimiser(const Field& o) {
  OptimiserSettings s;
  s.algorithm = o["algorithm"].as_string();
  s.strategy = o["strategy"].as_string();
  s.seed = static_cast<std::uint32_t>(o["seed"].as_int());
  s.max_iterations = static_cast<int>(o["max_iterations"].as_int());
  if (o.has("target_cost")) s.target_cost = o["target_cost"].as_double();
  const Field b = o["bees"];
  s.bees = {static_cast<int>(b["ns"].as_int()),  static_cast<int>(b["ne"].as_int()),
            static_cast<int>(b["nb"].as_int()),  static_cast<int>(b["nre"].as_int()),
            static_cast<int>(b["nrb"].as_int()), static_cast<int>(b["stlim"].as_int()),
            b["neighbourhood"].as_double(),      b["shrink"].as_double()};
  if (s.bees.ne > s.bees.nb) b["ne"].fail("expected ne <= nb (elite sites are among the best sites)");
  if (s.bees.nb > s.bees.ns) b["nb"].fail("expected nb <= ns");
  if (s.bees.ne * s.bees.nre + (s.bees.nb - s.bees.ne) * s.bees.nrb > s.bees.ns) {
    b.fail("expected ne*nre + (nb-ne)*nrb <= ns: every iteration evaluates ns grasps");
  }
  s.ga = {static_cast<int>(o["ga"]["population"].as_int()), o["ga"]["mutation_rate"].as_double()};
  s.pso = {static_cast<int>(o["pso"]["population"].as_int()), o["pso"]["connectivity"].as_double()};
  return s;
}

CarriageSettings read_carriage(const Field& c) {
  CarriageSettings s;
  if (c.has("locked_mm")) {
    s.locked_m = c["locked_mm"].as_double() / 1000.0;
    return s;
  }
  const Field free = c["free"];
  s.free = true;
  s.step_m = free["step_mm"].as_double() / 1000.0;
  s.metres_per_radian = free["metres_per_radian"].as_double();
  s.max_step_m = free["max_step_mm"].as_double() / 1000.0;
  return s;
}

}  // namespace

Order read_order(const Document& doc, const std::filesystem::path& allowed_root) {
  const Field root = root_field(doc);
  Order order{.id = root["id"].as_string(),
              .file = doc.file(),
              .allowed_root = allowed_root,
              .robot_file = resolve_reference(root["robot"], allowed_root),
              .cell_file = resolve_reference(root["cell"], allowed_root),
              .pipe = read_pipe(root["pipe"]),
              .trajectory = {},
              .grid = {root["grid"]["len_step_mm"].as_double(),
                       root["grid"]["phi_step_deg"].as_double()},
              .objective = read_objective(root["objective"]),
              .optimiser = read_optimiser(root["optimiser"]),
              .collision = {root["collision"]["safety_distance_mm"].as_double() / 1000.0,
                            deg_to_rad(root["collision"]["max_joint_step_deg"].as_double())},
              .fea = {root["fea"]["max_element_mm"].as_double() / 1000.0, root["fea"]["shear"].as_bool()},
              .approach = {root["approach"]["distance_mm"].as_double() / 1000.0,
                           root["approach"]["checked"].as_bool()},
              .carriage = read_carriage(root["carriage"]),
              .carriage_origin = {root["carriage"].location(), root["carriage"].path()},
              .export_formats = {},
              .export_origins = {},
              .sections_origin = {}};
  order.sections_origin = {root["pipe"]["sections"].location(), root["pipe"]["sections"].path()};
  const Field trajectory = root["trajectory"];
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    order.trajectory.push_back(read_pose(trajectory[i]));
  }
  const Field formats = root["export"];
  for (std::size_t i = 0; i < formats.size(); ++i) {
    const std::string format = formats[i].as_string();
    for (const auto& seen : order.export_formats) {
      if (seen == format) formats[i].fail("export format '" + format + "' is listed twice");
    }
    order.export_formats.push_back(format);
    order.export_origins.push_back({formats[i].location(), formats[i].path()});
  }
  return order;
}

Order load_order(const std::filesystem::path& file, const std::filesystem::path& explicit_root) {
  const Document doc = Document::load(file, "order");
  return read_order(doc, allowed_root_for(file, explicit_root));
}

}  // namespace pipegrasp::parse
