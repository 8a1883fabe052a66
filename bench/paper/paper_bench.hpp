#pragma once
// Running `pipegrasp bench paper` (protocol.hpp says what it measures).

#include "protocol.hpp"

namespace pipegrasp::cli::bench {

/// Validates the options (InputError for bad input: unknown pipe, --runs < 1, --jobs < 1,
/// unknown set, algorithm or strategy, an output directory that cannot be written), loads
/// the pipes, runs the experiments and writes OUT/tables.md, runs.csv, single_ik.csv,
/// machine.md and the SVG plots. Nothing is written when the options are bad.
void run_paper_bench(const PaperBenchOptions& options);

}  // namespace pipegrasp::cli::bench
