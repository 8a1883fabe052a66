#pragma once
// Each subcommand registers itself on the CLI11 app; main() maps errors to exit statuses:
// InputError → 2 (bad input, message on stderr), any other exception → 1 (internal error).

#include <string>

#include <CLI/CLI.hpp>

namespace pipegrasp::cli {

void add_validate_command(CLI::App& app);
void add_ik_command(CLI::App& app);
void add_evaluate_command(CLI::App& app);
void add_run_command(CLI::App& app);
void add_cache_command(CLI::App& app);
void add_batch_command(CLI::App& app);
void add_combine_command(CLI::App& app);
void add_export_command(CLI::App& app);
/// `command_line` is the command as typed, recorded with the benchmark's results.
void add_bench_command(CLI::App& app, const std::string& command_line);

}  // namespace pipegrasp::cli
