// `pipegrasp batch DIR --out OUT`: the nightly batch. Every order found in DIR is validated,
// optimised and written to OUT/<order id>/result.json; OUT/summary.json and OUT/summary.md list
// one row per order. One bad order never stops the others. `pipegrasp combine` makes the
// summaries of a batch's shards (--shard K/N) one summary of the whole batch (run_combine).
//
// Which files are orders: every `*.yaml` or `*.yml` file under DIR, recursively, symbolic links
// followed, except in directories named robots, cells, meshes, urdf or slurm (the documents
// orders reference) and hidden files and directories. A file there that is not a valid order is
// reported as an invalid order rather than skipped, so a typo never makes an order silently
// disappear; so is every entry the walk cannot treat as an order (a directory named *.yaml, a
// broken link named *.yaml, a link loop, a directory that leads back to an ancestor, an entry
// or directory that cannot be read). Orders are processed in the order of their paths relative
// to DIR (byte-wise), which fixes what `--shard K/N` means: the orders whose 0-based index i
// satisfies i mod N = K − 1.
//
// Before any work OUT is checked (check_output_directory: a file, read-only, full or without
// permission is bad input), the temporaries killed runs left in OUT are removed and the last
// batch's summaries too, so that a summary exists only for a batch that ended.
//
// Resuming. Each result.json carries `input_hash`, a digest of the order file's contents, its
// context key (cache_keys.hpp: robot, cell, meshes, evaluator version, ...) and the effective
// optimiser settings. A rerun skips an order whose result.json exists with the same input hash
// and redoes every other. An order's outputs are published together (publish_order_outputs:
// the old result.json removed, the programs written, the new result.json last, each file
// atomically), so a killed batch leaves either a complete result.json beside its own programs
// or none.
//
// Parallelism. `--jobs N` runs N orders at once, each with max(1, threads / N) evaluation
// threads; results do not depend on either number (ParallelEvaluator's guarantee), and rows
// are reported in path order whatever order they finish in.
//
// Signals. On SIGINT or SIGTERM no new order starts, running ones are abandoned at their next
// evaluation batch, and the cache flush and the summaries of what was done follow; a second
// signal ends the process at once. Orders not finished are `stopped` rows.
//
// Exit status: 128 + the signal (130, 143) when stopped by one, else 1 when some order failed
// with an internal error, else 2 when some order was invalid, else 0 (an infeasible order is a
// success: its result says why). summary.json's `exit_status` and `outcome` say the same. A
// cache that fails on the way (a full disk) is a warning: results do not depend on it.

#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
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
#include "core/document.hpp"
#include "core/input_error.hpp"
#include "export/report.hpp"
#include "order_context.hpp"
#include "order_outputs.hpp"
#include "order_run.hpp"
#include "progress.hpp"
#include "result_json.hpp"

namespace pipegrasp::cli {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

struct BatchOptions {
  std::string dir, out, cache{cache::kDefaultCachePath}, shard = "1/1", root;
  int jobs = 1;
  int threads = 0;
};

struct Row {
  std::string file;  ///< relative to DIR, control characters escaped
  std::optional<std::string> id;
  std::string status = "error";  ///< ok | infeasible | invalid | error | stopped
  std::optional<std::string> grasp;
  std::optional<double> cost;
  std::optional<int> constraint_cost;
  std::uint64_t evaluations = 0, cache_hits = 0;
  double seconds = 0;
  bool skipped = false;
  std::optional<std::string> input_hash;
  std::optional<std::string> error;
  /// Where OUT/<id>/ lies relative to the summary: "" for a batch's own, shard-K for a row of
  /// a combined summary.
  std::string results_dir;
};

bool skipped_directory(const fs::path& name) {
  const std::string text = name.string();
  return text.starts_with('.') || text == "robots" || text == "cells" || text == "meshes" ||
         text == "urdf" || text == "slurm";
}

bool yaml_name(const fs::path& name) {
  const std::string ext = name.extension().string();
  return ext == ".yaml" || ext == ".yml";
}

// A file the batch treats as an order, or an entry of DIR it cannot treat as one (a directory
// named *.yaml, a symbolic link loop, an unreadable directory): a row of its own, never skipped.
struct Entry {
  fs::path relative;                   ///< to DIR
  std::optional<std::string> problem;  ///< why it cannot be read as an order
};

// Walks DIR with symbolic links followed, never throwing: a directory that leads back to one
// of its ancestors (a loop) is reported and not entered, as is every entry that cannot be
// examined or read. Entries are sorted by their relative paths.
class Discovery {
 public:
  explicit Discovery(fs::path root) : root_(std::move(root)) {}

  std::vector<Entry> run() {
    walk({});
    std::sort(entries_.begin(), entries_.end(), [](const Entry& a, const Entry& b) {
      return a.relative.generic_string() < b.relative.generic_string();
    });
    return std::move(entries_);
  }

 private:
  struct Identity {
    dev_t device;
    ino_t inode;
    fs::path relative;
  };

  fs::path absolute(const fs::path& relative) const { return relative.empty() ? root_ : root_ / relative; }

  void problem(const fs::path& relative, std::string why) { entries_.push_back({relative, std::move(why)}); }

  void walk(const fs::path& relative) {
    struct stat info {};
    if (::stat(absolute(relative).c_str(), &info) != 0) {
      problem(relative, std::string("cannot read directory: ") + std::strerror(errno));
      return;
    }
    ancestors_.push_back({info.st_dev, info.st_ino, relative});
    std::error_code ec;
    fs::directory_iterator it(absolute(relative), ec);
    if (ec) {
      if (relative.empty()) {
        throw InputError({root_.string()}, "DIR", "cannot read the directory: " + ec.message());
      }
      problem(relative, "cannot read directory: " + ec.message());
    }
    std::vector<fs::path> names;
    for (fs::directory_iterator end; !ec && it != end; it.increment(ec)) names.push_back(it->path().filename());
    if (ec && !names.empty()) problem(relative, "cannot read the whole directory: " + ec.message());
    std::sort(names.begin(), names.end());
    for (const fs::path& name : names) {
      if (name.string().starts_with('.')) continue;
      visit(relative / name, name);
    }
    ancestors_.pop_back();
  }

  void visit(const fs::path& relative, const fs::path& name) {
    struct stat info {};
    if (::stat(absolute(relative).c_str(), &info) != 0) {
      const int error = errno;
      // A dangling link is an entry that is not there, unless its name says it was an order.
      if (error == ENOENT && !yaml_name(name)) return;
      problem(relative, error == ELOOP    ? std::string("symbolic link loop")
                        : error == ENOENT ? std::string("broken symbolic link")
                                          : std::string("cannot examine: ") + std::strerror(error));
      return;
    }
    if (S_ISDIR(info.st_mode)) {
      if (skipped_directory(name)) return;
      for (const Identity& ancestor : ancestors_) {
        if (ancestor.device == info.st_dev && ancestor.inode == info.st_ino) {
          problem(relative, "directory loop: this is " +
                                (ancestor.relative.empty() ? std::string("DIR itself")
                                                           : "'" + ancestor.relative.generic_string() + "'") +
                                ", which contains it (a symbolic link back up the tree); not entered");
          return;
        }
      }
      if (yaml_name(name)) problem(relative, "is a directory, not an order file");
      walk(relative);
    } else if (yaml_name(name)) {
      if (S_ISREG(info.st_mode)) entries_.push_back({relative, std::nullopt});
      else problem(relative, "not a regular file, expected an order file");
    }
  }

  fs::path root_;
  std::vector<Entry> entries_;
  std::vector<Identity> ancestors_;
};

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

// SIGINT and SIGTERM: the first asks the batch to stop, with a note on stderr; no order starts
// after it and each running one is abandoned at its next evaluation batch, then the summary of
// what was done is written. A second signal ends the process at once, as the default action
// would (results are written atomically and the cache is transactional, so nothing is torn).
std::atomic<int> stop_signal{0};
static_assert(std::atomic<int>::is_always_lock_free, "read and written in a signal handler");

extern "C" void request_stop(int signal_number) {
  if (stop_signal.exchange(signal_number) != 0) {
    std::signal(signal_number, SIG_DFL);
    std::raise(signal_number);
    return;
  }
  static const char note[] =
      "\npipegrasp: batch: stopping: no new order starts, running ones are abandoned, then the summary is "
      "written (signal again to stop at once)\n";
  (void)!::write(2, note, sizeof note - 1);
}

const char* signal_name(int signal_number) { return signal_number == SIGINT ? "SIGINT" : "SIGTERM"; }

// Installs request_stop for SIGINT and SIGTERM for the batch's lifetime.
class StopOnSignals {
 public:
  StopOnSignals() {
    stop_signal = 0;
    struct sigaction action {};
    action.sa_handler = request_stop;
    sigemptyset(&action.sa_mask);
    ::sigaction(SIGINT, &action, &old_int_);
    ::sigaction(SIGTERM, &action, &old_term_);
  }
  ~StopOnSignals() {
    ::sigaction(SIGINT, &old_int_, nullptr);
    ::sigaction(SIGTERM, &old_term_, nullptr);
  }
  StopOnSignals(const StopOnSignals&) = delete;
  StopOnSignals& operator=(const StopOnSignals&) = delete;

 private:
  struct sigaction old_int_ {}, old_term_ {};
};

// Thrown from the progress callback to abandon a running order; deliberately not a
// std::exception, so that nothing on the way mistakes it for a failure.
struct Abandoned {};

// An order's line in the progress: file, status, grasp, cost, counts, time, error.
std::string progress_line(const Row& row) {
  std::ostringstream line;
  line << row.file << ": " << row.status;
  if (row.skipped) line << " (unchanged, skipped)";
  if (row.grasp) line << ' ' << *row.grasp;
  if (row.cost) line << " cost " << *row.cost;
  line << ", " << row.evaluations << " evaluations, " << row.cache_hits << " cache hits, " << format_seconds(row.seconds);
  if (row.error) line << ": " << *row.error;
  return line.str();
}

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

// A row of a shard's summary.json, as row_json wrote it. Throws nlohmann::json's exceptions for
// anything else.
Row row_from_json(const nlohmann::ordered_json& j) {
  const auto optional_string = [&](const char* key) {
    return j.at(key).is_null() ? std::nullopt : std::optional<std::string>(j.at(key).get<std::string>());
  };
  Row r;
  r.file = j.at("file").get<std::string>();
  r.id = optional_string("id");
  r.status = j.at("status").get<std::string>();
  r.grasp = optional_string("grasp");
  if (!j.at("cost").is_null()) r.cost = j.at("cost").get<double>();
  if (!j.at("constraint_cost").is_null()) r.constraint_cost = j.at("constraint_cost").get<int>();
  r.evaluations = j.at("evaluations").get<std::uint64_t>();
  r.cache_hits = j.at("cache_hits").get<std::uint64_t>();
  r.seconds = j.at("seconds").get<double>();
  r.skipped = j.at("skipped").get<bool>();
  r.input_hash = optional_string("input_hash");
  r.error = optional_string("error");
  return r;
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
    const std::string order_dir = r.results_dir.empty() ? r.id.value_or("") : r.results_dir + "/" + r.id.value_or("");
    if (r.id && fs::exists(out / order_dir / "report.html")) {
      id = "<a href=\"" + html_escape(order_dir) + "/report.html\">" + id + "</a>";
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
  row.status = is_feasible_status(doc.at("status").get<std::string>()) ? "ok" : "infeasible";
  row.grasp = doc.at("grasp").at("label").get<std::string>();
  if (!doc.at("cost").at("total").is_null()) row.cost = doc.at("cost").at("total").get<double>();
  row.constraint_cost = doc.at("constraint_cost").get<int>();
  row.evaluations = doc.at("evaluations").get<std::uint64_t>();
  row.cache_hits = doc.at("cache_hits").get<std::uint64_t>();
}

struct Batch {
  const BatchOptions& options;
  fs::path dir, out;
  std::vector<Entry> entries;             ///< this shard's orders
  std::vector<std::string> duplicate_of;  ///< parallel to entries: the earlier file with its id
  cache::MemoStore* store;
  int threads_per_order;
  BatchProgress* progress;

  Row process(std::size_t slot) {
    const auto started = Clock::now();
    const Entry& entry = entries[slot];
    Row row;
    row.file = printable(entry.relative.generic_string());
    const fs::path path = dir / entry.relative;
    if (const int signal_number = stop_signal.load()) {
      row.status = "stopped";
      row.error = std::string("not run: the batch was stopped by ") + signal_name(signal_number);
      return row;
    }
    progress->begin(slot, row.file);
    try {
      if (entry.problem) throw InputError::about_file(path.string(), *entry.problem);
      if (!duplicate_of[slot].empty()) throw duplicate_id(path, duplicate_of[slot]);
      const OrderContext context = load_order_context(path, options.root);
      row.id = context.order.id;
      OrderRunSettings settings;
      settings.optimiser = context.order.optimiser;
      settings.threads = threads_per_order;
      settings.store = store;
      settings.progress = [this, slot](std::uint64_t n) {
        if (stop_signal.load() != 0) throw Abandoned{};
        progress->evaluations(slot, n);
      };
      const std::string key = context_key(*context.problem, false);
      row.input_hash = input_hash(path, key, settings.optimiser);
      const fs::path result_file = out / context.order.id / "result.json";
      remove_stale_temporaries(result_file.parent_path());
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
        // result.json goes last and the old one first: it marks the order done for a resumed
        // batch, and it is never beside programs of another run.
        publish_order_outputs(result_file, doc.dump(2) + "\n", [&] {
          write_order_outputs(context, outcome.best, outcome.report, doc, result_file.parent_path());
        });
        fill_from_result(row, doc);
        // The whole search came from the cache: every one of its evaluations.
        if (outcome.certified_from_cache) row.cache_hits = row.evaluations;
      }
    } catch (const Abandoned&) {
      Row abandoned;
      abandoned.file = row.file;
      abandoned.id = row.id;
      row = abandoned;
      row.status = "stopped";
      row.error = std::string("abandoned: the batch was stopped by ") + signal_name(stop_signal.load());
    } catch (const InputError& e) {
      row.status = "invalid";
      row.error = e.what();
    } catch (const std::exception& e) {
      row.status = "error";
      row.error = printable(std::string("internal error: ") + e.what());
    }
    row.seconds = std::chrono::duration<double>(Clock::now() - started).count();
    progress->end(slot, progress_line(row));
    return row;
  }

  // The order's `id` field, reported where it is written.
  static InputError duplicate_id(const fs::path& path, const std::string& first) {
    SourceLocation where{path.string()};
    std::string id;
    try {
      const Document doc = Document::load(path, "order");
      where = root_field(doc)["id"].location();
      id = "'" + root_field(doc)["id"].as_string() + "' ";
    } catch (const InputError&) {
    }
    return InputError(where, "id", id + "is already the id of " + first + " in this batch");
  }
};

// How one summary came about besides its rows: the signal that stopped it (0: none) and, for a
// combined summary, its shards and those that wrote no summary.
struct SummaryScope {
  int stopped_by = 0;
  nlohmann::ordered_json shards;       ///< null for a batch's own summary
  std::vector<std::string> missing;  ///< shards of a combined summary that wrote none
};

// Writes OUT/summary.json, .md and .html of `rows`, prints the one-line account on stdout and
// returns the exit status: 128 + the signal when stopped by one, else 1 when some order failed
// with an internal error or some shard wrote no summary, else 2 when some order was invalid,
// else 0.
int write_summaries(const fs::path& out, const std::vector<Row>& rows, const std::string& dir,
                    const std::string& shard, double seconds, const SummaryScope& scope) {
  std::map<std::string, int> counts{{"ok", 0}, {"infeasible", 0}, {"invalid", 0}, {"error", 0}, {"stopped", 0}};
  int skipped = 0;
  for (const Row& r : rows) {
    ++counts[r.status];
    skipped += r.skipped ? 1 : 0;
  }
  const int stopped_by = scope.stopped_by;
  const bool shard_lost = !scope.missing.empty();
  const int status = stopped_by != 0                       ? 128 + stopped_by
                     : counts["error"] > 0 || shard_lost ? 1
                     : counts["invalid"] > 0             ? 2
                                                         : 0;
  std::string outcome =
      stopped_by != 0 ? std::string("stopped by ") + signal_name(stopped_by) + " after " +
                            std::to_string(rows.size() - static_cast<std::size_t>(counts["stopped"])) + " of " +
                            std::to_string(rows.size()) + " orders; run the batch again to finish it"
      : counts["error"] > 0 ? "some orders failed with an internal error"
      : shard_lost          ? "some shards wrote no summary"
      : status == 2         ? "some orders were invalid; every valid order succeeded"
                            : "every order succeeded";
  for (const std::string& missing : scope.missing) {
    outcome += "; " + missing + " has no summary.json (its task failed or was killed), its orders are not listed";
  }
  nlohmann::ordered_json summary;
  summary["dir"] = dir;
  summary["shard"] = shard;
  summary["orders"] = rows.size();
  summary["counts"] = {{"ok", counts["ok"]},         {"infeasible", counts["infeasible"]},
                       {"invalid", counts["invalid"]}, {"error", counts["error"]},
                       {"stopped", counts["stopped"]}, {"skipped", skipped}};
  summary["exit_status"] = status;
  summary["outcome"] = outcome;
  summary["evaluator_version"] = evaluate::kEvaluatorVersion;
  summary["seconds"] = seconds;
  if (!scope.shards.is_null()) summary["shards"] = scope.shards;
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const Row& r : rows) {
    list.push_back(row_json(r));
    if (!r.results_dir.empty()) list.back()["results_dir"] = r.results_dir;
  }
  summary["rows"] = std::move(list);
  write_file_atomically(out / "summary.json", summary.dump(2) + "\n");
  write_file_atomically(out / "summary.md", summary_markdown(rows, summary));
  write_file_atomically(out / "summary.html", summary_html(rows, summary, out));
  std::cout << printable((out / "summary.json").string()) << ": " << rows.size() << " orders, " << counts["ok"]
            << " ok, " << counts["infeasible"] << " infeasible, " << counts["invalid"] << " invalid, "
            << counts["error"] << " error, ";
  if (counts["stopped"] > 0) std::cout << counts["stopped"] << " stopped, ";
  std::cout << skipped << " skipped as unchanged; " << outcome << '\n';
  return status;
}

// Removes OUT's summaries: a summary exists only for a batch that ended, so one killed on the
// way leaves none rather than one that disagrees with the results.
void remove_summaries(const fs::path& out) {
  std::error_code ec;
  for (const char* name : {"summary.json", "summary.md", "summary.html"}) {
    fs::remove(out / name, ec);
    if (ec) throw std::runtime_error("cannot remove the old " + (out / name).string() + ": " + ec.message());
  }
}

int run_batch(const BatchOptions& options) {
  const auto started = Clock::now();
  const fs::path dir = options.dir;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError({options.dir}, "DIR", "is not a directory");
  if (options.out.empty()) throw InputError({"<command line>"}, "--out", "an output directory is required");
  if (options.jobs < 1) throw InputError({"<command line>"}, "--jobs", "must be at least 1");
  const auto [shard_k, shard_n] = parse_shard(options.shard);
  // Before any work: a bad --out is bad input now, not an internal error per order at the end.
  const fs::path out = options.out;
  check_output_directory(out, "--out");
  StopOnSignals stop_on_signals;
  remove_stale_temporaries(out);
  remove_summaries(out);

  const std::vector<Entry> all = Discovery(dir).run();
  // Duplicate ids are decided over the whole batch, not the shard, so every shard agrees. Each
  // order is read within the read limits (core/document.hpp), so no file can stall this scan.
  std::map<std::string, std::string> first_with_id;
  std::vector<std::string> duplicate_of_all(all.size());
  for (std::size_t i = 0; i < all.size() && stop_signal.load() == 0; ++i) {
    if (all[i].problem) continue;
    try {
      const std::string id = parse::load_order(dir / all[i].relative, options.root).id;
      const auto [it, inserted] = first_with_id.emplace(id, printable(all[i].relative.generic_string()));
      if (!inserted) duplicate_of_all[i] = it->second;
    } catch (const std::exception&) {
      // Reported when the order itself is processed.
    }
  }
  Batch batch{options, dir, out, {}, {}, nullptr, 1, nullptr};
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (static_cast<int>(i % static_cast<std::size_t>(shard_n)) != shard_k - 1) continue;
    batch.entries.push_back(all[i]);
    batch.duplicate_of.push_back(duplicate_of_all[i]);
  }

  const int threads = options.threads > 0 ? options.threads
                                          : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int jobs = std::max(1, std::min<int>(options.jobs, static_cast<int>(std::max<std::size_t>(1, batch.entries.size()))));
  batch.threads_per_order = std::max(1, threads / jobs);
  // From here on warnings print above the progress block.
  BatchProgress progress = BatchProgress::for_stderr(batch.entries.size());
  progress.capture(std::cerr);
  cache::MemoStore store = open_cache(options.cache);
  batch.store = &store;
  batch.progress = &progress;

  std::vector<Row> rows(batch.entries.size());
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    for (std::size_t slot; (slot = next.fetch_add(1)) < rows.size();) rows[slot] = batch.process(slot);
  };
  std::vector<std::thread> pool;
  for (int j = 1; j < jobs; ++j) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  progress.finish();
  try {
    store.flush();
  } catch (const cache::CacheError& e) {
    // The results are complete without the cache; losing its last records costs only time.
    std::cerr << "pipegrasp: warning: cache write failed, records not stored: " << e.what() << '\n';
  }

  return write_summaries(out, rows, printable(options.dir), std::to_string(shard_k) + "/" + std::to_string(shard_n),
                         std::chrono::duration<double>(Clock::now() - started).count(), {stop_signal.load(), nullptr, {}});
}

struct CombineOptions {
  std::vector<std::string> shards;
  std::string out;
};

// `pipegrasp combine SHARD_OUT... --out OUT`: the summary of a sharded batch as one batch's,
// from the summary.json of each shard's --out, given in shard order 1 … N. Rows come in the
// batch's path order (shard K's j-th row is the batch's order j·N + K − 1), each linking its
// results where the shard wrote them. A shard without a summary (its task failed or was killed)
// makes the combined status 1; otherwise the status is what one batch of all the orders would
// have returned. Every shard summary is read before anything is written.
int run_combine(const CombineOptions& options) {
  const fs::path out = options.out;
  check_output_directory(out, "--out");
  const std::size_t n = options.shards.size();
  const std::string of_n = "/" + std::to_string(n);
  std::vector<std::vector<Row>> shard_rows(n);
  SummaryScope scope;
  scope.shards = nlohmann::ordered_json::array();
  std::optional<std::string> dir;
  double seconds = 0;
  const fs::path out_absolute = fs::weakly_canonical(fs::absolute(out));
  for (std::size_t k = 0; k < n; ++k) {
    const fs::path shard_dir = options.shards[k];
    const fs::path file = shard_dir / "summary.json";
    const std::string shard = std::to_string(k + 1) + of_n;
    const std::string relative =
        fs::weakly_canonical(fs::absolute(shard_dir)).lexically_relative(out_absolute).generic_string();
    nlohmann::ordered_json entry{{"shard", shard}, {"results_dir", relative}, {"exit_status", nullptr}};
    std::error_code ec;
    if (!fs::exists(file, ec)) {
      scope.missing.push_back("shard " + shard + " (" + printable(shard_dir.string()) + ")");
      scope.shards.push_back(entry);
      continue;
    }
    const std::string name = printable(file.string());
    nlohmann::ordered_json doc;
    try {
      doc = nlohmann::ordered_json::parse(read_bytes(file));
      if (doc.at("shard").get<std::string>() != shard) {
        throw InputError({name}, "shard",
                         "expected shard " + shard + " (give the shards' outputs in shard order), found " +
                             doc.at("shard").get<std::string>());
      }
      const std::string shard_dir_field = doc.at("dir").get<std::string>();
      if (dir && *dir != shard_dir_field) {
        throw InputError({name}, "dir", "expected a shard of the batch of " + *dir + ", found one of " + shard_dir_field);
      }
      dir = shard_dir_field;
      for (const auto& row : doc.at("rows")) {
        shard_rows[k].push_back(row_from_json(row));
        shard_rows[k].back().results_dir = relative == "." ? std::string() : relative;
      }
      const int status = doc.at("exit_status").get<int>();
      if (status >= 128) scope.stopped_by = std::max(scope.stopped_by, status - 128);
      entry["exit_status"] = status;
      seconds += doc.at("seconds").get<double>();
    } catch (const nlohmann::json::exception& e) {
      throw InputError::about_file(name, std::string("not a batch summary: ") + e.what());
    }
    scope.shards.push_back(entry);
  }
  std::vector<Row> rows;
  for (std::size_t j = 0;; ++j) {
    bool any = false;
    for (std::size_t k = 0; k < n; ++k) {
      if (j >= shard_rows[k].size()) continue;
      rows.push_back(std::move(shard_rows[k][j]));
      any = true;
    }
    if (!any) break;
  }
  remove_summaries(out);
  return write_summaries(out, rows, dir.value_or(""), "1-" + std::to_string(n) + of_n, seconds, scope);
}

// The batch's outcome is its exit status; every object that holds a file has been closed by
// then, so leaving here loses nothing.
void exit_with(int status) {
  if (status == 0) return;
  std::cout.flush();
  std::cerr.flush();
  std::exit(status);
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
  cmd->callback([options] { exit_with(run_batch(*options)); });
}

void add_combine_command(CLI::App& app) {
  auto options = std::make_shared<CombineOptions>();
  CLI::App* cmd = app.add_subcommand(
      "combine", "Combine the summaries of a sharded batch's shards (their --out, in shard order) into one in OUT");
  cmd->add_option("SHARD_OUT", options->shards, "each shard's output directory, shard 1 first")->required();
  cmd->add_option("--out", options->out, "where the combined summary.json, .md and .html go")->required();
  cmd->callback([options] { exit_with(run_combine(*options)); });
}

}  // namespace pipegrasp::cli
