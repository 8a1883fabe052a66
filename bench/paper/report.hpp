#pragma once
// The outputs of `pipegrasp bench paper` from its results (protocol.hpp): tables.md beside the
// paper's numbers, runs.csv, single_ik.csv, machine.md and the SVG figures.

#include <string>
#include <utility>
#include <vector>

#include "protocol.hpp"

namespace pipegrasp::cli::bench {

std::string runs_csv(const BenchResults& results);
std::string single_ik_csv(const BenchResults& results);
std::string tables_markdown(const BenchResults& results);
std::string machine_markdown(const BenchResults& results);
/// File name → SVG text: Fig. 13 per pipe and success rate against evaluations.
std::vector<std::pair<std::string, std::string>> plots(const BenchResults& results);

}  // namespace pipegrasp::cli::bench
