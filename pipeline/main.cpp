#include <exception>
#include <iostream>
#include <string>

#include "commands.hpp"
#include "core/input_error.hpp"

namespace {

constexpr int kExitBadInput = 2;
constexpr int kExitInternal = 1;

// The command as typed, each argument that needs it quoted for a POSIX shell.
std::string command_line(int argc, char** argv) {
  std::string line;
  for (int i = 0; i < argc; ++i) {
    const std::string arg = argv[i];
    if (i > 0) line += ' ';
    constexpr const char* kPlain = "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789-_./,=:+";
    if (!arg.empty() && arg.find_first_not_of(kPlain) == std::string::npos) {
      line += arg;
    } else {
      line += '\'';
      for (char c : arg) line += c == '\'' ? std::string("'\\''") : std::string(1, c);
      line += '\'';
    }
  }
  return line;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"pipegrasp: grasp pose optimisation for robotic pipe-assembly cells", "pipegrasp"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "pipegrasp 0.1.0");
  pipegrasp::cli::add_validate_command(app);
  pipegrasp::cli::add_ik_command(app);
  pipegrasp::cli::add_evaluate_command(app);
  pipegrasp::cli::add_run_command(app);
  pipegrasp::cli::add_cache_command(app);
  pipegrasp::cli::add_batch_command(app);
  pipegrasp::cli::add_export_command(app);
  pipegrasp::cli::add_bench_command(app, command_line(argc, argv));
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kExitBadInput;
  } catch (const pipegrasp::InputError& e) {
    std::cerr << e.what() << '\n';
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "pipegrasp: internal error: " << e.what() << '\n';
    return kExitInternal;
  }
  return 0;
}
