#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <exception>
#include <filesystem>
#include <iostream>
#include <string>

#include "commands.hpp"
#include "core/input_error.hpp"

namespace {

constexpr int kExitBadInput = 2;
constexpr int kExitInternal = 1;

#ifdef PIPEGRASP_BENCH_BINARY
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
#endif

}  // namespace

// `bench` lives in its own executable, pipegrasp-bench beside this one, because it links
// pagmo2, whose static initialisation costs about 90 ms per process start: three quarters of
// a warm nightly batch. `pipegrasp bench …` runs it with the same arguments.
int main(int argc, char** argv) {
  CLI::App app{"pipegrasp: grasp pose optimisation for robotic pipe-assembly cells", "pipegrasp"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "pipegrasp " PIPEGRASP_VERSION);
#ifdef PIPEGRASP_BENCH_BINARY
  pipegrasp::cli::add_bench_command(app, command_line(argc, argv));
#else
  if (argc > 1 && std::string(argv[1]) == "bench") {
    std::error_code error;
    const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", error);
    const std::filesystem::path bench = self.parent_path() / "pipegrasp-bench";
    if (!error) ::execv(bench.c_str(), argv);
    std::cerr << "pipegrasp: internal error: cannot run " << bench.string() << ": "
              << (error ? error.message() : std::strerror(errno)) << '\n';
    return kExitInternal;
  }
  pipegrasp::cli::add_validate_command(app);
  pipegrasp::cli::add_ik_command(app);
  pipegrasp::cli::add_evaluate_command(app);
  pipegrasp::cli::add_run_command(app);
  pipegrasp::cli::add_cache_command(app);
  pipegrasp::cli::add_batch_command(app);
  pipegrasp::cli::add_combine_command(app);
  pipegrasp::cli::add_export_command(app);
  app.add_subcommand("bench", "Benchmarks of the whole pipeline (see `pipegrasp bench --help`)");
#endif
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
