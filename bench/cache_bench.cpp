// Micro-benchmarks of the memo store: write throughput in batches of 1000 records of ~200 bytes,
// get() latency for hits and misses, and the file size of 100,000 evaluation records.
//   build-cache/bench/cache_bench [--benchmark_filter=...]
// Files go to $TMPDIR (default /tmp); the numbers depend on that disk.

#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "cache/content_hash.hpp"
#include "cache/memo_store.hpp"

namespace {

namespace fs = std::filesystem;
namespace pc = pipegrasp::cache;

constexpr std::size_t kValueBytes = 200;
constexpr std::int64_t kBatch = 1000;

fs::path bench_dir() {
  static const fs::path dir = [] {
    const fs::path d =
        fs::temp_directory_path() / ("pipegrasp_cache_bench_" + std::to_string(::getpid()));
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

std::string context(int n) {
  return pc::ContentHasher().add_label("bench").add_int(n).hex_digest();
}

std::string value(std::int64_t index) {
  std::mt19937_64 rng(static_cast<std::uint64_t>(index));
  std::string v(kValueBytes, '\0');
  for (auto& c : v) c = static_cast<char>(rng() & 0xFF);
  return v;
}

void fill(pc::MemoStore& store, const std::string& ctx, std::int64_t count) {
  const std::string v = value(1);
  for (std::int64_t i = 0; i < count; ++i) store.put(pc::RecordKind::grasp_evaluation, ctx, i, v);
  store.flush();
}

// One iteration = one batch of 1000 new records written in one transaction.
void BM_WriteBatch1000(benchmark::State& state) {
  const fs::path file = bench_dir() / "write.sqlite";
  fs::remove(file);
  pc::MemoStoreOptions options;
  options.flush_every = kBatch;
  pc::MemoStore store = pc::MemoStore::open(file, options);
  const std::string ctx = context(0);
  const std::string v = value(1);
  std::int64_t next = 0;
  for (auto _ : state) {
    for (std::int64_t i = 0; i < kBatch; ++i)
      store.put(pc::RecordKind::grasp_evaluation, ctx, next++, v);
    store.flush();
  }
  state.SetItemsProcessed(state.iterations() * kBatch);
  state.SetBytesProcessed(state.iterations() * kBatch * static_cast<std::int64_t>(kValueBytes));
}
BENCHMARK(BM_WriteBatch1000)->Unit(benchmark::kMillisecond)->MinTime(2.0);

constexpr std::int64_t kReadRecords = 100'000;

pc::MemoStore& read_store() {
  static pc::MemoStore store = [] {
    const fs::path file = bench_dir() / "read.sqlite";
    pc::MemoStore s = pc::MemoStore::open(file);
    for (int c = 0; c < 4; ++c) fill(s, context(c), kReadRecords / 4);
    return s;
  }();
  return store;
}

void BM_GetHit(benchmark::State& state) {
  pc::MemoStore& store = read_store();
  const std::string ctx = context(2);
  std::mt19937 rng(1);
  std::uniform_int_distribution<std::int64_t> index(0, kReadRecords / 4 - 1);
  for (auto _ : state) {
    auto v = store.get(pc::RecordKind::grasp_evaluation, ctx, index(rng));
    if (!v) state.SkipWithError("expected a hit");
    benchmark::DoNotOptimize(v);
  }
}
BENCHMARK(BM_GetHit)->Unit(benchmark::kMicrosecond);

void BM_GetMissKnownContext(benchmark::State& state) {
  pc::MemoStore& store = read_store();
  const std::string ctx = context(2);
  std::int64_t i = kReadRecords;
  for (auto _ : state) {
    auto v = store.get(pc::RecordKind::grasp_evaluation, ctx, i++);
    benchmark::DoNotOptimize(v);
  }
}
BENCHMARK(BM_GetMissKnownContext)->Unit(benchmark::kMicrosecond);

void BM_GetMissUnknownContext(benchmark::State& state) {
  pc::MemoStore& store = read_store();
  const std::string ctx = context(99);
  std::int64_t i = 0;
  for (auto _ : state) {
    auto v = store.get(pc::RecordKind::grasp_evaluation, ctx, i++);
    benchmark::DoNotOptimize(v);
  }
}
BENCHMARK(BM_GetMissUnknownContext)->Unit(benchmark::kMicrosecond);

// One iteration = 1000 hits fetched with get_many (one read transaction).
void BM_GetMany1000Hits(benchmark::State& state) {
  pc::MemoStore& store = read_store();
  const std::string ctx = context(1);
  std::mt19937 rng(2);
  std::uniform_int_distribution<std::int64_t> index(0, kReadRecords / 4 - 1);
  std::vector<std::int64_t> indices(1000);
  for (auto _ : state) {
    state.PauseTiming();
    for (auto& i : indices) i = index(rng);
    state.ResumeTiming();
    auto values = store.get_many(pc::RecordKind::grasp_evaluation, ctx, indices);
    benchmark::DoNotOptimize(values);
  }
  state.SetItemsProcessed(state.iterations() * 1000);
}
BENCHMARK(BM_GetMany1000Hits)->Unit(benchmark::kMicrosecond);

// 100,000 evaluation records of 200 bytes in batches of 1000: the file size, after the last
// connection closed (WAL checkpointed into the file), in the counters.
void BM_FileSizePer100k(benchmark::State& state) {
  const fs::path file = bench_dir() / "size.sqlite";
  for (auto _ : state) {
    fs::remove(file);
    {
      pc::MemoStore store = pc::MemoStore::open(file);
      const std::string ctx = context(0);
      for (std::int64_t i = 0; i < 100'000; ++i) {
        store.put(pc::RecordKind::grasp_evaluation, ctx, i, value(i));
      }
    }
  }
  const auto bytes = static_cast<double>(fs::file_size(file));
  state.counters["file_MB"] = bytes / 1e6;
  state.counters["bytes_per_record"] = bytes / 100'000.0;
}
BENCHMARK(BM_FileSizePer100k)->Unit(benchmark::kMillisecond)->Iterations(1);

// open() of that 100,000-record file, including its quick_check.
void BM_OpenWithQuickCheck(benchmark::State& state) {
  const fs::path file = bench_dir() / "size.sqlite";
  if (!fs::exists(file)) {
    state.SkipWithError("run BM_FileSizePer100k first");
    return;
  }
  for (auto _ : state) {
    pc::MemoStore store = pc::MemoStore::open(file);
    benchmark::DoNotOptimize(store);
  }
}
BENCHMARK(BM_OpenWithQuickCheck)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
