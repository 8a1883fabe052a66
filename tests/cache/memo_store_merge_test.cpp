// merge(): caches made by different machines (or shards) union into one, conflict-free.

#include <gtest/gtest.h>

#include <fstream>

#include "cache/memo_store.hpp"
#include "test_support.hpp"

namespace pipegrasp::cache {
namespace {

namespace fs = std::filesystem;
using testing::scratch_dir;
using testing::test_context;
using testing::test_value;

constexpr RecordKind kEval = RecordKind::grasp_evaluation;
constexpr RecordKind kDef = RecordKind::deformation;

// Two overlapping streams, as two shards of a batch sharing some orders would produce.
void stream_a(MemoStore& s) {
  for (int c = 0; c < 3; ++c) {
    for (int i = 0; i < 200; ++i)
      s.put(kEval, test_context(c), i, test_value(kEval, test_context(c), i));
    for (int i = 0; i < 20; ++i)
      s.put(kDef, test_context(c), i, test_value(kDef, test_context(c), i));
  }
  s.flush();
}
void stream_b(MemoStore& s) {
  for (int c = 2; c < 5; ++c) {
    for (int i = 100; i < 350; ++i)
      s.put(kEval, test_context(c), i, test_value(kEval, test_context(c), i));
    for (int i = 10; i < 30; ++i)
      s.put(kDef, test_context(c), i, test_value(kDef, test_context(c), i));
  }
  s.flush();
}

struct Files {
  fs::path a, b, both;
};

Files make_files(const std::string& name) {
  const auto dir = scratch_dir(name);
  Files f{dir / "a.sqlite", dir / "b.sqlite", dir / "both.sqlite"};
  {
    MemoStore a = MemoStore::open(f.a);
    stream_a(a);
    MemoStore b = MemoStore::open(f.b);
    stream_b(b);
    MemoStore both = MemoStore::open(f.both);
    stream_a(both);
    stream_b(both);
  }
  return f;
}

TEST(MemoStoreMerge, UnionEqualsAStoreThatReceivedBothStreams) {
  const Files f = make_files("MemoStoreMerge.Union");
  MemoStore a = MemoStore::open(f.a);
  const MergeReport report = a.merge(f.b);
  EXPECT_EQ(report.conflict_count, 0u);
  EXPECT_TRUE(report.conflicts.empty());
  // Overlap: context 2, grasps 100..199 and deformations 10..19.
  EXPECT_EQ(report.already_present, 100u + 10u);
  EXPECT_EQ(report.added_grasp_evaluations, 3u * 250u - 100u);
  EXPECT_EQ(report.added_deformations, 3u * 20u - 10u);
  MemoStore both = MemoStore::open(f.both);
  EXPECT_EQ(a.dump(), both.dump());
  EXPECT_EQ(a.stats().contexts, 5u);
  EXPECT_TRUE(a.verify().ok);
}

TEST(MemoStoreMerge, MergingTwiceIsIdempotent) {
  const Files f = make_files("MemoStoreMerge.Twice");
  MemoStore a = MemoStore::open(f.a);
  a.merge(f.b);
  const auto once = a.dump();
  const MergeReport again = a.merge(f.b);
  EXPECT_EQ(again.added_grasp_evaluations + again.added_deformations, 0u);
  EXPECT_EQ(again.conflict_count, 0u);
  EXPECT_EQ(a.dump(), once);
}

TEST(MemoStoreMerge, MergeIsCommutative) {
  const Files f = make_files("MemoStoreMerge.Commutative");
  MemoStore a = MemoStore::open(f.a);
  MemoStore b = MemoStore::open(f.b);
  // Snapshot b before a absorbs it, by copying the file.
  const fs::path b_copy = f.b.parent_path() / "b_copy.sqlite";
  b.flush();
  fs::copy_file(f.b, b_copy);
  a.merge(f.b);
  MemoStore b2 = MemoStore::open(b_copy);
  EXPECT_TRUE(b2.warnings().empty());
  const fs::path a_original = f.a.parent_path() / "a_original.sqlite";
  {
    MemoStore fresh_a = MemoStore::open(a_original);
    stream_a(fresh_a);
  }
  b2.merge(a_original);
  EXPECT_EQ(a.dump(), b2.dump());
}

TEST(MemoStoreMerge, ConflictingValueIsReportedAndNotOverwritten) {
  const auto dir = scratch_dir("MemoStoreMerge.Conflict");
  const std::string ctx = test_context(0);
  {
    MemoStore other = MemoStore::open(dir / "other.sqlite");
    other.put(kEval, ctx, 1, "other value");
    other.put(kEval, ctx, 2, test_value(kEval, ctx, 2));
    other.put(kDef, ctx, 3, "new");
  }
  MemoStore store = MemoStore::open(dir / "main.sqlite");
  store.put(kEval, ctx, 1, test_value(kEval, ctx, 1));
  store.put(kEval, ctx, 2, test_value(kEval, ctx, 2));
  const MergeReport report = store.merge(dir / "other.sqlite");
  EXPECT_EQ(report.conflict_count, 1u);
  ASSERT_EQ(report.conflicts.size(), 1u);
  EXPECT_EQ(report.conflicts[0].kind, kEval);
  EXPECT_EQ(report.conflicts[0].context, ctx);
  EXPECT_EQ(report.conflicts[0].index, 1);
  EXPECT_EQ(report.already_present, 1u);
  EXPECT_EQ(report.added_deformations, 1u);
  EXPECT_EQ(store.get(kEval, ctx, 1), test_value(kEval, ctx, 1));
  EXPECT_EQ(store.get(kDef, ctx, 3), "new");
}

TEST(MemoStoreMerge, BadOtherFilesAreRefused) {
  const auto dir = scratch_dir("MemoStoreMerge.Bad");
  MemoStore store = MemoStore::open(dir / "main.sqlite");
  EXPECT_THROW(store.merge(dir / "missing.sqlite"), CacheFileError);
  std::ofstream(dir / "garbage.sqlite") << std::string(10000, 'x');
  EXPECT_THROW(store.merge(dir / "garbage.sqlite"), CacheFileError);
  EXPECT_TRUE(fs::exists(dir / "garbage.sqlite")) << "a merge source is never moved aside";
  EXPECT_THROW(store.merge(dir / "main.sqlite"), CacheFileError);
  MemoStore memory = MemoStore::open(":memory:");
  EXPECT_THROW(memory.merge(dir / "garbage.sqlite"), CacheFileError);
}

}  // namespace
}  // namespace pipegrasp::cache
