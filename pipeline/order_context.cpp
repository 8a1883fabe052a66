#include "order_context.hpp"

#include <unistd.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "export/program.hpp"

namespace pipegrasp::cli {

OrderContext load_order_context(const std::filesystem::path& file, const std::filesystem::path& root) {
  OrderContext context{parse::load_order(file, root), nullptr, nullptr, nullptr};
  context.cell = std::make_unique<collision::Cell>(
      collision::Cell::load(context.order.cell_file, context.order.allowed_root));
  kinematics::RobotLoadOptions options;
  options.allowed_root = context.order.allowed_root;
  options.world_T_mount = context.cell->robot_mount();
  context.robot = std::make_unique<kinematics::Robot>(kinematics::Robot::load(context.order.robot_file, options));
  for (std::size_t i = 0; i < context.order.export_formats.size(); ++i) {
    const exporter::ExportFormat* format = exporter::find_export_format(context.order.export_formats[i]);
    if (format == nullptr) continue;  // the report
    try {
      exporter::check_robot_runs(*context.robot, *format);
    } catch (const exporter::ExportError& e) {
      const frame::Origin& origin = context.order.export_origins[i];
      throw InputError(origin.where, origin.path, e.what());
    }
  }
  if (const auto& range = context.robot->gripper_pipe_range()) {
    std::ostringstream sections;
    bool any = false;
    for (const frame::Section& s : context.order.pipe.sections()) {
      any = any || range->holds(s.outer_diameter_m);
      sections << (sections.tellp() > 0 ? ", " : "") << s.id << " " << s.outer_diameter_m * 1000.0 << " mm";
    }
    if (!any) {
      std::ostringstream message;
      message << "no section fits the gripper of " << context.robot->name() << ", which closes on "
              << range->min_od_m * 1000.0 << " to " << range->max_od_m * 1000.0 << " mm OD (" << sections.str() << ")";
      throw InputError(context.order.sections_origin.where, context.order.sections_origin.path, message.str());
    }
  }
  context.problem = std::make_unique<evaluate::Problem>(context.order, *context.robot, *context.cell);
  collision::CollisionWorkspace collision(context.problem->collision_model());
  if (const auto contact = collision.fixed_body_contact()) {
    throw InputError(context.cell->robot_mount_location(), "robot_mount",
                     "the base of robot " + context.robot->name() + " collides with the cell in every configuration: " +
                         context.problem->collision_model().describe(*contact) +
                         "; move the mount, or allow the pair in allowed_collisions");
  }
  return context;
}

frame::GridGrasp parse_grasp_label(const std::string& text, const frame::PipeFrame& pipe,
                                   const frame::GraspGrid& grid, const std::string& option) {
  auto fail = [&](const std::string& message) -> frame::GridGrasp {
    throw InputError({"<command line>"}, option, message);
  };
  std::vector<std::string> parts;
  std::stringstream stream(text);
  for (std::string part; std::getline(stream, part, ':');) parts.push_back(part);
  if (parts.size() != 4) return fail("expected SECTION:LEN_MM:PHI_DEG:THETA_DEG such as S4:79:-155:180, got '" + text + "'");
  const int section = pipe.section_index(parts[0]);
  if (section < 0) return fail("no section '" + parts[0] + "' in the pipe");
  auto number = [&](const std::string& part, const char* what) {
    char* end = nullptr;
    const double value = std::strtod(part.c_str(), &end);
    if (part.empty() || *end != '\0' || !std::isfinite(value)) fail(std::string("expected a number for ") + what + ", got '" + part + "'");
    return value;
  };
  const double len_mm = number(parts[1], "len_mm"), phi_deg = number(parts[2], "phi_deg"),
               theta_deg = number(parts[3], "theta_deg");
  frame::GridGrasp g;
  g.section = section;
  const double len_steps = len_mm / grid.len_step_mm();
  g.len_index = static_cast<int>(std::lround(len_steps));
  if (std::fabs(len_steps - g.len_index) > 1e-9 || g.len_index < 0 || g.len_index >= grid.len_count(section)) {
    return fail("len " + parts[1] + " mm is not on the grid of section " + parts[0]);
  }
  const double phi_steps = (phi_deg + 180.0) / grid.phi_step_deg();
  g.phi_index = static_cast<int>(std::lround(phi_steps));
  if (std::fabs(phi_steps - g.phi_index) > 1e-9 || g.phi_index < 0 || g.phi_index >= grid.phi_count()) {
    return fail("phi " + parts[2] + " deg is not on the grid [-180, 180)");
  }
  if (theta_deg != 0 && theta_deg != 180) return fail("theta must be 0 or 180, got " + parts[3]);
  g.theta_index = theta_deg == 180 ? 1 : 0;
  return g;
}

void write_file_atomically(const std::filesystem::path& file, const std::string& contents) {
  std::filesystem::create_directories(file.parent_path());
  const std::filesystem::path temporary =
      file.parent_path() / ("." + file.filename().string() + ".tmp-" + std::to_string(::getpid()));
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    out << contents;
    out.flush();
    if (!out) throw std::runtime_error("cannot write " + temporary.string());
  }
  std::filesystem::rename(temporary, file);
}

}  // namespace pipegrasp::cli
