// Faults: bad files on open, processes killed mid-write, several processes on one file.

#include <gtest/gtest.h>
#include <sched.h>
#include <signal.h>
#include <spawn.h>
#include <sqlite3.h>
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include <chrono>
#include <fstream>
#include <random>
#include <regex>
#include <thread>

#include "cache/memo_store.hpp"
#include "test_support.hpp"

extern char** environ;

namespace pipegrasp::cache {
namespace {

namespace fs = std::filesystem;
using testing::scratch_dir;
using testing::test_context;
using testing::test_value;

constexpr RecordKind kEval = RecordKind::grasp_evaluation;
constexpr RecordKind kDef = RecordKind::deformation;

void put_stream(MemoStore& store, int first, int count) {
  for (int c = 0; c < 2; ++c) {
    const std::string ctx = test_context(c);
    for (int i = first; i < first + count; ++i) {
      store.put(kEval, ctx, i, test_value(kEval, ctx, i));
      store.put(kDef, ctx, i, test_value(kDef, ctx, i));
    }
  }
  store.flush();
}

void make_cache(const fs::path& file, int records) {
  MemoStore store = MemoStore::open(file);
  put_stream(store, 0, records);
}  // the last connection closing checkpoints the WAL into the file and removes it

std::vector<fs::path> moved_aside(const fs::path& file) {
  const std::regex pattern(
      std::regex_replace(file.filename().string(), std::regex(R"([.])"), R"(\.)") +
      R"(\.corrupt-\d{8}T\d{6}Z(-\d+)?)");
  std::vector<fs::path> found;
  for (const auto& entry : fs::directory_iterator(file.parent_path())) {
    if (std::regex_match(entry.path().filename().string(), pattern)) found.push_back(entry.path());
  }
  return found;
}

void sql(const fs::path& file, const std::string& statements) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(file.c_str(), &db), SQLITE_OK);
  char* error = nullptr;
  const int rc = sqlite3_exec(db, statements.c_str(), nullptr, nullptr, &error);
  EXPECT_EQ(rc, SQLITE_OK) << (error ? error : "");
  sqlite3_free(error);
  sqlite3_close(db);
}

// Opens a bad file: it must be moved aside with a warning, and the fresh store must then behave
// exactly like a store that never saw the bad file.
void expect_recovery(const fs::path& file, const std::string& what) {
  SCOPED_TRACE(what);
  const auto original_size = fs::file_size(file);
  MemoStore store = MemoStore::open(file);
  ASSERT_EQ(store.warnings().size(), 1u);
  EXPECT_NE(store.warnings()[0].find("moved it aside"), std::string::npos) << store.warnings()[0];
  const auto aside = moved_aside(file);
  ASSERT_EQ(aside.size(), 1u);
  EXPECT_EQ(fs::file_size(aside[0]), original_size);
  EXPECT_TRUE(store.dump().empty());
  EXPECT_TRUE(store.verify().ok);
  put_stream(store, 5, 50);
  MemoStore fresh = MemoStore::open(":memory:");
  put_stream(fresh, 5, 50);
  EXPECT_EQ(store.dump(), fresh.dump());

  // The bad file is refused, not repaired, when recovery is off.
  MemoStoreOptions strict;
  strict.recover = false;
  EXPECT_THROW(MemoStore::open(aside[0], strict), CacheFileError);
}

TEST(MemoStoreFaults, TruncatedFilesAreMovedAside) {
  int n = 0;
  for (const std::string how : {"50 bytes", "one page", "half", "last page missing"}) {
    const auto file = scratch_dir("MemoStoreFaults.Truncated" + std::to_string(n++)) / "c.sqlite";
    make_cache(file, 1000);
    ASSERT_FALSE(fs::exists(file.string() + "-wal"));
    const auto size = fs::file_size(file);
    const std::uintmax_t cut = how == "50 bytes"   ? 50
                               : how == "one page" ? 4096
                               : how == "half"     ? size / 2
                                                   : size - 4096;
    fs::resize_file(file, cut);
    expect_recovery(file, "truncated to " + how);
  }
}

TEST(MemoStoreFaults, GarbageFileIsMovedAside) {
  const auto file = scratch_dir("MemoStoreFaults.Garbage") / "c.sqlite";
  std::mt19937 rng(7);
  std::ofstream out(file, std::ios::binary);
  for (int i = 0; i < 65536; ++i) out.put(static_cast<char>(rng() & 0xFF));
  out.close();
  expect_recovery(file, "random bytes");
}

TEST(MemoStoreFaults, GarbageAfterAValidHeaderIsMovedAside) {
  const auto file = scratch_dir("MemoStoreFaults.GarbageBody") / "c.sqlite";
  make_cache(file, 1000);
  {
    std::fstream f(file, std::ios::binary | std::ios::in | std::ios::out);
    std::mt19937 rng(11);
    f.seekp(4096 * 2);
    for (int i = 0; i < 4096 * 4; ++i) f.put(static_cast<char>(rng() & 0xFF));
  }
  expect_recovery(file, "pages overwritten with random bytes");
}

TEST(MemoStoreFaults, OtherSqliteDatabaseIsMovedAside) {
  const auto file = scratch_dir("MemoStoreFaults.OtherDb") / "c.sqlite";
  sql(file, "CREATE TABLE orders (id TEXT); INSERT INTO orders VALUES ('x');");
  expect_recovery(file, "other tables, no version");
}

TEST(MemoStoreFaults, OurVersionWithOtherTablesIsMovedAside) {
  const auto file = scratch_dir("MemoStoreFaults.WrongTables") / "c.sqlite";
  sql(file, "CREATE TABLE grasp_evaluations (k TEXT, v BLOB); PRAGMA user_version = 1;");
  expect_recovery(file, "version 1, wrong tables");
}

TEST(MemoStoreFaults, ExtraTableIsMovedAside) {
  const auto file = scratch_dir("MemoStoreFaults.ExtraTable") / "c.sqlite";
  make_cache(file, 10);
  sql(file, "CREATE TABLE notes (t TEXT);");
  expect_recovery(file, "version 1, an extra table");
}

std::string query_text(const fs::path& file, const std::string& statement) {
  sqlite3* db = nullptr;
  EXPECT_EQ(sqlite3_open(file.c_str(), &db), SQLITE_OK);
  sqlite3_stmt* s = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(db, statement.c_str(), -1, &s, nullptr), SQLITE_OK) << sqlite3_errmsg(db);
  std::string text;
  if (sqlite3_step(s) == SQLITE_ROW && sqlite3_column_text(s, 0)) {
    text = reinterpret_cast<const char*>(sqlite3_column_text(s, 0));
  }
  sqlite3_finalize(s);
  sqlite3_close(db);
  return text;
}

// quick_check reads every page but does not compare an index with its table: a cache whose
// primary-key index belongs to another table passes it and gives wrong lookups. open() must
// refuse it as `cache verify` does.
TEST(MemoStoreFaults, AnIndexThatDisagreesWithItsTableIsMovedAside) {
  const auto file = scratch_dir("MemoStoreFaults.Index") / "c.sqlite";
  {
    MemoStore store = MemoStore::open(file);
    const std::string ctx = test_context(0);
    for (int i = 0; i < 300; ++i) store.put(kEval, ctx, i, test_value(kEval, ctx, i));
    for (int i = 0; i < 100; ++i) store.put(kDef, ctx, i * 3 + 1, test_value(kDef, ctx, i * 3 + 1));
  }
  const std::string evaluations = query_text(file, "SELECT rootpage FROM sqlite_schema WHERE name = 'sqlite_autoindex_grasp_evaluations_1'");
  const std::string deformations = query_text(file, "SELECT rootpage FROM sqlite_schema WHERE name = 'sqlite_autoindex_deformations_1'");
  ASSERT_FALSE(evaluations.empty());
  ASSERT_FALSE(deformations.empty());
  sql(file, "PRAGMA writable_schema = ON; UPDATE sqlite_schema SET rootpage = " + deformations +
                " WHERE name = 'sqlite_autoindex_grasp_evaluations_1'; UPDATE sqlite_schema SET rootpage = " +
                evaluations + " WHERE name = 'sqlite_autoindex_deformations_1'; PRAGMA writable_schema = OFF;");
  ASSERT_EQ(query_text(file, "PRAGMA quick_check"), "ok") << "the damage must be one quick_check misses";
  ASSERT_NE(query_text(file, "PRAGMA integrity_check"), "ok");
  expect_recovery(file, "an index that disagrees with its table");
}

// Makes `dir` a tmpfs of `kib` KiB in a mount namespace of this process alone (each test runs
// in its own process under CTest), so nothing outside sees it or has to unmount it.
bool private_tmpfs(const fs::path& dir, int kib, std::string& why) {
  const std::string prefix = "cannot mount a small tmpfs in a private mount namespace (needs root or CAP_SYS_ADMIN): ";
  if (::unshare(CLONE_NEWNS) != 0) {
    why = prefix + "unshare: " + std::strerror(errno);
    return false;
  }
  if (::mount("none", "/", nullptr, MS_REC | MS_PRIVATE, nullptr) != 0) {
    why = prefix + "making / private: " + std::strerror(errno);
    return false;
  }
  const std::string options = "size=" + std::to_string(kib) + "k";
  if (::mount("tmpfs", dir.c_str(), "tmpfs", 0, options.c_str()) != 0) {
    why = prefix + "mount: " + std::strerror(errno);
    return false;
  }
  return true;
}

TEST(MemoStoreFaults, AFlushOnAFullDiskDropsItsRecordsAndTheStoreGoesOn) {
  const auto dir = scratch_dir("MemoStoreFaults.FullDisk") / "fs";
  fs::create_directories(dir);
  std::string why;
  if (!private_tmpfs(dir, 256, why)) GTEST_SKIP() << why;
  MemoStoreOptions options;
  options.flush_every = 1'000'000;
  MemoStore store = MemoStore::open(dir / "c.sqlite", options);
  const std::string ctx = test_context(0);
  store.put(kEval, ctx, 0, test_value(kEval, ctx, 0));
  store.flush();  // room for a little
  for (int i = 1; i < 4000; ++i) store.put(kEval, ctx, i, test_value(kEval, ctx, i));  // 800 kB
  EXPECT_THROW(store.flush(), CacheDiskFullError);
  EXPECT_EQ(store.pending(), 0u);
  EXPECT_EQ(store.counters().records_dropped, 3999u);
  EXPECT_NO_THROW(store.flush());  // nothing left to fail on
  EXPECT_EQ(store.get(kEval, ctx, 0), test_value(kEval, ctx, 0));
  EXPECT_EQ(store.get(kEval, ctx, 1), std::nullopt);
}

TEST(MemoStoreFaults, OpeningOnAFullDiskIsADiskFullError) {
  const auto dir = scratch_dir("MemoStoreFaults.FullAtOpen") / "fs";
  fs::create_directories(dir);
  std::string why;
  if (!private_tmpfs(dir, 64, why)) GTEST_SKIP() << why;
  {
    std::ofstream filler(dir / "filler", std::ios::binary);
    const std::string block(4096, 'x');
    while (filler.write(block.data(), static_cast<std::streamsize>(block.size()))) {
    }
  }
  EXPECT_THROW((void)MemoStore::open(dir / "c.sqlite"), CacheDiskFullError);
  EXPECT_THROW((void)MemoStore::open(dir / "sub" / "c.sqlite"), CacheError);
}

TEST(MemoStoreFaults, NewerVersionIsRefusedAndLeftUntouched) {
  const auto file = scratch_dir("MemoStoreFaults.Newer") / "c.sqlite";
  make_cache(file, 10);
  sql(file, "PRAGMA user_version = " + std::to_string(kSchemaVersion + 1) + ";");
  std::ifstream before_in(file, std::ios::binary);
  const std::string before((std::istreambuf_iterator<char>(before_in)), {});
  try {
    (void)MemoStore::open(file);
    FAIL() << "a newer cache must be refused";
  } catch (const CacheVersionError& e) {
    EXPECT_NE(std::string(e.what()).find("newer"), std::string::npos) << e.what();
  }
  std::ifstream after_in(file, std::ios::binary);
  const std::string after((std::istreambuf_iterator<char>(after_in)), {});
  EXPECT_EQ(before, after);
  EXPECT_TRUE(moved_aside(file).empty());
}

// A cache of schema version 1 (no certified results) is migrated in place: every record kept,
// the new table added, no lock file left beside it; merging a version-1 file works too.
TEST(MemoStoreFaults, VersionOneIsMigratedWithItsRecords) {
  const auto dir = scratch_dir("MemoStoreFaults.VersionOne");
  const auto file = dir / "c.sqlite";
  make_cache(file, 10);
  std::vector<Record> records;
  {
    MemoStore store = MemoStore::open(file);
    records = store.dump();
  }
  sql(file, "DROP TABLE certified_results; PRAGMA user_version = 1;");
  fs::copy_file(file, dir / "old.sqlite");
  {
    MemoStore store = MemoStore::open(file);
    EXPECT_TRUE(store.warnings().empty());
    EXPECT_EQ(store.stats().schema_version, kSchemaVersion);
    EXPECT_TRUE(store.verify().ok);
    EXPECT_EQ(store.dump(), records);
    store.put(RecordKind::certified_result, test_context(0), 2, "certified");
  }
  EXPECT_TRUE(moved_aside(file).empty());
  EXPECT_FALSE(fs::exists(dir / "c.sqlite.lock"));
  MemoStore fresh = MemoStore::open(dir / "fresh.sqlite");
  const MergeReport merged = fresh.merge(dir / "old.sqlite");
  EXPECT_EQ(merged.added_grasp_evaluations + merged.added_deformations, records.size());
  EXPECT_EQ(merged.added_certified_results, 0u);
  MemoStore reopened = MemoStore::open(file);
  EXPECT_EQ(reopened.get(RecordKind::certified_result, test_context(0), 2), "certified");
  // A version-1 file whose tables are not version 1's is moved aside like any other bad file.
  const auto wrong = dir / "wrong.sqlite";
  make_cache(wrong, 1);
  sql(wrong, "PRAGMA user_version = 1;");  // it has version 2's extra table
  MemoStore recovered = MemoStore::open(wrong);
  EXPECT_EQ(recovered.warnings().size(), 1u);
  EXPECT_EQ(moved_aside(wrong).size(), 1u);
}

TEST(MemoStoreFaults, EmptyFileIsAFreshCache) {
  const auto file = scratch_dir("MemoStoreFaults.Empty") / "c.sqlite";
  std::ofstream{file};
  MemoStore store = MemoStore::open(file);
  EXPECT_TRUE(store.warnings().empty());
  put_stream(store, 0, 3);
  EXPECT_EQ(store.dump().size(), 12u);
}

// Starts the writer helper; returns its pid.
pid_t spawn_writer(const fs::path& file, long first, long count, long batch, bool forever) {
  std::vector<std::string> args = {CACHE_TEST_WRITER, file.string(), std::to_string(first),
                                   std::to_string(count), std::to_string(batch)};
  if (forever) args.push_back("forever");
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, CACHE_TEST_WRITER, nullptr, nullptr, argv.data(), environ);
  EXPECT_EQ(rc, 0) << "cannot start " << CACHE_TEST_WRITER;
  return pid;
}

int wait_exit(pid_t pid) {
  int status = 0;
  EXPECT_EQ(waitpid(pid, &status, 0), pid);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
}

// Every record present is the value its key implies, and the file passes integrity_check.
std::size_t check_intact(const fs::path& file) {
  MemoStoreOptions strict;
  strict.recover = false;
  MemoStore store = MemoStore::open(file, strict);  // throws if the file went bad
  EXPECT_TRUE(store.warnings().empty());
  const VerifyReport report = store.verify();
  EXPECT_TRUE(report.ok) << report.messages.front();
  const auto records = store.dump();
  std::size_t bad = 0;
  for (const auto& r : records) bad += r.value != test_value(r.kind, r.context, r.index);
  EXPECT_EQ(bad, 0u);
  return records.size();
}

TEST(MemoStoreFaults, KilledWriterLeavesAnIntactCache) {
  const auto file = scratch_dir("MemoStoreFaults.Kill") / "c.sqlite";
  std::mt19937 rng(20240607);  // fixed: the kill points are the same on every run
  std::uniform_int_distribution<int> delay_ms(0, 250);
  std::size_t previous = 0;
  int kills = 0;
  for (int round = 0; round < 14; ++round) {
    // Batches of 64 records, 4 records per index: a commit every 16 indices, so kills land
    // before, inside and between transactions (and, for short delays, during open/creation).
    const pid_t pid = spawn_writer(file, round * 1'000'000L, 400, 64, true);
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms(rng)));
    ASSERT_EQ(::kill(pid, SIGKILL), 0);
    const int status = wait_exit(pid);
    kills += status == -SIGKILL;
    if (!fs::exists(file)) continue;  // killed before it created the file
    const std::size_t now = check_intact(file);
    EXPECT_GE(now, previous) << "committed records must survive a kill";
    previous = now;
  }
  EXPECT_GE(kills, 10);
  EXPECT_GT(previous, 0u) << "no kill happened after a commit: make the delays longer";
  EXPECT_TRUE(moved_aside(file).empty());
}

TEST(MemoStoreFaults, ConcurrentWriterProcessesShareOneFile) {
  const auto file = scratch_dir("MemoStoreFaults.Concurrent") / "c.sqlite";
  // Four processes race to create the file, then write overlapping index ranges in small
  // transactions; overlapping keys carry equal values, so nothing may conflict.
  constexpr int kProcesses = 4;
  constexpr long kCount = 1500, kStride = 500;
  std::vector<pid_t> pids;
  for (int p = 0; p < kProcesses; ++p)
    pids.push_back(spawn_writer(file, p * kStride, kCount, 40, false));
  for (const pid_t pid : pids) EXPECT_EQ(wait_exit(pid), 0) << "a writer failed (see its stderr)";
  const std::size_t expected = 4 * static_cast<std::size_t>((kProcesses - 1) * kStride + kCount);
  EXPECT_EQ(check_intact(file), expected);
  MemoStore store = MemoStore::open(file);
  for (long i = 0; i < (kProcesses - 1) * kStride + kCount; ++i) {
    ASSERT_EQ(store.get(kEval, test_context(1), i), test_value(kEval, test_context(1), i));
  }
}

}  // namespace
}  // namespace pipegrasp::cache
