#include "order_context.hpp"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <sstream>
#include <vector>

#include "core/document.hpp"

#include "export/program.hpp"

namespace pipegrasp::cli {
namespace {

namespace fs = std::filesystem;

// Rethrows `error`, met while reading the file that `field` of `order` names, at that field
// when the file is not a document of the expected kind at all.
[[noreturn]] void rethrow_at_reference(const parse::Order& order, const char* field, const char* kind,
                                       const InputError& error) {
  if (error.scope() == InputError::Scope::value) throw error;
  SourceLocation where{order.file.string()};
  std::string named;
  try {
    // The order was read a moment ago; read again only on this path, for the field's position.
    const Document doc = Document::load(order.file, "order");
    const Field reference = root_field(doc)[field];
    where = reference.location();
    named = reference.as_string();
  } catch (const InputError&) {
  }
  throw InputError(where, field, "expected a " + std::string(kind) + " file, but '" + named +
                                     "' is not one: " + error.what());
}

const std::string& host_name() {
  static const std::string name = [] {
    char buffer[256] = {};
    if (::gethostname(buffer, sizeof buffer - 1) != 0 || buffer[0] == '\0') return std::string("host");
    std::string text = buffer;
    for (char& c : text) {
      if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '_') c = '_';
    }
    return text;
  }();
  return name;
}

std::string temporary_suffix(long pid) { return ".tmp-" + host_name() + "-" + std::to_string(pid); }

fs::path temporary_for(const fs::path& file) {
  return file.parent_path() / ("." + file.filename().string() + temporary_suffix(::getpid()));
}

std::string system_error(int error) { return std::strerror(error); }

// Writes all of `data` to `fd`; false with errno set on failure.
bool write_all(int fd, const char* data, std::size_t size) {
  while (size > 0) {
    const ssize_t written = ::write(fd, data, size);
    if (written < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    data += written;
    size -= static_cast<std::size_t>(written);
  }
  return true;
}

}  // namespace

collision::Cell load_order_cell(const parse::Order& order) {
  try {
    return collision::Cell::load(order.cell_file, order.allowed_root);
  } catch (const InputError& e) {
    rethrow_at_reference(order, "cell", "cell", e);
  }
}

kinematics::Robot load_order_robot(const parse::Order& order, const collision::Cell& cell) {
  kinematics::RobotLoadOptions options;
  options.allowed_root = order.allowed_root;
  options.world_T_mount = cell.robot_mount();
  try {
    return kinematics::Robot::load(order.robot_file, options);
  } catch (const InputError& e) {
    rethrow_at_reference(order, "robot", "robot", e);
  }
}

OrderContext load_order_context(const std::filesystem::path& file, const std::filesystem::path& root) {
  OrderContext context{parse::load_order(file, root), nullptr, nullptr, nullptr};
  context.cell = std::make_unique<collision::Cell>(load_order_cell(context.order));
  context.robot = std::make_unique<kinematics::Robot>(load_order_robot(context.order, *context.cell));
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
  const parse::CarriageSettings& carriage = context.order.carriage;
  const frame::Origin& carriage_at = context.order.carriage_origin;
  if (const auto& rail = context.cell->rail()) {
    if (!carriage.free && !(carriage.locked_m >= rail->lower_m && carriage.locked_m <= rail->upper_m)) {
      std::ostringstream message;
      message << "the carriage is locked at " << carriage.locked_m * 1000.0 << " mm, outside the travel ["
              << rail->lower_m * 1000.0 << ", " << rail->upper_m * 1000.0 << "] mm of the rail of cell "
              << context.cell->id();
      throw InputError(carriage_at.where, carriage_at.path, message.str());
    }
    for (std::size_t i = 0; i < context.order.export_formats.size() && carriage.free; ++i) {
      if (context.order.export_formats[i] != "urscript") continue;
      const frame::Origin& origin = context.order.export_origins[i];
      throw InputError(origin.where, origin.path,
                       "urscript cannot carry a free carriage: a UR controller drives no rail; lock the carriage "
                       "(carriage: {locked_mm: …}) or export another format");
    }
  } else if (carriage.free || carriage.locked_m != 0) {
    throw InputError(carriage_at.where, carriage_at.path,
                     "cell " + context.cell->id() + " has no rail, so its robot's mount cannot travel; leave carriage out");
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

void check_output_directory(const fs::path& dir, const std::string& option) {
  const auto refuse = [&](const std::string& why) { throw InputError({dir.string()}, option, why); };
  std::error_code ec;
  const auto status = fs::status(dir, ec);
  if (fs::exists(status) && !fs::is_directory(status)) refuse("is a file, not a directory");
  // The first ancestor that does not exist: what this check creates, and removes on failure.
  fs::path created;
  for (fs::path p = fs::absolute(dir, ec); !p.empty() && !fs::exists(p, ec); p = p.parent_path()) {
    created = p;
    if (p == p.root_path()) break;
  }
  const auto fail = [&](const std::string& why) {
    if (!created.empty()) fs::remove_all(created, ec);
    refuse(why);
  };
  fs::create_directories(dir, ec);
  if (ec) fail("cannot create the output directory: " + ec.message());
  // Permissions, a read-only mount and a full disk all show on a real write (as root, only the
  // last two do).
  const fs::path probe = temporary_for(dir / ".pipegrasp-probe");
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd < 0) fail("cannot write in the output directory: " + system_error(errno));
  const std::vector<char> block(64 * 1024, '\0');
  bool ok = write_all(fd, block.data(), block.size()) && ::fdatasync(fd) == 0;
  const int error = errno;
  ok = ::close(fd) == 0 && ok;
  ::unlink(probe.c_str());
  if (!ok) {
    fail(error == ENOSPC || error == EDQUOT ? "the output directory's file system is full (" + system_error(error) + ")"
                                            : "cannot write in the output directory: " + system_error(error));
  }
}

void write_file_atomically(const fs::path& file, const std::string& contents) {
  std::error_code ec;
  if (file.has_parent_path()) {
    fs::create_directories(file.parent_path(), ec);
    if (ec) throw std::runtime_error("cannot create directory " + file.parent_path().string() + ": " + ec.message());
  }
  const fs::path temporary = temporary_for(file);
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error("cannot write " + file.string() + ": " + system_error(errno));
  // Data reaches the disk before the rename makes it visible, so that after a crash the name
  // holds either the old file or the whole new one.
  bool ok = write_all(fd, contents.data(), contents.size()) && ::fdatasync(fd) == 0;
  int error = errno;
  if (::close(fd) != 0 && ok) {
    ok = false;
    error = errno;
  }
  if (ok && ::rename(temporary.c_str(), file.c_str()) != 0) {
    ok = false;
    error = errno;
  }
  if (!ok) {
    ::unlink(temporary.c_str());
    throw std::runtime_error("cannot write " + file.string() + ": " + system_error(error));
  }
}

int remove_stale_temporaries(const fs::path& dir) {
  const std::string marker = ".tmp-" + host_name() + "-";
  int removed = 0;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    const auto at = name.rfind(marker);
    if (name.empty() || name[0] != '.' || at == std::string::npos) continue;
    const std::string digits = name.substr(at + marker.size());
    if (digits.empty() || digits.size() > 9 || digits.find_first_not_of("0123456789") != std::string::npos) continue;
    const long pid = std::stol(digits);
    if (pid == ::getpid() || ::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;
    std::error_code remove_error;
    if (fs::remove(it->path(), remove_error)) ++removed;
  }
  return removed;
}

void publish_order_outputs(const fs::path& result_file, const std::string& result_text,
                           const std::function<void()>& write_outputs) {
  std::error_code ec;
  fs::remove(result_file, ec);
  if (ec) throw std::runtime_error("cannot remove the old " + result_file.string() + ": " + ec.message());
  write_outputs();
  write_file_atomically(result_file, result_text);
}

}  // namespace pipegrasp::cli
