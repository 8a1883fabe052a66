// The outputs of `pipegrasp bench paper`: runs.csv, single_ik.csv, tables.md (the paper's
// Tables 7–11 and the §6.2.4 comparison, with the paper's numbers beside pipegrasp's),
// machine.md and the SVG figures.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <thread>
#include <tuple>

#include "report.hpp"
#include "svg.hpp"
#include "evaluate/evaluation_record.hpp"

namespace pipegrasp::cli::bench {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ---- the paper's numbers (§6.2, Tables 6–11) ----------------------------------------------

// Columns of Tables 7–9 in the paper's order, then pipegrasp's Str4 and the peers (which the
// paper does not have).
const char* const kColumns[] = {"Str1(BA)", "Str2(BA)",  "Str3(BA)",  "GA",        "PSO",
                                "Str4(BA)", "pagmo-pso", "pagmo-sga", "pagmo-abc", "pagmo-de"};
constexpr std::size_t kColumnCount = 10;
// Tables 10 and 11: the paper's strategies, then Str4.
constexpr int kStrategyCount = 4;
constexpr std::size_t kPaperColumns = 5;

// Kept as printed in the paper.
const char* const kPaper7Evaluations[kPaperColumns] = {"1100", "845", "832", "2172", "1205"};
const char* const kPaper7Seconds[kPaperColumns] = {"31.4", "40.1", "37.5", "76.49", "49.7"};
const char* const kPaper7Success[kPaperColumns] = {"100%", "100%", "100%", "93.3%", "98%"};
const char* const kPaper8Evaluations[kPaperColumns] = {"1572", "1192", "1168", "2699", "1891"};
const char* const kPaper8Seconds[kPaperColumns] = {"41", "57.4", "51.4", "92.4", "93.2"};
const char* const kPaper8Success[kPaperColumns] = {"98.9%", "98.5%", "99.6%", "76.8%", "81.3%"};
const std::map<std::string, std::array<const char*, kPaperColumns>> kPaper9Failures = {
    {"pipe1", {"0", "0", "2", "46", "154"}},
    {"pipe2", {"9", "2", "2", "76", "7"}},
    {"pipe3", {"5", "18", "1", "191", "91"}},
};
const char* const kPaper9Total[kPaperColumns] = {"14", "20", "5", "313", "252"};
// Tables 10 and 11: [strategy][group].
const char* const kPaper10Evaluations[3][3] = {
    {"1179", "1453", "2085"}, {"976", "1137", "1462"}, {"975", "1090", "1441"}};
const char* const kPaper10Seconds[3][3] = {
    {"35.0", "39.5", "48.4"}, {"52.4", "57.5", "62.3"}, {"48.9", "49.8", "55.8"}};
const char* const kPaper10Success[3][3] = {
    {"99.5%", "99.5%", "97.7%"}, {"98.4%", "98.4%", "98.7%"}, {"99.5%", "99.8%", "99.5%"}};
const char* const kPaper11Evaluations[3][3] = {
    {"1503", "1546", "1668"}, {"1180", "1208", "1186"}, {"1212", "1112", "1178"}};
const char* const kPaper11Seconds[3][3] = {
    {"41.2", "40.3", "41.6"}, {"67.4", "56.8", "48.0"}, {"61.5", "47.4", "45.3"}};
const char* const kPaper11Success[3][3] = {
    {"98.4%", "99.3%", "99.1%"}, {"96.8%", "99.6%", "99.1%"}, {"99.3%", "100%", "99.6%"}};
constexpr int kPopulations[3] = {34, 51, 102};
constexpr int kGlobalShares[3] = {10, 30, 45};
struct PaperPipe {
  const char* optimum;  ///< Table 6
  const char* cost;
  const char* multi_ik_lower;  ///< §6.2.4: multi-IK's average cost lower than single-IK's by
  const char* time;            ///< Fig. 13 (d)–(f)
};
const std::map<std::string, PaperPipe> kPaperPipes = {
    {"pipe1", {"S4:79:-155:180/0", "4.7638", "19.6%", "multi-IK slower"}},
    {"pipe2", {"S3:151:-100:180/0", "4.1487", "11.3%", "multi-IK slower"}},
    {"pipe3", {"S2:96/97:23:180/0", "5.7905", "8.4%", "multi-IK faster"}},
};

// ---- formatting ----------------------------------------------------------------------------

std::string printf_string(const char* format, double value) {
  char text[64];
  std::snprintf(text, sizeof text, format, value);
  return text;
}
std::string exact(double value) { return printf_string("%.17g", value); }
std::string count_text(double value) { return printf_string("%.0f", value); }
std::string seconds_text(double value) { return printf_string(value >= 10 ? "%.1f" : "%.2f", value); }
std::string percent_text(double fraction) { return printf_string("%.1f%%", 100 * fraction); }
std::string cost_text(double value) { return printf_string("%.4f", value); }

const std::string kMissing = "–";

// "1 run", "50 runs".
std::string count_of(std::size_t n, const std::string& noun) {
  return std::to_string(n) + " " + noun + (n == 1 ? "" : "s");
}
std::string runs_text(int n) { return count_of(static_cast<std::size_t>(n), "run"); }

// ---- run statistics ------------------------------------------------------------------------

struct Stats {
  std::size_t runs = 0, successes = 0;
  double evaluations = 0, seconds = 0;  ///< sums over the runs
  void add(const RunRecord& r) {
    ++runs;
    successes += r.success ? 1 : 0;
    evaluations += static_cast<double>(r.evaluations);
    seconds += r.seconds;
  }
  double success_rate() const { return runs == 0 ? kNaN : static_cast<double>(successes) / static_cast<double>(runs); }
  double mean_evaluations() const { return runs == 0 ? kNaN : evaluations / static_cast<double>(runs); }
  double mean_seconds() const { return runs == 0 ? kNaN : seconds / static_cast<double>(runs); }
};

// One table cell's worth of pipegrasp numbers: the sums over the pipes of the mean per run
// (as the paper's "for solving 3 problems") and the success rate over the runs.
struct Cell {
  bool present = false;
  double evaluations = 0, seconds = 0, success = 0;
};

class Tables {
 public:
  explicit Tables(const BenchResults& results) : r_(results) {
    for (const RunRecord& run : r_.runs) {
      const Configuration& c = r_.configurations[run.configuration];
      by_set_[{c.column(), run.pipe, c.set}].add(run);
      by_column_[{c.column(), run.pipe}].add(run);
      if (c.algorithm == "bees") {
        by_population_[{c.column(), run.pipe, c.population}].add(run);
        by_share_[{c.column(), run.pipe, c.global_search_percent}].add(run);
      }
    }
  }

  std::size_t pipes() const { return r_.pipes.size(); }

  /// Table 7: per pipe the set with the highest success rate (then fewest evaluations, then
  /// the lower set number); evaluations and time summed over the pipes, success averaged.
  Cell best(const std::string& column_name, std::vector<int>* best_sets) const {
    Cell cell;
    cell.present = true;
    for (std::size_t p = 0; p < pipes(); ++p) {
      const Stats* chosen = nullptr;
      int chosen_set = 0;
      for (const auto& [key, stats] : by_set_) {
        if (std::get<0>(key) != column_name || std::get<1>(key) != p) continue;
        if (chosen == nullptr || stats.success_rate() > chosen->success_rate() ||
            (stats.success_rate() == chosen->success_rate() && stats.mean_evaluations() < chosen->mean_evaluations())) {
          chosen = &stats;
          chosen_set = std::get<2>(key);
        }
      }
      if (chosen == nullptr) return Cell{};
      cell.evaluations += chosen->mean_evaluations();
      cell.seconds += chosen->mean_seconds();
      cell.success += chosen->success_rate() / static_cast<double>(pipes());
      if (best_sets) best_sets->push_back(chosen_set);
    }
    return cell;
  }

  /// Tables 8, 10 and 11: all runs of a group; sums over the pipes of the mean per run.
  template <typename Key>
  Cell pooled(const std::map<Key, Stats>& table, const std::function<bool(const Key&, std::size_t)>& in_group) const {
    Cell cell;
    std::size_t runs = 0, successes = 0;
    for (std::size_t p = 0; p < pipes(); ++p) {
      Stats pipe_stats;
      for (const auto& [key, stats] : table) {
        if (!in_group(key, p)) continue;
        pipe_stats.runs += stats.runs;
        pipe_stats.successes += stats.successes;
        pipe_stats.evaluations += stats.evaluations;
        pipe_stats.seconds += stats.seconds;
      }
      if (pipe_stats.runs == 0) return Cell{};
      cell.evaluations += pipe_stats.mean_evaluations();
      cell.seconds += pipe_stats.mean_seconds();
      runs += pipe_stats.runs;
      successes += pipe_stats.successes;
    }
    cell.present = runs > 0;
    cell.success = runs == 0 ? 0 : static_cast<double>(successes) / static_cast<double>(runs);
    return cell;
  }
  Cell column(const std::string& name) const {
    return pooled<std::pair<std::string, std::size_t>>(
        by_column_, [&](const auto& key, std::size_t p) { return key.first == name && key.second == p; });
  }
  Cell population(const std::string& name, int population) const {
    return pooled<std::tuple<std::string, std::size_t, int>>(by_population_, [&](const auto& key, std::size_t p) {
      return std::get<0>(key) == name && std::get<1>(key) == p && std::get<2>(key) == population;
    });
  }
  Cell share(const std::string& name, int percent) const {
    return pooled<std::tuple<std::string, std::size_t, int>>(by_share_, [&](const auto& key, std::size_t p) {
      return std::get<0>(key) == name && std::get<1>(key) == p && std::get<2>(key) == percent;
    });
  }
  /// Table 9: runs of `column` on pipe p that missed the optimum, and all its runs there.
  std::pair<std::size_t, std::size_t> failures(const std::string& name, std::size_t p) const {
    const auto it = by_column_.find({name, p});
    if (it == by_column_.end()) return {0, 0};
    return {it->second.runs - it->second.successes, it->second.runs};
  }

 private:
  const BenchResults& r_;
  std::map<std::tuple<std::string, std::size_t, int>, Stats> by_set_, by_population_, by_share_;
  std::map<std::pair<std::string, std::size_t>, Stats> by_column_;
};

// ---- the §6.2.4 experiment ------------------------------------------------------------------

struct IterationStats {
  int iteration = 0;
  std::size_t runs = 0, feasible = 0;
  double mean_total = kNaN, se_total = kNaN;  ///< over the runs whose best is feasible
  double mean_evaluations = 0;
  double mean_seconds = 0, se_seconds = 0;
};

std::pair<double, double> mean_and_standard_error(const std::vector<double>& values) {
  if (values.empty()) return {kNaN, kNaN};
  double sum = 0;
  for (double v : values) sum += v;
  const double mean = sum / static_cast<double>(values.size());
  if (values.size() < 2) return {mean, 0};
  double squares = 0;
  for (double v : values) squares += (v - mean) * (v - mean);
  const double n = static_cast<double>(values.size());
  return {mean, std::sqrt(squares / (n - 1) / n)};
}

std::vector<IterationStats> iteration_stats(const BenchResults& r, std::size_t pipe, bool single_ik) {
  std::vector<const SingleIkRun*> runs;
  std::size_t iterations = 0;
  for (const SingleIkRun& run : r.single_ik) {
    if (run.pipe != pipe || run.single_ik != single_ik) continue;
    runs.push_back(&run);
    iterations = std::max(iterations, run.best_total.size());
  }
  std::vector<IterationStats> stats;
  for (std::size_t i = 0; i < iterations; ++i) {
    IterationStats s;
    s.iteration = static_cast<int>(i) + 1;
    std::vector<double> totals, seconds;
    double evaluations = 0;
    for (const SingleIkRun* run : runs) {
      if (i >= run->best_total.size()) continue;
      ++s.runs;
      if (run->best_constraint_cost[i] == 0) totals.push_back(run->best_total[i]);
      seconds.push_back(run->seconds[i]);
      evaluations += static_cast<double>(run->evaluations[i]);
    }
    s.feasible = totals.size();
    std::tie(s.mean_total, s.se_total) = mean_and_standard_error(totals);
    std::tie(s.mean_seconds, s.se_seconds) = mean_and_standard_error(seconds);
    s.mean_evaluations = s.runs == 0 ? 0 : evaluations / static_cast<double>(s.runs);
    stats.push_back(s);
  }
  return stats;
}

// The last iteration's best of both modes, paired by seed, over the seeds whose runs end
// feasible in both: a run that never finds a feasible grasp drops out of its mode's mean, so
// the two means above can be over different seeds.
struct PairedFinal {
  std::size_t seeds = 0;
  double multi_mean = kNaN, single_mean = kNaN;
  std::size_t multi_lower = 0, equal = 0, multi_higher = 0;
};

PairedFinal paired_final(const BenchResults& r, std::size_t pipe) {
  auto ends_feasible = [pipe](const SingleIkRun& run) {
    return run.pipe == pipe && !run.best_total.empty() && run.best_constraint_cost.back() == 0;
  };
  std::map<std::uint32_t, double> multi;
  for (const SingleIkRun& run : r.single_ik) {
    if (!run.single_ik && ends_feasible(run)) multi[run.seed] = run.best_total.back();
  }
  PairedFinal paired;
  double multi_sum = 0, single_sum = 0;
  for (const SingleIkRun& run : r.single_ik) {
    if (!run.single_ik || !ends_feasible(run)) continue;
    const auto found = multi.find(run.seed);
    if (found == multi.end()) continue;
    ++paired.seeds;
    multi_sum += found->second;
    single_sum += run.best_total.back();
    // Equal up to the numeric IK's precision: the same grasp in both modes.
    const double difference = found->second - run.best_total.back();
    if (std::fabs(difference) <= 1e-6 * std::fabs(run.best_total.back())) ++paired.equal;
    else if (difference < 0) ++paired.multi_lower;
    else ++paired.multi_higher;
  }
  if (paired.seeds > 0) {
    paired.multi_mean = multi_sum / static_cast<double>(paired.seeds);
    paired.single_mean = single_sum / static_cast<double>(paired.seeds);
  }
  return paired;
}

double mean_seconds_per_iteration(const std::vector<IterationStats>& stats) {
  double sum = 0;
  for (const auto& s : stats) sum += s.mean_seconds;
  return stats.empty() ? kNaN : sum / static_cast<double>(stats.size());
}

// ---- markdown helpers ----------------------------------------------------------------------

void table_row(std::ostringstream& md, const std::string& label, const std::vector<std::string>& cells) {
  md << "| " << label;
  for (const auto& c : cells) md << " | " << c;
  md << " |\n";
}

void table_header(std::ostringstream& md, const std::vector<std::string>& columns, const std::string& corner = "") {
  table_row(md, corner, columns);
  md << "| ---";
  for (std::size_t i = 0; i < columns.size(); ++i) md << " | ---:";
  md << " |\n";
}

std::string pipe_list(const BenchResults& r) {
  std::string text;
  for (const auto& p : r.pipes) text += (text.empty() ? "" : ", ") + p.name;
  return text;
}

bool like_for_like(const BenchResults& r) {
  return r.options.runs == 50 && r.options.first_seed == 1 && r.pipes.size() == 3 && r.pipes[0].name == "pipe1" && r.pipes[1].name == "pipe2" &&
         r.pipes[2].name == "pipe3";
}

// Tables 10 and 11 share their layout: strategy × three groups.
void grouped_table(std::ostringstream& md, const char* group_label, const int groups[3], const char* suffix,
                   const std::function<Cell(const std::string&, int)>& cell_of,
                   const char* const paper_evaluations[3][3], const char* const paper_seconds[3][3],
                   const char* const paper_success[3][3]) {
  std::vector<std::string> columns;
  for (int s = 0; s < kStrategyCount; ++s) {
    for (int g = 0; g < 3; ++g)
      columns.push_back("Str" + std::to_string(s + 1) + " " + std::to_string(groups[g]) + suffix);
  }
  table_header(md, columns, std::string("Strategy, ") + group_label);
  std::vector<Cell> cells;
  for (int s = 0; s < kStrategyCount; ++s) {
    for (int g = 0; g < 3; ++g) cells.push_back(cell_of("Str" + std::to_string(s + 1) + "(BA)", groups[g]));
  }
  auto ours = [&](auto format) {
    std::vector<std::string> row;
    for (const Cell& c : cells) row.push_back(c.present ? format(c) : kMissing);
    return row;
  };
  auto paper = [&](const char* const values[3][3]) {
    std::vector<std::string> row;
    for (int s = 0; s < kStrategyCount; ++s) {
      for (int g = 0; g < 3; ++g) row.push_back(s < 3 ? values[s][g] : kMissing);
    }
    return row;
  };
  table_row(md, "Grasp Evaluations", ours([](const Cell& c) { return count_text(c.evaluations); }));
  table_row(md, "Grasp Evaluations (paper)", paper(paper_evaluations));
  table_row(md, "Time (s)", ours([](const Cell& c) { return seconds_text(c.seconds); }));
  table_row(md, "Time (s) (paper)", paper(paper_seconds));
  table_row(md, "Success Rate", ours([](const Cell& c) { return percent_text(c.success); }));
  table_row(md, "Success Rate (paper)", paper(paper_success));
}

// ---- plots ---------------------------------------------------------------------------------

// Share of a column's runs that reached the optimum within x distinct evaluations: a step line.
PlotSeries success_curve(const std::string& name, std::vector<double> successes, std::size_t runs, double x_max) {
  std::sort(successes.begin(), successes.end());
  PlotSeries s;
  s.name = name;
  s.x.push_back(0);
  s.y.push_back(0);
  const double n = static_cast<double>(runs);
  for (std::size_t k = 0; k < successes.size(); ++k) {
    s.x.push_back(successes[k]);
    s.y.push_back(static_cast<double>(k) / n);
    s.x.push_back(successes[k]);
    s.y.push_back(static_cast<double>(k + 1) / n);
  }
  s.x.push_back(x_max);
  s.y.push_back(static_cast<double>(successes.size()) / n);
  return s;
}

LinePlot success_plot(const BenchResults& r, std::optional<std::size_t> pipe) {
  LinePlot plot;
  plot.title = "Success rate against grasp evaluations, " + (pipe ? r.pipes[*pipe].name : "all pipes") +
               " (every set, " + runs_text(r.options.runs) + " each)";
  plot.x_label = "distinct grasps evaluated";
  plot.y_label = "runs that reached the optimum (±0.1%)";
  plot.y_percent = true;
  plot.x_min = 0;
  plot.x_max = kGraspBudget;
  plot.y_min = 0;
  plot.y_max = 1;
  for (std::size_t k = 0; k < kColumnCount; ++k) {
    const std::string column = kColumns[k];
    std::vector<double> successes;
    std::size_t runs = 0;
    for (const RunRecord& run : r.runs) {
      if (r.configurations[run.configuration].column() != column || (pipe && run.pipe != *pipe)) continue;
      ++runs;
      if (run.success) successes.push_back(static_cast<double>(run.evaluations));
    }
    if (runs == 0) continue;
    PlotSeries s = success_curve(column, std::move(successes), runs, kGraspBudget);
    s.dashed = column.starts_with("pagmo");
    s.colour = static_cast<int>(k);  // the same colour for a column in every plot
    plot.series.push_back(std::move(s));
  }
  return plot;
}

LinePlot fig13_plot(const BenchResults& r, std::size_t pipe, bool time) {
  LinePlot plot;
  const std::string& name = r.pipes[pipe].name;
  plot.title = time ? "Time per iteration, " + name + " (mean ± standard error)"
                    : "Best cost per iteration, " + name + " (mean ± standard error, feasible runs)";
  plot.x_label = "iteration";
  plot.y_label = time ? "seconds per iteration" : "objective cost of the best grasp";
  plot.x_min = 0;
  plot.x_max = 30;
  if (time) plot.y_min = 0;
  for (const bool single : {false, true}) {
    PlotSeries s;
    s.name = single ? "single IK" : "multi IK";
    s.dashed = single;
    for (const IterationStats& it : iteration_stats(r, pipe, single)) {
      const double mean = time ? it.mean_seconds : it.mean_total;
      const double se = time ? it.se_seconds : it.se_total;
      s.x.push_back(it.iteration);
      s.y.push_back(mean);
      s.y_low.push_back(mean - se);
      s.y_high.push_back(mean + se);
    }
    plot.series.push_back(std::move(s));
  }
  return plot;
}

// ---- machine -------------------------------------------------------------------------------

std::string first_line_of_command(const std::string& command) {
  std::string text;
  if (FILE* pipe = ::popen(command.c_str(), "r")) {
    char buffer[256];
    if (std::fgets(buffer, sizeof buffer, pipe)) text = buffer;
    ::pclose(pipe);
  }
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
  return text;
}

std::string shell_quote(const std::string& text) {
  std::string quoted = "'";
  for (char c : text) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

std::string proc_field(const char* file, const std::string& field) {
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(field, 0) == 0) {
      const auto colon = line.find(':');
      if (colon == std::string::npos) continue;
      std::string value = line.substr(colon + 1);
      value.erase(0, value.find_first_not_of(" \t"));
      return value;
    }
  }
  return "unknown";
}

}  // namespace

std::string runs_csv(const BenchResults& r) {
  std::ostringstream csv;
  csv << "algorithm,strategy,set,params,pipe,seed,evaluations,generated,bounds,iterations,seconds,success,best_total,"
         "best_constraint_cost,best_grasp\n";
  for (const RunRecord& run : r.runs) {
    const Configuration& c = r.configurations[run.configuration];
    csv << c.algorithm << ',' << c.strategy << ',' << c.set << ',' << c.params << ',' << r.pipes[run.pipe].name << ','
        << run.seed << ',' << run.evaluations << ',' << run.generated << ',' << run.bounds << ',' << run.iterations << ','
        << printf_string("%.6f", run.seconds) << ',' << (run.success ? 1 : 0) << ','
        << (run.feasible ? exact(run.best_total) : "") << ',' << run.best_constraint_cost << ',' << run.best_grasp
        << '\n';
  }
  return csv.str();
}

std::string single_ik_csv(const BenchResults& r) {
  std::ostringstream csv;
  csv << "pipe,mode,iteration,runs,feasible_runs,mean_best_total,se_best_total,mean_evaluations,mean_seconds,"
         "se_seconds\n";
  for (std::size_t p = 0; p < r.pipes.size(); ++p) {
    for (const bool single : {false, true}) {
      for (const IterationStats& s : iteration_stats(r, p, single)) {
        csv << r.pipes[p].name << ',' << (single ? "single-ik" : "multi-ik") << ',' << s.iteration << ',' << s.runs
            << ',' << s.feasible << ',' << (s.feasible > 0 ? exact(s.mean_total) : "") << ','
            << (s.feasible > 0 ? exact(s.se_total) : "") << ',' << exact(s.mean_evaluations) << ','
            << printf_string("%.6f", s.mean_seconds) << ',' << printf_string("%.6f", s.se_seconds) << '\n';
      }
    }
  }
  return csv.str();
}

std::string tables_markdown(const BenchResults& r) {
  const Tables tables(r);
  std::ostringstream md;
  md << "# Paper benchmark\n\n"
     << "Zhang & Saadat 2022, §6: the protocol of §6.1 run by `pipegrasp bench paper` on " << pipe_list(r) << " with "
     << count_of(static_cast<std::size_t>(r.options.runs), "seeded run") << " per configuration (seeds "
     << r.options.first_seed << "–" << r.options.first_seed + static_cast<std::uint32_t>(r.options.runs) - 1
     << "). Machine, date, command and commit: [machine.md](machine.md); every run: [runs.csv](runs.csv).\n\n"
     << "A run succeeds when its best grasp reaches the pipe's certified optimum within ±0.1% "
     << "(`jobs/benchmark/known_optima.yaml`, found by the exhaustive search); it stops there or after generating "
     << kGraspBudget << " grasps. *Grasp Evaluations* are distinct grasps evaluated per run and *Time* its wall "
     << "time (evaluations uncached, single-threaded), each the mean per run summed over the pipes, as the paper's "
     << "\"for solving 3 problems\"; *Success Rate* is over all the runs. The rows marked (paper) are the paper's "
     << "numbers: 3 pipes, 50 runs, on an Intel Core i7-4712MQ with ROS MoveIt/Descartes, and a different cell, "
     << "trajectories and optima, so only the relations between the columns compare directly.\n\n";
  if (!like_for_like(r)) {
    md << "> This run covers " << pipe_list(r) << " with " << runs_text(r.options.runs)
       << " per configuration (seeds from " << r.options.first_seed << "), not the paper's three pipes with 50 runs: its sums and rates are not "
          "comparable with the paper's rows.\n\n";
  }
  md << "The columns `pagmo-*` are pagmo2's `pso`, `sga`, `bee_colony` (Karaboga's ABC) and `de` with their default "
     << "hyperparameters, population 34, 51 or 102 (sets 1–3), the same budget of " << kGraspBudget
     << " generated grasps (fitness calls) and the same success test, on a continuous relaxation of the grasp grid "
     << "rounded to the nearest grid grasp, with Deb's rules as one fitness (`stages/optimise/peers.hpp`).\n\n";

  md << "## Certified optima (cf. Table 6)\n\n";
  table_header(md, {"pipegrasp optimum", "total", "paper's optimum (Table 6)", "paper's cost"});
  for (const PipeCase& p : r.pipes) {
    const auto paper = kPaperPipes.find(p.name);
    table_row(
        md, p.name,
        {p.optimum_grasp, cost_text(p.optimum_total), paper != kPaperPipes.end() ? paper->second.optimum : kMissing,
         paper != kPaperPipes.end() ? paper->second.cost : kMissing});
  }

  std::vector<std::string> columns(std::begin(kColumns), std::end(kColumns));
  auto paper_row = [&](const char* const values[kPaperColumns]) {
    std::vector<std::string> row(values, values + kPaperColumns);
    row.resize(kColumnCount, kMissing);
    return row;
  };
  auto ours_row = [&](const std::vector<Cell>& cells, auto format) {
    std::vector<std::string> row;
    for (const Cell& c : cells) row.push_back(c.present ? format(c) : kMissing);
    return row;
  };

  md << "\n## Table 7 — Optimisation results of the best performed set of hyperparameters for each strategy\n\n"
     << "Per pipe the set with the highest success rate (then the fewest evaluations); the last row names it.\n\n";
  std::vector<Cell> best;
  std::vector<std::string> best_sets;
  for (const char* column : kColumns) {
    std::vector<int> sets;
    best.push_back(tables.best(column, &sets));
    std::string text;
    for (int s : sets) text += (text.empty() ? "" : " / ") + std::to_string(s);
    best_sets.push_back(sets.empty() ? kMissing : text);
  }
  table_header(md, columns);
  table_row(md, "Grasp Evaluations", ours_row(best, [](const Cell& c) { return count_text(c.evaluations); }));
  table_row(md, "Grasp Evaluations (paper)", paper_row(kPaper7Evaluations));
  table_row(md, "Time (s)", ours_row(best, [](const Cell& c) { return seconds_text(c.seconds); }));
  table_row(md, "Time (s) (paper)", paper_row(kPaper7Seconds));
  table_row(md, "Success Rate", ours_row(best, [](const Cell& c) { return percent_text(c.success); }));
  table_row(md, "Success Rate (paper)", paper_row(kPaper7Success));
  table_row(
      md,
      "Best set (" +
          [&] {
            std::string names;
            for (const auto& p : r.pipes) names += (names.empty() ? "" : " / ") + p.name;
            return names;
          }() +
          ")",
      best_sets);

  md << "\n## Table 8 — Average optimisation results over 9 sets of hyperparameters for each strategy\n\n"
     << "(The peers: over their 3 sets.)\n\n";
  std::vector<Cell> pooled;
  for (const char* column : kColumns) pooled.push_back(tables.column(column));
  table_header(md, columns);
  table_row(md, "Grasp Evaluations", ours_row(pooled, [](const Cell& c) { return count_text(c.evaluations); }));
  table_row(md, "Grasp Evaluations (paper)", paper_row(kPaper8Evaluations));
  table_row(md, "Time (s)", ours_row(pooled, [](const Cell& c) { return seconds_text(c.seconds); }));
  table_row(md, "Time (s) (paper)", paper_row(kPaper8Seconds));
  table_row(md, "Success rate", ours_row(pooled, [](const Cell& c) { return percent_text(c.success); }));
  table_row(md, "Success rate (paper)", paper_row(kPaper8Success));

  md << "\n## Table 9 — Number of times that the algorithm fails to find global optimal\n\n"
     << "pipegrasp's counts are out of the runs in brackets (sets × runs); the paper's out of 450 (9 × 50).\n\n";
  table_header(md, columns);
  std::vector<std::size_t> total_failed(kColumnCount, 0), total_runs(kColumnCount, 0);
  for (std::size_t p = 0; p < r.pipes.size(); ++p) {
    std::vector<std::string> row;
    for (std::size_t k = 0; k < kColumnCount; ++k) {
      const auto [failed, runs] = tables.failures(kColumns[k], p);
      total_failed[k] += failed;
      total_runs[k] += runs;
      row.push_back(runs == 0 ? kMissing : std::to_string(failed) + " (" + std::to_string(runs) + ")");
    }
    const std::string& name = r.pipes[p].name;
    table_row(md, name, row);
    const auto paper = kPaper9Failures.find(name);
    if (paper != kPaper9Failures.end()) table_row(md, name + " (paper)", paper_row(paper->second.data()));
  }
  std::vector<std::string> totals;
  for (std::size_t k = 0; k < kColumnCount; ++k) {
    totals.push_back(total_runs[k] == 0 ? kMissing
                                        : std::to_string(total_failed[k]) + " (" + std::to_string(total_runs[k]) + ")");
  }
  table_row(md, "Total", totals);
  table_row(md, "Total (paper)", paper_row(kPaper9Total));

  md << "\n## Table 10 — Optimisation results using different population size\n\n"
     << "BA, the three sets of each population size (ns).\n\n";
  grouped_table(
      md, "Population size", kPopulations, "",
      [&](const std::string& column, int population) { return tables.population(column, population); },
      kPaper10Evaluations, kPaper10Seconds, kPaper10Success);

  md << "\n## Table 11 — Optimisation results using different proportion of global search\n\n"
     << "BA, the three sets of each share of random scouts (Table 5).\n\n";
  grouped_table(
      md, "Global Search Proportion", kGlobalShares, "%",
      [&](const std::string& column, int share) { return tables.share(column, share); }, kPaper11Evaluations,
      kPaper11Seconds, kPaper11Success);

  md << "\n## Success rate against evaluations\n\n"
     << "Share of each column's runs (all sets) that had reached the optimum after a given number of distinct "
     << "grasp evaluations: [all pipes](success-vs-evaluations.svg)";
  for (const auto& p : r.pipes) md << ", [" << p.name << "](success-vs-evaluations-" << p.name << ".svg)";
  md << ".\n";

  if (!r.single_ik.empty()) {
    md << "\n## Fig. 13 — multi-IK against single-IK (§6.2.4)\n\n"
       << "BA set No. 7 with Str3 for 30 iterations (1020 generated grasps, no target stop), "
       << runs_text(r.options.runs)
       << " per pipe and mode; [single_ik.csv](single_ik.csv) has every iteration. Under Deb's rules the best "
       << "grasp of a run can still be infeasible, and an infeasible grasp has no cost: the mean best cost of an "
       << "iteration is over the runs whose best grasp is feasible by then, their number in brackets. The paper's "
       << "percentages are its multi-IK average cost below the single-IK one.\n\n";
    table_header(md, {"multi-IK best cost", "single-IK best cost", "multi-IK lower by", "paper", "multi-IK s/iteration",
                      "single-IK s/iteration", "paper's time"});
    for (std::size_t p = 0; p < r.pipes.size(); ++p) {
      const auto multi = iteration_stats(r, p, false), single = iteration_stats(r, p, true);
      if (multi.empty() || single.empty()) continue;
      const IterationStats &m = multi.back(), &s = single.back();
      auto cost = [](const IterationStats& it) {
        return (it.feasible > 0 ? cost_text(it.mean_total) : kMissing) + " (" + std::to_string(it.feasible) + "/" +
               std::to_string(it.runs) + ")";
      };
      const std::string lower =
          m.feasible > 0 && s.feasible > 0 ? percent_text((s.mean_total - m.mean_total) / s.mean_total) : kMissing;
      const auto paper = kPaperPipes.find(r.pipes[p].name);
      table_row(md, r.pipes[p].name,
                {cost(m), cost(s), lower, paper != kPaperPipes.end() ? paper->second.multi_ik_lower : kMissing,
                 printf_string("%.3f", mean_seconds_per_iteration(multi)),
                 printf_string("%.3f", mean_seconds_per_iteration(single)),
                 paper != kPaperPipes.end() ? paper->second.time : kMissing});
    }
    md << "\nPaired by seed, over the seeds whose runs end feasible in both modes (final best cost):\n\n";
    table_header(md, {"seeds", "multi-IK best cost", "single-IK best cost", "multi-IK lower by",
                      "multi-IK lower / equal / higher"});
    for (std::size_t p = 0; p < r.pipes.size(); ++p) {
      const PairedFinal paired = paired_final(r, p);
      const bool any = paired.seeds > 0;
      table_row(md, r.pipes[p].name,
                {std::to_string(paired.seeds), any ? cost_text(paired.multi_mean) : kMissing,
                 any ? cost_text(paired.single_mean) : kMissing,
                 any ? percent_text((paired.single_mean - paired.multi_mean) / paired.single_mean) : kMissing,
                 std::to_string(paired.multi_lower) + " / " + std::to_string(paired.equal) + " / " +
                     std::to_string(paired.multi_higher)});
    }
    md << "\nFigures: (a)–(c) best cost per iteration";
    for (const auto& p : r.pipes) md << " [" << p.name << "](fig13-cost-" << p.name << ".svg)";
    md << "; (d)–(f) time per iteration";
    for (const auto& p : r.pipes) md << " [" << p.name << "](fig13-time-" << p.name << ".svg)";
    md << ".\n";
  }
  return md.str();
}

std::string machine_markdown(const BenchResults& r) {
  std::ostringstream md;
  const std::string directory = shell_quote(r.options.orders.string());
  const std::string commit = first_line_of_command("git -C " + directory + " rev-parse HEAD 2>/dev/null");
  const std::string changes =
      commit.empty()
          ? ""
          : first_line_of_command("git -C " + directory + " status --porcelain --untracked-files=no 2>/dev/null");
  md << "# Machine and run\n\n"
     << "- started (UTC): " << r.started_utc << "\n"
     << "- command: `" << r.options.command_line << "`\n"
     << "- pipegrasp commit: " << (commit.empty() ? "unknown (not a git checkout)" : "`" + commit + "`")
     << (changes.empty() ? "" : " with uncommitted changes") << "\n"
     << "- machine: " << std::thread::hardware_concurrency() << " logical CPUs (nproc), "
     << proc_field("/proc/cpuinfo", "model name") << ", memory " << proc_field("/proc/meminfo", "MemTotal") << "\n"
     << "- evaluator version: " << evaluate::kEvaluatorVersion << "\n"
     << "- runs: " << r.options.runs << " per configuration and pipe (" << pipe_list(r) << "), on "
     << count_of(static_cast<std::size_t>(r.options.jobs), "worker thread")
     << "; each run single-threaded, uncached, with its own evaluation workspace and problem\n"
     << "- building a run's problem (not counted in its time): "
     << printf_string("%.1f", 1000 * r.problem_build_seconds) << " ms on average\n\n";
  table_header(md, {"runs", "wall time (s)"}, "part");
  for (const PhaseTime& phase : r.phases) {
    table_row(md, phase.name, {std::to_string(phase.runs), printf_string("%.1f", phase.seconds)});
  }
  table_row(md, "total (with loading and writing)", {"", printf_string("%.1f", r.total_seconds)});
  md << "\nThe paper's machine: Intel Core i7-4712MQ @ 2.30 GHz, 8 GB RAM, IK and collision checks through ROS "
        "MoveIt/Descartes; three configurations ran in parallel.\n";
  return md.str();
}

std::vector<std::pair<std::string, std::string>> plots(const BenchResults& r) {
  std::vector<std::pair<std::string, std::string>> files;
  if (!r.runs.empty()) {
    files.emplace_back("success-vs-evaluations.svg", render_svg(success_plot(r, std::nullopt)));
    for (std::size_t p = 0; p < r.pipes.size(); ++p) {
      files.emplace_back("success-vs-evaluations-" + r.pipes[p].name + ".svg", render_svg(success_plot(r, p)));
    }
  }
  if (!r.single_ik.empty()) {
    for (std::size_t p = 0; p < r.pipes.size(); ++p) {
      files.emplace_back("fig13-cost-" + r.pipes[p].name + ".svg", render_svg(fig13_plot(r, p, false)));
      files.emplace_back("fig13-time-" + r.pipes[p].name + ".svg", render_svg(fig13_plot(r, p, true)));
    }
  }
  return files;
}

}  // namespace pipegrasp::cli::bench
