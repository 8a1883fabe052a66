// `pipegrasp cache ...` run as a user runs it: exit statuses, JSON on stdout, messages on stderr.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cache/memo_store.hpp"
#include "test_support.hpp"

namespace pipegrasp::cache {
namespace {

namespace fs = std::filesystem;
using testing::scratch_dir;
using testing::test_context;
using testing::test_value;

struct CliRun {
  int status = -1;
  std::string out, err;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Runs `pipegrasp ARGS` in `cwd`, bounded by timeout(1).
CliRun pipegrasp(const fs::path& cwd, const std::string& args) {
  const fs::path out = cwd / "stdout.txt", err = cwd / "stderr.txt";
  const std::string command = "cd '" + cwd.string() +
                              "' && timeout 60 '" PIPEGRASP_BINARY_DIR "/pipegrasp' " + args +
                              " >'" + out.string() + "' 2>'" + err.string() + "'";
  const int raw = std::system(command.c_str());
  CliRun r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

void fill(const fs::path& file, int first, int count, const std::string& override_value = {}) {
  MemoStore store = MemoStore::open(file);
  const std::string ctx = test_context(0);
  for (int i = first; i < first + count; ++i) {
    store.put(
        RecordKind::grasp_evaluation, ctx, i,
        override_value.empty() ? test_value(RecordKind::grasp_evaluation, ctx, i) : override_value);
  }
  store.put(RecordKind::deformation, ctx, first, test_value(RecordKind::deformation, ctx, first));
}

TEST(CacheCli, StatsOfTheDefaultFile) {
  const auto dir = scratch_dir("CacheCli.Stats");
  fill(dir / kDefaultCachePath, 0, 25);
  const CliRun r = pipegrasp(dir, "cache stats");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["records"]["grasp_evaluation"], 25);
  EXPECT_EQ(j["records"]["deformation"], 1);
  EXPECT_EQ(j["contexts"], 1);
  EXPECT_EQ(j["schema_version"], kSchemaVersion);
  EXPECT_GT(j["file_bytes"].get<int>(), 0);
  // --cache before or after the action.
  EXPECT_EQ(pipegrasp(dir, "cache --cache cache/pipegrasp.sqlite stats").status, 0);
  EXPECT_EQ(pipegrasp(dir, "cache stats --cache cache/pipegrasp.sqlite").status, 0);
}

TEST(CacheCli, MissingOrBadCacheIsBadInput) {
  const auto dir = scratch_dir("CacheCli.Missing");
  for (const char* action : {"stats", "verify", "vacuum", "clear"}) {
    const CliRun r = pipegrasp(dir, std::string("cache ") + action + " --cache none.sqlite");
    EXPECT_EQ(r.status, 2) << action;
    EXPECT_NE(r.err.find("none.sqlite"), std::string::npos) << r.err;
  }
  EXPECT_FALSE(fs::exists(dir / "none.sqlite"));
  std::ofstream(dir / "garbage.sqlite") << std::string(5000, 'g');
  const CliRun r = pipegrasp(dir, "cache verify --cache garbage.sqlite");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("not a usable cache"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(dir / "garbage.sqlite"), std::string(5000, 'g')) << "verify must not repair";
  EXPECT_EQ(pipegrasp(dir, "cache stats --cache off").status, 2);
}

TEST(CacheCli, VerifyVacuumClear) {
  const auto dir = scratch_dir("CacheCli.Maintenance");
  fill(dir / "c.sqlite", 0, 50);
  CliRun r = pipegrasp(dir, "cache verify --cache c.sqlite");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["ok"], true);
  EXPECT_EQ(pipegrasp(dir, "cache vacuum --cache c.sqlite").status, 0);
  r = pipegrasp(dir, "cache clear --cache c.sqlite");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["removed"]["grasp_evaluation"], 50);
  r = pipegrasp(dir, "cache stats --cache c.sqlite");
  EXPECT_EQ(nlohmann::json::parse(r.out)["records"]["grasp_evaluation"], 0);
}

TEST(CacheCli, ClearMovesABadFileAsideWithAWarning) {
  const auto dir = scratch_dir("CacheCli.ClearBad");
  std::ofstream(dir / "c.sqlite") << std::string(5000, 'g');
  const CliRun r = pipegrasp(dir, "cache clear --cache c.sqlite");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("warning"), std::string::npos);
  EXPECT_NE(r.err.find("moved it aside"), std::string::npos) << r.err;
}

TEST(CacheCli, Merge) {
  const auto dir = scratch_dir("CacheCli.Merge");
  fill(dir / "a.sqlite", 0, 30);
  fill(dir / "b.sqlite", 20, 30);
  CliRun r = pipegrasp(dir, "cache merge b.sqlite --cache a.sqlite");
  ASSERT_EQ(r.status, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["added"]["grasp_evaluation"], 20);
  EXPECT_EQ(j["already_present"], 10);
  EXPECT_EQ(j["conflict_count"], 0);
  // Into a file that does not exist yet: the shard-merge case.
  r = pipegrasp(dir, "cache merge a.sqlite --cache merged.sqlite");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(MemoStore::open(dir / "merged.sqlite").dump(),
            MemoStore::open(dir / "a.sqlite").dump());

  EXPECT_EQ(pipegrasp(dir, "cache merge missing.sqlite --cache a.sqlite").status, 2);
  std::ofstream(dir / "notes.txt") << "not a cache";
  r = pipegrasp(dir, "cache merge notes.txt --cache a.sqlite");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("notes.txt"), std::string::npos) << r.err;
  EXPECT_EQ(pipegrasp(dir, "cache merge --cache a.sqlite").status, 2) << "OTHER is required";

  fill(dir / "conflicting.sqlite", 0, 3, "a different value");
  r = pipegrasp(dir, "cache merge conflicting.sqlite --cache a.sqlite");
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(nlohmann::json::parse(r.out)["conflict_count"], 3);
  EXPECT_NE(r.err.find("different values"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace pipegrasp::cache
