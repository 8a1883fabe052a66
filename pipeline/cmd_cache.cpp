// `pipegrasp cache stats|verify|vacuum|clear|merge OTHER|show ORDER --grasp G`: maintenance and
// inspection of the memo cache. Every subcommand prints one JSON object on stdout. A cache
// file that is missing or not a cache is bad input (exit 2) and is never repaired behind the
// user's back, except by `clear`, whose purpose is a fresh cache; a merge conflict means the
// evaluator is not a pure function of its key, which is a bug (exit 1). `show` reads the
// order as `run` does and looks its grasp up under the keys `run` would use.

#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "cache/memo_store.hpp"
#include "cache_keys.hpp"
#include "commands.hpp"
#include "core/input_error.hpp"
#include "order_context.hpp"
#include "result_json.hpp"

namespace pipegrasp::cli {
namespace {

namespace pc = pipegrasp::cache;
using nlohmann::json;

struct CacheOptions {
  std::string file{pc::kDefaultCachePath};
  std::string other;
  std::string order, grasp, root;  // show
  bool single_ik = false;          // show
};

pc::MemoStore open_store(const CacheOptions& options, bool create, bool recover) {
  if (options.file == "off") {
    throw InputError({"<command line>"}, "--cache", "\"off\" names no cache to maintain");
  }
  pc::MemoStoreOptions store_options;
  store_options.create_if_missing = create;
  store_options.recover = recover;
  try {
    pc::MemoStore store = pc::MemoStore::open(options.file, store_options);
    for (const auto& warning : store.warnings())
      std::cerr << "pipegrasp: warning: " << warning << '\n';
    return store;
  } catch (const pc::CacheFileError& e) {
    throw InputError({options.file}, "--cache", e.what());
  }
}

json to_json(const pc::Stats& s) {
  return {{"path", s.path},
          {"schema_version", s.schema_version},
          {"records",
           {{"grasp_evaluation", s.grasp_evaluations},
            {"deformation", s.deformations},
            {"certified_result", s.certified_results}}},
          {"contexts", s.contexts},
          {"page_size", s.page_size},
          {"page_count", s.page_count},
          {"freelist_pages", s.freelist_pages},
          {"file_bytes", s.file_bytes},
          {"wal_bytes", s.wal_bytes},
          {"journal_mode", s.journal_mode}};
}

void print(const json& j) { std::cout << j.dump(2) << '\n'; }

// The stored record of one kind under (context, index), decoded by `decode`; null when absent,
// {"undecodable": bytes} when it is not a record of this version (the run re-evaluates it).
template <typename Decode>
json show_record(pc::MemoStore& store, pc::RecordKind kind, const std::string& context, std::uint64_t index,
                 const Decode& decode) {
  const auto value = store.get(kind, context, static_cast<std::int64_t>(index));
  json doc{{"context", context}, {"index", index}};
  if (!value) {
    doc["stored"] = false;
    return doc;
  }
  doc["stored"] = true;
  doc["bytes"] = value->size();
  if (!decode(*value, doc)) doc["undecodable"] = true;
  return doc;
}

// `cache show`: what the cache holds for one grasp of an order, as the run would look it up.
json show(pc::MemoStore& store, const CacheOptions& options) {
  namespace ev = pipegrasp::evaluate;
  const OrderContext context = load_order_context(options.order, options.root);
  const ev::Problem& problem = *context.problem;
  const frame::GridGrasp g = parse_grasp_label(options.grasp, problem.pipe(), problem.grid(), "--grasp");
  const std::string grasp_context = context_key(problem, options.single_ik);
  json evaluation = show_record(
      store, pc::RecordKind::grasp_evaluation, grasp_context, problem.grid().index_of(g),
      [&](const std::string& bytes, json& doc) {
        const std::optional<ev::EvaluationRecord> e = ev::decode_evaluation(bytes, problem.robot().joint_count());
        if (!e || e->waypoints.size() != problem.waypoint_count()) return false;
        doc["constraint_cost"] = e->score.constraint_cost;
        doc["total"] = e->score.total;
        for (const ev::ObjectiveDefinition& objective : ev::kObjectives) {
          doc[std::string(objective.value_key)] = e->score.objectives[objective.objective];
        }
        json statuses = json::array();
        for (ev::WaypointStatus w : e->waypoints) statuses.push_back(waypoint_status_name(w));
        doc["waypoints"] = statuses;
        json cut = json::array();
        for (std::size_t i = 0; i < e->cut_segments.size(); ++i) {
          if (e->cut_segments[i]) cut.push_back(std::to_string(i) + "->" + std::to_string(i + 1));
        }
        doc["cut_segments"] = cut;
        doc["approach_failed"] = e->approach_failed;
        json path = json::array();
        for (const auto& q : e->path) path.push_back(json(std::vector<double>(q.begin(), q.end())));
        doc["path_rad"] = path;
        return true;
      });
  json deformation = show_record(
      store, pc::RecordKind::deformation, deformation_context_key(problem), problem.grid().position_index(g),
      [&](const std::string& bytes, json& doc) {
        const std::optional<fea::PositionDeformation> d = decode_deformation(bytes, problem.waypoint_count());
        if (!d) return false;
        doc["o2_mm"] = d->o2_mm;
        doc["max_deform_mm"] = d->max_deform_mm;
        return true;
      });
  return {{"path", options.file},
          {"order", options.order},
          {"grasp", problem.grid().label(problem.pipe(), g)},
          {"single_ik", options.single_ik},
          {"grasp_evaluation", evaluation},
          {"deformation", deformation}};
}

}  // namespace

void add_cache_command(CLI::App& app) {
  auto options = std::make_shared<CacheOptions>();
  CLI::App* cmd = app.add_subcommand("cache", "Inspect and maintain the evaluation cache");
  cmd->require_subcommand(1);
  // Accepted before or after the action: `cache --cache F stats` and `cache stats --cache F`.
  cmd->fallthrough();
  cmd->add_option("--cache", options->file,
                  "cache file (default: " + std::string(pc::kDefaultCachePath) + ")");

  cmd->add_subcommand("stats", "Print record counts and file size as JSON")->callback([options] {
    pc::MemoStore store = open_store(*options, false, false);
    print(to_json(store.stats()));
  });

  cmd->add_subcommand("verify", "Run SQLite's integrity check and the schema check")
      ->callback([options] {
        pc::MemoStore store = open_store(*options, false, false);
        const pc::VerifyReport report = store.verify();
        print({{"path", options->file}, {"ok", report.ok}, {"messages", report.messages}});
        if (!report.ok) {
          throw InputError({options->file}, "--cache",
                           "the cache file failed verification (" + report.messages.front() +
                               "); `pipegrasp cache clear` starts a fresh one");
        }
      });

  cmd->add_subcommand("vacuum", "Rebuild the file without free pages")->callback([options] {
    pc::MemoStore store = open_store(*options, false, false);
    const auto before = store.stats();
    store.vacuum();
    const auto after = store.stats();
    print({{"path", options->file},
           {"bytes_before", before.file_bytes + before.wal_bytes},
           {"bytes_after", after.file_bytes + after.wal_bytes}});
  });

  cmd->add_subcommand("clear", "Delete every record (a bad file is moved aside instead)")
      ->callback([options] {
        pc::MemoStore store = open_store(*options, false, true);
        const auto before = store.stats();
        store.clear();
        print({{"path", options->file},
               {"removed",
                {{"grasp_evaluation", before.grasp_evaluations},
                 {"deformation", before.deformations},
                 {"certified_result", before.certified_results}}}});
      });

  CLI::App* show_cmd =
      cmd->add_subcommand("show", "Print the cached evaluation of one grasp of an order and its position's O2");
  show_cmd->add_option("ORDER", options->order, "order file (YAML)")->required();
  show_cmd->add_option("--grasp", options->grasp, "SECTION:LEN_MM:PHI_DEG:THETA_DEG, e.g. S4:79:-155:180")
      ->required();
  show_cmd->add_flag("--single-ik", options->single_ik, "the record of a --single-ik run");
  show_cmd->add_option("--root", options->root, "directory tree that referenced files must lie in");
  show_cmd->callback([options] {
    pc::MemoStore store = open_store(*options, false, false);
    print(show(store, *options));
  });

  CLI::App* merge = cmd->add_subcommand("merge", "Add every record of OTHER that this cache lacks");
  merge->add_option("OTHER", options->other, "cache file to merge in (read only)")->required();
  merge->callback([options] {
    pc::MemoStore store = open_store(*options, true, false);
    pc::MergeReport report;
    try {
      report = store.merge(options->other);
    } catch (const pc::CacheFileError& e) {
      throw InputError({options->other}, "OTHER", e.what());
    }
    json conflicts = json::array();
    for (const auto& c : report.conflicts) {
      conflicts.push_back(
          {{"kind", pc::to_string(c.kind)}, {"context", c.context}, {"index", c.index}});
    }
    print({{"path", options->file},
           {"other", options->other},
           {"added",
            {{"grasp_evaluation", report.added_grasp_evaluations},
             {"deformation", report.added_deformations},
             {"certified_result", report.added_certified_results}}},
           {"already_present", report.already_present},
           {"conflict_count", report.conflict_count},
           {"conflicts", conflicts}});
    if (report.conflict_count > 0) {
      throw std::runtime_error(
          std::to_string(report.conflict_count) +
          " records have different values in the two caches under the same key; kept this "
          "cache's values. Equal keys must mean equal results: the evaluator version was not "
          "bumped after a change, or an evaluation is not deterministic");
    }
  });
}

}  // namespace pipegrasp::cli
