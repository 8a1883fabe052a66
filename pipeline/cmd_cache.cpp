// `pipegrasp cache stats|verify|vacuum|clear|merge OTHER`: maintenance of the memo cache.
// Every subcommand prints one JSON object on stdout. A cache file that is missing or not a
// cache is bad input (exit 2) and is never repaired behind the user's back, except by `clear`,
// whose purpose is a fresh cache; a merge conflict means the evaluator is not a pure function
// of its key, which is a bug (exit 1).

#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "cache/memo_store.hpp"
#include "commands.hpp"
#include "core/input_error.hpp"

namespace pipegrasp::cli {
namespace {

namespace pc = pipegrasp::cache;
using nlohmann::json;

struct CacheOptions {
  std::string file{pc::kDefaultCachePath};
  std::string other;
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
          {"records", {{"grasp_evaluation", s.grasp_evaluations}, {"deformation", s.deformations}}},
          {"contexts", s.contexts},
          {"page_size", s.page_size},
          {"page_count", s.page_count},
          {"freelist_pages", s.freelist_pages},
          {"file_bytes", s.file_bytes},
          {"wal_bytes", s.wal_bytes},
          {"journal_mode", s.journal_mode}};
}

void print(const json& j) { std::cout << j.dump(2) << '\n'; }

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
                 {"deformation", before.deformations}}}});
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
             {"deformation", report.added_deformations}}},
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
