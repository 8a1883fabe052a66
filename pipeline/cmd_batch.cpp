// `pipegrasp batch DIR --out OUT`: the nightly batch. Every order found in DIR is validated,
// optimised and written to OUT/<order id>/result.json; OUT/summary.json and OUT/summary.md list
// one row per order. One bad order never stops the others.
//
// Which files are orders: every `*.yaml` or `*.yml` file under DIR, recursively, except in
// directories named robots, cells, meshes, urdf or slurm (the documents orders reference) and
// hidden files and directories. A file there that is not a valid order is reported as an
// invalid order rather than skipped, so a typo never makes an order silently disappear.
// Orders are processed in the order of their paths relative to DIR (byte-wise), which fixes
// what `--shard K/N` means: the orders whose 0-based index i satisfies i mod N = K − 1.
//
// Resuming. Each result.json carries `input_hash`, a digest of the order file's contents, its
// context key (cache_keys.hpp: robot, cell, meshes, evaluator version, ...) and the effective
// optimiser settings. A rerun skips an order whose result.json exists with the same input hash
// and redoes every other. Results are written atomically, so a killed batch leaves either a
// complete result.json or none.
//
// Parallelism. `--jobs N` runs N orders at once, each with max(1, threads / N) evaluation
// threads; results do not depend on either number (ParallelEvaluator's guarantee), and rows
// are reported in path order whatever order they finish in.
//
// Exit status: 1 when some order failed with an internal error, else 2 when some order was
// invalid, else 0 (an infeasible order is a success: its result says why). summary.json's
// `exit_status` and `outcome` say the same.

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include "cache/content_hash.hpp"
#include "cache_keys.hpp"
#include "commands.hpp"
#include "core/input_error.hpp"
#include "export/report.hpp"
#include "order_context.hpp"
#include "order_outputs.hpp"
#include "order_run.hpp"
#include "result_json.hpp"

namespace pipegrasp::cli {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// Bump when result.json's content for the same inputs changes, so old results are redone.
constexpr std::uint64_t kResultFormat = 1;

struct BatchOptions {
  std::string dir, out, cache{cache::kDefaultCachePath}, shard = "1/1", root;
  int jobs = 1;
  int threads = 0;
};

struct Row {
  std::string file;  ///< relative to DIR
  std::optional<std::string> id;
  std::string status = "error";  ///< ok | infeasible | invalid | error
  std::optional<std::string> grasp;
  std::optional<double> cost;
  std::optional<int> constraint_cost;
  std::uint64_t evaluations = 0, cache_hits = 0;
  double seconds = 0;
  bool skipped = false;
  std::optional<std::string> input_hash;
  std::optional<std::string> error;
};

bool skipped_directory(const fs::path& name) {
  const std::string text = name.string();
  return text.starts_with('.') || text == "robots" || text == "cells" || text == "meshes" ||
         text == "urdf" || text == "slurm";
}

std::vector<fs::path> discover(const fs::path& dir) {
  std::vector<fs::path> files;
  for (auto it = fs::recursive_directory_iterator(dir, fs::directory_options::follow_directory_symlink);
       it != fs::recursive_directory_iterator(); ++it) {
    const fs::path name = it->path().filename();
    if (it->is_directory()) {
      if (skipped_directory(name)) it.disable_recursion_pending();
      continue;
    }
    const std::string ext = it->path().extension().string();
    if (!it->is_regular_file() || name.string().starts_with('.') || (ext != ".yaml" && ext != ".yml")) continue;
    files.push_back(fs::relative(it->path(), dir));
  }
  std::sort(files.begin(), files.end(),
            [](const fs::path& a, const fs::path& b) { return a.generic_string() < b.generic_string(); });
  return files;
}

std::pair<int, int> parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  int k = 0, n = 0;
  char* end = nullptr;
  bool ok = slash != std::string::npos && slash > 0 && slash + 1 < text.size();
  if (ok) {
    k = static_cast<int>(std::strtol(text.c_str(), &end, 10));
    ok = end == text.c_str() + slash;
  }
  if (ok) {
    n = static_cast<int>(std::strtol(text.c_str() + slash + 1, &end, 10));
    ok = *end == '\0';
  }
  if (!ok || n < 1 || k < 1 || k > n) {
    throw InputError({"<command line>"}, "--shard", "expected K/N with 1 <= K <= N, such as 2/4, got '" + text + "'");
  }
  return {k, n};
}

std::string read_bytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  if (!in && !in.eof()) throw std::runtime_error("cannot read " + file.string());
  return text.str();
}

std::string input_hash(const fs::path& order_file, const std::string& context, const parse::OptimiserSettings& s) {
  cache::ContentHasher h;
  h.add_label("pipegrasp.batch_input").add_uint(kResultFormat);
  h.add_label("order_file").add_file(order_file);
  h.add_label("context").add_string(context);
  h.add_label("optimiser").add_string(s.algorithm).add_string(s.strategy).add_uint(s.seed).add_int(s.max_iterations);
  h.add_bool(s.target_cost.has_value()).add_double(s.target_cost.value_or(0));
  const auto& b = s.bees;
  for (int v : {b.ns, b.ne, b.nb, b.nre, b.nrb, b.stlim}) h.add_int(v);
  h.add_double(b.neighbourhood).add_double(b.shrink);
  h.add_int(s.ga.population).add_double(s.ga.mutation_rate);
  h.add_int(s.pso.population).add_double(s.pso.connectivity);
  return h.hex_digest();
}

std::string format_seconds(double seconds) {
  char text[32];
  if (seconds < 60) std::snprintf(text, sizeof text, "%.1fs", seconds);
  else std::snprintf(text, sizeof text, "%dm%02ds", static_cast<int>(seconds) / 60, static_cast<int>(seconds) % 60);
  return text;
}

// Progress on stderr: a live bar redrawn in place on a terminal, else one line per order.
class Progress {
 public:
  explicit Progress(std::size_t total) : total_(total), tty_(::isatty(2) == 1), started_(Clock::now()) {}

  void begin(std::size_t slot, const std::string& name) {
    std::lock_guard lock(mutex_);
    running_[slot] = {name, 0};
    current_ = slot;
    draw(true);
  }
  void evaluations(std::size_t slot, std::uint64_t count) {
    std::lock_guard lock(mutex_);
    running_[slot].second = count;
    current_ = slot;
    draw(false);
  }
  void end(std::size_t slot, const Row& row) {
    std::lock_guard lock(mutex_);
    running_.erase(slot);
    ++done_;
    if (!tty_) {
      std::cerr << '[' << done_ << '/' << total_ << "] " << row.file << ": " << row.status;
      if (row.skipped) std::cerr << " (unchanged, skipped)";
      if (row.grasp) std::cerr << ' ' << *row.grasp;
      if (row.cost) std::cerr << " cost " << *row.cost;
      std::cerr << ", " << row.evaluations << " evaluations, " << row.cache_hits << " cache hits, "
                << format_seconds(row.seconds);
      if (row.error) std::cerr << ": " << *row.error;
      std::cerr << std::endl;
    } else {
      if (!running_.empty()) current_ = running_.begin()->first;
      draw(true);
    }
  }
  void finish() {
    std::lock_guard lock(mutex_);
    if (tty_) std::cerr << '\n' << std::flush;
  }

 private:
  void draw(bool force) {
    if (!tty_) return;
    const auto now = Clock::now();
    if (!force && now - last_draw_ < std::chrono::milliseconds(100)) return;
    last_draw_ = now;
    const double elapsed = std::chrono::duration<double>(now - started_).count();
    constexpr int kWidth = 20;
    const int filled = total_ == 0 ? kWidth : static_cast<int>(kWidth * done_ / total_);
    std::ostringstream line;
    line << "\r\033[K[" << std::string(static_cast<std::size_t>(filled), '#')
         << std::string(static_cast<std::size_t>(kWidth - filled), '.') << "] " << done_ << '/' << total_;
    const auto it = running_.find(current_);
    if (it != running_.end()) line << "  " << it->second.first << " (" << it->second.second << " evaluations)";
    line << "  elapsed " << format_seconds(elapsed) << "  ETA ";
    if (done_ == 0) line << '?';
    else line << format_seconds(elapsed / static_cast<double>(done_) * static_cast<double>(total_ - done_));
    std::cerr << line.str() << std::flush;
  }

  std::mutex mutex_;
  std::size_t total_, done_ = 0, current_ = 0;
  bool tty_;
  Clock::time_point started_, last_draw_{};
  std::map<std::size_t, std::pair<std::string, std::uint64_t>> running_;
};

template <typename T>
nlohmann::ordered_json or_null(const std::optional<T>& value) {
  return value ? nlohmann::ordered_json(*value) : nlohmann::ordered_json(nullptr);
}

nlohmann::ordered_json row_json(const Row& r) {
  return {{"file", r.file},           {"id", or_null(r.id)},
          {"status", r.status},       {"grasp", or_null(r.grasp)},
          {"cost", or_null(r.cost)},  {"constraint_cost", or_null(r.constraint_cost)},
          {"evaluations", r.evaluations}, {"cache_hits", r.cache_hits},
          {"seconds", r.seconds},     {"skipped", r.skipped},
          {"input_hash", or_null(r.input_hash)}, {"error", or_null(r.error)}};
}

std::string markdown_cell(std::string text) {
  std::string out;
  for (char c : text) {
    if (c == '|') out += "\\|";
    else if (c == '\n') out += ' ';
    else out += c;
  }
  return out;
}

std::string summary_markdown(const std::vector<Row>& rows, const nlohmann::ordered_json& summary) {
  std::ostringstream md;
  md << "# Batch summary\n\n"
     << "`" << summary["dir"].get<std::string>() << "`, shard " << summary["shard"].get<std::string>() << ": "
     << summary["outcome"].get<std::string>() << " (exit status " << summary["exit_status"].get<int>() << ").\n\n";
  md << "| file | id | status | grasp | cost | evaluations | cache hits | seconds | error |\n"
     << "| --- | --- | --- | --- | ---: | ---: | ---: | ---: | --- |\n";
  for (const Row& r : rows) {
    std::ostringstream cost;
    if (r.cost) cost << std::setprecision(10) << *r.cost;
    else if (r.constraint_cost) cost << "constraint " << *r.constraint_cost;
    md << "| " << markdown_cell(r.file) << " | " << markdown_cell(r.id.value_or("")) << " | " << r.status
       << (r.skipped ? " (skipped)" : "") << " | " << r.grasp.value_or("") << " | " << cost.str() << " | "
       << r.evaluations << " | " << r.cache_hits << " | " << std::fixed << std::setprecision(2) << r.seconds
       << std::defaultfloat << " | " << markdown_cell(r.error.value_or("")) << " |\n";
  }
  return md.str();
}

// summary.html: the same table, each order linked to its report where one was written.
std::string summary_html(const std::vector<Row>& rows, const nlohmann::ordered_json& summary, const fs::path& out) {
  using exporter::html_escape;
  std::ostringstream html;
  html << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>Batch summary</title>\n"
       << "<style>body{font-family:sans-serif;margin:1.5em}table{border-collapse:collapse}"
       << "td,th{border:1px solid #ccc;padding:.25em .5em;text-align:left}td.n{text-align:right}"
       << ".ok{color:#060}.infeasible{color:#a60}.invalid,.error{color:#a00}</style>\n</head>\n<body>\n"
       << "<h1>Batch summary</h1>\n<p><code>" << html_escape(summary["dir"].get<std::string>()) << "</code>, shard "
       << html_escape(summary["shard"].get<std::string>()) << ": " << html_escape(summary["outcome"].get<std::string>())
       << " (exit status " << summary["exit_status"].get<int>() << ").</p>\n<table>\n<tr><th>file</th><th>id</th>"
       << "<th>status</th><th>grasp</th><th>cost</th><th>evaluations</th><th>cache hits</th><th>seconds</th><th>error</th></tr>\n";
  for (const Row& r : rows) {
    std::ostringstream cost;
    if (r.cost) cost << std::setprecision(10) << *r.cost;
    else if (r.constraint_cost) cost << "constraint " << *r.constraint_cost;
    std::string id = html_escape(r.id.value_or(""));
    if (r.id && fs::exists(out / *r.id / "report.html")) {
      id = "<a href=\"" + html_escape(*r.id) + "/report.html\">" + id + "</a>";
    }
    html << "<tr><td>" << html_escape(r.file) << "</td><td>" << id << "</td><td class=\"" << r.status << "\">"
         << r.status << (r.skipped ? " (skipped)" : "") << "</td><td>" << html_escape(r.grasp.value_or(""))
         << "</td><td class=\"n\">" << cost.str() << "</td><td class=\"n\">" << r.evaluations
         << "</td><td class=\"n\">" << r.cache_hits << "</td><td class=\"n\">" << std::fixed << std::setprecision(2)
         << r.seconds << std::defaultfloat << "</td><td>" << html_escape(r.error.value_or("")) << "</td></tr>\n";
  }
  html << "</table>\n</body>\n</html>\n";
  return html.str();
}

void fill_from_result(Row& row, const nlohmann::ordered_json& doc) {
  row.status = doc.at("status").get<std::string>() == "optimal" ? "ok" : "infeasible";
  row.grasp = doc.at("grasp").at("label").get<std::string>();
  if (!doc.at("cost").at("total").is_null()) row.cost = doc.at("cost").at("total").get<double>();
  row.constraint_cost = doc.at("constraint_cost").get<int>();
  row.evaluations = doc.at("evaluations").get<std::uint64_t>();
  row.cache_hits = doc.at("cache_hits").get<std::uint64_t>();
}

struct Batch {
  const BatchOptions& options;
  fs::path dir, out;
  std::vector<fs::path> files;          ///< this shard's orders, relative to dir
  std::vector<std::string> duplicate_of;  ///< parallel to files: the earlier file with its id
  cache::MemoStore* store;
  int threads_per_order;
  Progress* progress;

  Row process(std::size_t slot) {
    const auto started = Clock::now();
    Row row;
    row.file = files[slot].generic_string();
    progress->begin(slot, row.file);
    const fs::path path = dir / files[slot];
    try {
      if (!duplicate_of[slot].empty()) {
        throw InputError({path.string()}, "id", "is already the id of " + duplicate_of[slot] + " in this batch");
      }
      const OrderContext context = load_order_context(path, options.root);
      row.id = context.order.id;
      OrderRunSettings settings;
      settings.optimiser = context.order.optimiser;
      settings.threads = threads_per_order;
      settings.store = store;
      settings.progress = [this, slot](std::uint64_t n) { progress->evaluations(slot, n); };
      const std::string key = context_key(*context.problem, false);
      row.input_hash = input_hash(path, key, settings.optimiser);
      const fs::path result_file = out / context.order.id / "result.json";
      if (fs::exists(result_file)) {
        try {
          const auto old = nlohmann::ordered_json::parse(read_bytes(result_file));
          if (old.value("input_hash", std::string()) == *row.input_hash) {
            fill_from_result(row, old);
            row.skipped = true;
          }
        } catch (const std::exception&) {
          // An unreadable old result is redone, not trusted.
        }
      }
      if (!row.skipped) {
        OrderRunOutcome outcome = run_order(context, settings);
        outcome.run.seconds = std::chrono::duration<double>(Clock::now() - started).count();
        auto doc = result_json(context, outcome.best, outcome.report, outcome.run);
        doc["input_hash"] = *row.input_hash;
        // result.json is written last: it marks the order done for a resumed batch.
        write_order_outputs(context, outcome.best, outcome.report, doc, result_file.parent_path());
        write_file_atomically(result_file, doc.dump(2) + "\n");
        fill_from_result(row, doc);
      }
    } catch (const InputError& e) {
      row.status = "invalid";
      row.error = e.what();
    } catch (const std::exception& e) {
      row.status = "error";
      row.error = std::string("internal error: ") + e.what();
    }
    row.seconds = std::chrono::duration<double>(Clock::now() - started).count();
    progress->end(slot, row);
    return row;
  }
};

int run_batch(const BatchOptions& options) {
  const auto started = Clock::now();
  const fs::path dir = options.dir;
  if (!fs::is_directory(dir)) throw InputError({options.dir}, "DIR", "is not a directory");
  if (options.out.empty()) throw InputError({"<command line>"}, "--out", "an output directory is required");
  if (options.jobs < 1) throw InputError({"<command line>"}, "--jobs", "must be at least 1");
  const auto [shard_k, shard_n] = parse_shard(options.shard);

  const std::vector<fs::path> all = discover(dir);
  // Duplicate ids are decided over the whole batch, not the shard, so every shard agrees.
  std::map<std::string, std::string> first_with_id;
  std::vector<std::string> duplicate_of_all(all.size());
  for (std::size_t i = 0; i < all.size(); ++i) {
    try {
      const std::string id = parse::load_order(dir / all[i], options.root).id;
      const auto [it, inserted] = first_with_id.emplace(id, all[i].generic_string());
      if (!inserted) duplicate_of_all[i] = it->second;
    } catch (const std::exception&) {
      // Reported when the order itself is processed.
    }
  }
  Batch batch{options, dir, options.out, {}, {}, nullptr, 1, nullptr};
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (static_cast<int>(i % static_cast<std::size_t>(shard_n)) != shard_k - 1) continue;
    batch.files.push_back(all[i]);
    batch.duplicate_of.push_back(duplicate_of_all[i]);
  }

  const int threads = options.threads > 0 ? options.threads
                                          : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int jobs = std::max(1, std::min<int>(options.jobs, static_cast<int>(std::max<std::size_t>(1, batch.files.size()))));
  batch.threads_per_order = std::max(1, threads / jobs);
  cache::MemoStore store = open_cache(options.cache);
  batch.store = &store;
  Progress progress(batch.files.size());
  batch.progress = &progress;

  std::vector<Row> rows(batch.files.size());
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    for (std::size_t slot; (slot = next.fetch_add(1)) < rows.size();) rows[slot] = batch.process(slot);
  };
  std::vector<std::thread> pool;
  for (int j = 1; j < jobs; ++j) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  progress.finish();
  store.flush();

  std::map<std::string, int> counts{{"ok", 0}, {"infeasible", 0}, {"invalid", 0}, {"error", 0}};
  int skipped = 0;
  for (const Row& r : rows) {
    ++counts[r.status];
    skipped += r.skipped ? 1 : 0;
  }
  const int status = counts["error"] > 0 ? 1 : counts["invalid"] > 0 ? 2 : 0;
  const char* outcome = status == 1   ? "some orders failed with an internal error"
                        : status == 2 ? "some orders were invalid; every valid order succeeded"
                                      : "every order succeeded";
  nlohmann::ordered_json summary;
  summary["dir"] = options.dir;
  summary["shard"] = std::to_string(shard_k) + "/" + std::to_string(shard_n);
  summary["orders"] = rows.size();
  summary["counts"] = {{"ok", counts["ok"]}, {"infeasible", counts["infeasible"]},
                       {"invalid", counts["invalid"]}, {"error", counts["error"]}, {"skipped", skipped}};
  summary["exit_status"] = status;
  summary["outcome"] = outcome;
  summary["evaluator_version"] = evaluate::kEvaluatorVersion;
  summary["seconds"] = std::chrono::duration<double>(Clock::now() - started).count();
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const Row& r : rows) list.push_back(row_json(r));
  summary["rows"] = std::move(list);
  const fs::path out = options.out;
  write_file_atomically(out / "summary.json", summary.dump(2) + "\n");
  write_file_atomically(out / "summary.md", summary_markdown(rows, summary));
  write_file_atomically(out / "summary.html", summary_html(rows, summary, out));
  std::cout << (out / "summary.json").string() << ": " << rows.size() << " orders, " << counts["ok"] << " ok, "
            << counts["infeasible"] << " infeasible, " << counts["invalid"] << " invalid, " << counts["error"]
            << " error, " << skipped << " skipped as unchanged; " << outcome << '\n';
  return status;
}

}  // namespace

void add_batch_command(CLI::App& app) {
  auto options = std::make_shared<BatchOptions>();
  CLI::App* cmd = app.add_subcommand(
      "batch", "Run every order in DIR and write OUT/<order id>/result.json, OUT/summary.json, .md and .html");
  cmd->add_option("DIR", options->dir, "directory of orders (searched recursively)")->required();
  cmd->add_option("--out", options->out, "output directory")->required();
  cmd->add_option("--cache", options->cache,
                  "evaluation cache file, or off (default: " + std::string(cache::kDefaultCachePath) + ")");
  cmd->add_option("--jobs", options->jobs, "orders run at once (default 1)");
  cmd->add_option("--threads", options->threads, "evaluation threads in all (default: all cores)");
  cmd->add_option("--shard", options->shard, "run only shard K of N: the orders with index i mod N = K-1");
  cmd->add_option("--root", options->root, "directory tree that referenced files must lie in");
  cmd->callback([options] {
    const int status = run_batch(*options);
    // The batch's outcome is its exit status; every object that holds a file (the cache) has
    // been closed by run_batch, so leaving here loses nothing.
    if (status != 0) {
      std::cout.flush();
      std::cerr.flush();
      std::exit(status);
    }
  });
}

}  // namespace pipegrasp::cli
