#include "cache/memo_store.hpp"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <thread>
#include <vector>

#include "test_support.hpp"

namespace pipegrasp::cache {
namespace {

using testing::scratch_dir;
using testing::test_context;
using testing::test_value;

constexpr RecordKind kEval = RecordKind::grasp_evaluation;
constexpr RecordKind kDef = RecordKind::deformation;

TEST(MemoStore, PutGetRoundTripAcrossReopen) {
  const auto file = scratch_dir("MemoStore.RoundTrip") / "c.sqlite";
  const std::string ctx = test_context(0);
  std::string binary("\0\1\2\xff value with NULs", 20);
  {
    MemoStore store = MemoStore::open(file);
    EXPECT_TRUE(store.enabled());
    EXPECT_TRUE(store.warnings().empty());
    store.put(kEval, ctx, 7, binary);
    store.put(kDef, ctx, 7, "deformation 7");
    store.put(kEval, ctx, -1, "");
    EXPECT_EQ(store.get(kEval, ctx, 7), binary);  // read-your-writes before flush
  }                                               // destructor flushes
  MemoStore store = MemoStore::open(file);
  EXPECT_EQ(store.get(kEval, ctx, 7), binary);
  EXPECT_EQ(store.get(kDef, ctx, 7), "deformation 7");
  EXPECT_EQ(store.get(kEval, ctx, -1), "");
  EXPECT_EQ(store.get(kDef, ctx, 8), std::nullopt);
  EXPECT_EQ(store.get(kEval, test_context(1), 7), std::nullopt);
  const Stats s = store.stats();
  EXPECT_EQ(s.grasp_evaluations, 2u);
  EXPECT_EQ(s.deformations, 1u);
  EXPECT_EQ(s.contexts, 1u);
  EXPECT_EQ(s.schema_version, kSchemaVersion);
  EXPECT_EQ(s.journal_mode, "wal");
  EXPECT_GT(s.page_count, 0u);
  EXPECT_GT(s.file_bytes, 0u);
}

TEST(MemoStore, RejectsMalformedContextKeys) {
  MemoStore store = MemoStore::open(":memory:");
  EXPECT_THROW(store.put(kEval, "robot.urdf", 0, "x"), std::invalid_argument);
  EXPECT_THROW((void)store.get(kEval, "ABCDEF", 0), std::invalid_argument);
}

TEST(MemoStore, HitsAndMissesAreCounted) {
  MemoStore store = MemoStore::open(":memory:");
  const std::string ctx = test_context(0);
  for (int i = 0; i < 10; ++i) store.put(kEval, ctx, i, test_value(kEval, ctx, i));
  store.flush();
  for (int i = 0; i < 15; ++i) (void)store.get(kEval, ctx, i);
  const std::vector<std::int64_t> many = {3, 4, 100, 9};
  const auto values = store.get_many(kEval, ctx, many);
  ASSERT_EQ(values.size(), 4u);
  EXPECT_EQ(values[0], test_value(kEval, ctx, 3));
  EXPECT_EQ(values[2], std::nullopt);
  EXPECT_EQ(values[3], test_value(kEval, ctx, 9));
  const Counters c = store.counters();
  EXPECT_EQ(c.hits, 13u);
  EXPECT_EQ(c.misses, 6u);
  EXPECT_EQ(c.puts, 10u);
  EXPECT_EQ(c.records_written, 10u);
}

TEST(MemoStore, GetManySeesUnflushedAndUnknownContext) {
  MemoStore store = MemoStore::open(":memory:");
  const std::string ctx = test_context(3);
  store.put(kDef, ctx, 2, "two");
  const std::vector<std::int64_t> many = {1, 2};
  const auto values = store.get_many(kDef, ctx, many);
  EXPECT_EQ(values[0], std::nullopt);
  EXPECT_EQ(values[1], "two");
}

TEST(MemoStore, PutsAreBatchedIntoOneTransaction) {
  const auto file = scratch_dir("MemoStore.Batching") / "c.sqlite";
  MemoStoreOptions options;
  options.flush_every = 1000;
  MemoStore store = MemoStore::open(file, options);
  const std::string ctx = test_context(0);
  const auto before = store.counters().transactions;
  for (int i = 0; i < 999; ++i) store.put(kEval, ctx, i, test_value(kEval, ctx, i));
  EXPECT_EQ(store.counters().transactions, before)
      << "nothing may be written before the batch is full";
  EXPECT_EQ(store.pending(), 999u);
  store.put(kEval, ctx, 999, test_value(kEval, ctx, 999));  // the 1000th: auto-flush
  EXPECT_EQ(store.counters().transactions, before + 1);
  EXPECT_EQ(store.pending(), 0u);
  for (int i = 1000; i < 2500; ++i) store.put(kEval, ctx, i, test_value(kEval, ctx, i));
  EXPECT_EQ(store.counters().transactions, before + 2);
  store.flush();
  EXPECT_EQ(store.counters().transactions, before + 3);
  store.flush();  // nothing buffered: no transaction
  EXPECT_EQ(store.counters().transactions, before + 3);

  // Seen from outside: SQLite's own count of changes on a separate connection agrees that all
  // 2500 rows arrived.
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open_v2(file.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* st = nullptr;
  ASSERT_EQ(sqlite3_prepare_v2(db, "SELECT count(*) FROM grasp_evaluations", -1, &st, nullptr),
            SQLITE_OK);
  ASSERT_EQ(sqlite3_step(st), SQLITE_ROW);
  EXPECT_EQ(sqlite3_column_int(st, 0), 2500);
  sqlite3_finalize(st);
  sqlite3_close(db);
}

TEST(MemoStore, SameKeyKeepsFirstValueAndCountsConflicts) {
  MemoStore store = MemoStore::open(":memory:");
  const std::string ctx = test_context(0);
  store.put(kEval, ctx, 1, "a");
  store.put(kEval, ctx, 1, "a");  // duplicate in the buffer: fine
  store.put(kEval, ctx, 1, "b");  // conflict in the buffer
  store.flush();
  EXPECT_EQ(store.get(kEval, ctx, 1), "a");
  const Counters c = store.counters();
  EXPECT_EQ(c.records_written, 1u);
  EXPECT_EQ(c.put_conflicts, 1u);
  EXPECT_EQ(c.put_duplicates, 0u);
}

TEST(MemoStore, DuplicateOfStoredRecordIsNotAConflict) {
  MemoStore store = MemoStore::open(":memory:");
  const std::string ctx = test_context(0);
  store.put(kEval, ctx, 1, "a");
  store.flush();
  store.put(kEval, ctx, 1, "a");
  store.flush();
  store.put(kEval, ctx, 1, "z");
  store.flush();
  const Counters c = store.counters();
  EXPECT_EQ(c.put_duplicates, 1u);
  EXPECT_EQ(c.put_conflicts, 1u);
  EXPECT_EQ(store.get(kEval, ctx, 1), "a");
}

TEST(MemoStore, DisabledStoreKeepsNothing) {
  MemoStore store = MemoStore::disabled();
  EXPECT_FALSE(store.enabled());
  const std::string ctx = test_context(0);
  store.put(kEval, ctx, 1, "a");
  store.flush();
  EXPECT_EQ(store.get(kEval, ctx, 1), std::nullopt);
  EXPECT_EQ(store.counters().misses, 1u);
  EXPECT_EQ(store.stats().grasp_evaluations, 0u);
  EXPECT_TRUE(store.verify().ok);
  EXPECT_TRUE(store.dump().empty());
  store.clear();
  store.vacuum();
}

TEST(MemoStore, StatsVerifyVacuumClear) {
  const auto file = scratch_dir("MemoStore.Maintenance") / "c.sqlite";
  MemoStore store = MemoStore::open(file);
  for (int c = 0; c < 3; ++c) {
    const std::string ctx = test_context(c);
    for (int i = 0; i < 300; ++i) {
      store.put(kEval, ctx, i, test_value(kEval, ctx, i));
      if (i % 10 == 0) store.put(kDef, ctx, i / 10, test_value(kDef, ctx, i / 10));
    }
  }
  Stats s = store.stats();
  EXPECT_EQ(s.grasp_evaluations, 900u);
  EXPECT_EQ(s.deformations, 90u);
  EXPECT_EQ(s.contexts, 3u);
  const VerifyReport ok = store.verify();
  EXPECT_TRUE(ok.ok);
  EXPECT_EQ(ok.messages, std::vector<std::string>{"ok"});
  store.clear();
  s = store.stats();
  EXPECT_EQ(s.grasp_evaluations + s.deformations + s.contexts, 0u);
  store.vacuum();
  s = store.stats();
  EXPECT_EQ(s.freelist_pages, 0u);
  EXPECT_EQ(s.wal_bytes, 0u);
  EXPECT_TRUE(store.verify().ok);
  store.put(kEval, test_context(0), 1, "after clear");
  EXPECT_EQ(store.get(kEval, test_context(0), 1), "after clear");
}

TEST(MemoStore, ThreadsShareOneStore) {
  const auto file = scratch_dir("MemoStore.Threads") / "c.sqlite";
  MemoStoreOptions options;
  options.flush_every = 64;
  MemoStore store = MemoStore::open(file, options);
  const std::string ctx = test_context(0);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      for (int i = t; i < 4000; i += 4) {
        store.put(kEval, ctx, i, test_value(kEval, ctx, i));
        EXPECT_EQ(store.get(kEval, ctx, i), test_value(kEval, ctx, i));
      }
    });
  }
  for (auto& t : threads) t.join();
  store.flush();
  const auto records = store.dump();
  ASSERT_EQ(records.size(), 4000u);
  for (const auto& r : records) EXPECT_EQ(r.value, test_value(r.kind, r.context, r.index));
}

TEST(MemoStore, MissingFileIsRefusedWhenCreationIsOff) {
  MemoStoreOptions options;
  options.create_if_missing = false;
  const auto dir = scratch_dir("MemoStore.Missing");
  EXPECT_THROW(MemoStore::open(dir / "none.sqlite", options), CacheFileError);
  EXPECT_FALSE(std::filesystem::exists(dir / "none.sqlite"));
}

TEST(MemoStore, CreatesParentDirectory) {
  const auto dir = scratch_dir("MemoStore.Parent");
  MemoStore store = MemoStore::open(dir / "cache" / "pipegrasp.sqlite");
  EXPECT_TRUE(std::filesystem::exists(dir / "cache" / "pipegrasp.sqlite"));
  EXPECT_EQ(std::string(kDefaultCachePath), "cache/pipegrasp.sqlite");
}

}  // namespace
}  // namespace pipegrasp::cache
