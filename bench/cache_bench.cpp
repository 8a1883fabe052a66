// Micro-benchmarks of the memo store: write throughput in batches of 1000 records of ~200 bytes,
// get() latency for hits and misses, and the file size of 100,000 evaluation records; and of
// the record formats (pipeline/cache_keys.hpp): encoding and decoding a grasp evaluation, and
// writing and storing 100,000 of them in the mix a run produces (5 % feasible).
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
#include "cache_keys.hpp"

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

// --- record formats ---------------------------------------------------------------------

namespace ev = pipegrasp::evaluate;
namespace cli = pipegrasp::cli;

constexpr std::size_t kWaypoints = 11;  // the paper's trajectories
constexpr std::size_t kJoints = 6;      // the shipped robots' arms

// An evaluation as last_detail() shows it: feasible (path, objectives) or infeasible (two
// waypoints failed, as is typical of a grid's infeasible grasps).
struct SampleEvaluation {
  ev::GraspScore score;
  std::vector<pipegrasp::kinematics::Joints> path;
  std::vector<ev::WaypointStatus> waypoints = std::vector<ev::WaypointStatus>(kWaypoints, ev::WaypointStatus::ok);
  ev::EvaluationDetail detail() const {
    ev::EvaluationDetail d;
    d.path = path;
    d.waypoints = waypoints;
    return d;
  }
};

SampleEvaluation sample(std::int64_t index, bool feasible) {
  std::mt19937_64 rng(static_cast<std::uint64_t>(index));
  std::uniform_real_distribution<double> angle(-3.0, 3.0);
  SampleEvaluation e;
  if (feasible) {
    e.score.constraint_cost = 0;
    e.score.total = angle(rng) + 5;
    for (std::size_t k = 0; k < ev::kObjectiveCount; ++k) e.score.objectives[k] = angle(rng) + 3 + 7 * k;
    for (std::size_t i = 0; i < kWaypoints; ++i) {
      pipegrasp::kinematics::Joints q(kJoints);
      for (double& v : q) v = angle(rng);
      e.path.push_back(q);
    }
  } else {
    e.score.constraint_cost = 3;
    e.waypoints[rng() % kWaypoints] = ev::WaypointStatus::unreachable;
    e.waypoints[rng() % kWaypoints] = ev::WaypointStatus::colliding;
  }
  return e;
}

bool feasible_at(std::int64_t index) { return index % 20 == 0; }  // 5 %

void BM_EncodeEvaluation(benchmark::State& state) {
  const SampleEvaluation e = sample(1, state.range(0) != 0);
  std::string out;
  for (auto _ : state) {
    ev::begin_evaluation_record(e.detail(), out);
    ev::finish_evaluation_record(e.score, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["bytes"] = static_cast<double>(out.size());
}
BENCHMARK(BM_EncodeEvaluation)->ArgName("feasible")->Arg(0)->Arg(1);

void BM_DecodeEvaluationScore(benchmark::State& state) {
  const SampleEvaluation e = sample(1, state.range(0) != 0);
  const std::string bytes = ev::encode_evaluation(e.score, e.detail());
  for (auto _ : state) {
    auto score = ev::decode_evaluation_score(bytes, kWaypoints, kJoints);
    benchmark::DoNotOptimize(score);
  }
}
BENCHMARK(BM_DecodeEvaluationScore)->ArgName("feasible")->Arg(0)->Arg(1);

void BM_DecodeEvaluation(benchmark::State& state) {
  const SampleEvaluation e = sample(1, state.range(0) != 0);
  const std::string bytes = ev::encode_evaluation(e.score, e.detail());
  for (auto _ : state) {
    auto record = ev::decode_evaluation(bytes, kJoints);
    benchmark::DoNotOptimize(record);
  }
}
BENCHMARK(BM_DecodeEvaluation)->ArgName("feasible")->Arg(0)->Arg(1);

// One iteration = 1000 new evaluation records (5 % feasible) encoded, put and flushed in one
// transaction: what CachedEvaluator adds to a batch of 1000 misses.
void BM_StoreEvaluations1000(benchmark::State& state) {
  const fs::path file = bench_dir() / "evaluations.sqlite";
  fs::remove(file);
  pc::MemoStore store = pc::MemoStore::open(file);
  const std::string ctx = context(7);
  const SampleEvaluation feasible = sample(1, true), infeasible = sample(2, false);
  std::string record;
  std::int64_t next = 0;
  for (auto _ : state) {
    for (std::int64_t i = 0; i < kBatch; ++i, ++next) {
      const SampleEvaluation& e = feasible_at(next) ? feasible : infeasible;
      ev::begin_evaluation_record(e.detail(), record);
      ev::finish_evaluation_record(e.score, record);
      store.put(pc::RecordKind::grasp_evaluation, ctx, next, record);
    }
    store.flush();
  }
  state.SetItemsProcessed(state.iterations() * kBatch);
}
BENCHMARK(BM_StoreEvaluations1000)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// 100,000 evaluation records in the run's mix, flushed every 1000, plus the O2 of the 1256
// positions of Pipe1's 1 mm grid: the file size after the last connection closed.
void BM_EvaluationFileSizePer100k(benchmark::State& state) {
  const fs::path file = bench_dir() / "evaluations-size.sqlite";
  std::uint64_t value_bytes = 0;
  for (auto _ : state) {
    fs::remove(file);
    value_bytes = 0;
    pc::MemoStore store = pc::MemoStore::open(file);
    const std::string ctx = context(8), deformation_ctx = context(9);
    for (std::int64_t i = 0; i < 100'000; ++i) {
      const SampleEvaluation e = sample(i, feasible_at(i));
      const std::string record = ev::encode_evaluation(e.score, e.detail());
      value_bytes += record.size();
      store.put(pc::RecordKind::grasp_evaluation, ctx, i, record);
    }
    pipegrasp::fea::PositionDeformation d;
    d.max_deform_mm.assign(kWaypoints, 0.4);
    for (std::int64_t p = 0; p < 1256; ++p) {
      d.o2_mm = 4.0 + static_cast<double>(p) * 1e-3;
      store.put(pc::RecordKind::deformation, deformation_ctx, p, cli::encode_deformation(d));
    }
  }
  const auto bytes = static_cast<double>(fs::file_size(file));
  state.counters["file_MB"] = bytes / 1e6;
  state.counters["bytes_per_record"] = bytes / 100'000.0;
  state.counters["value_bytes_per_record"] = static_cast<double>(value_bytes) / 100'000.0;
}
BENCHMARK(BM_EvaluationFileSizePer100k)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
