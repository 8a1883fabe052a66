#pragma once
// Optimising one loaded order, with grasp evaluations memoised in the cache: what `run` and
// `batch` share. The caller writes the outputs.

#include <chrono>
#include <cstdint>
#include <functional>
#include <span>
#include <string>

#include "cache/memo_store.hpp"
#include "evaluate/blocking.hpp"
#include "evaluate/parallel.hpp"
#include "order_context.hpp"
#include "result_json.hpp"

namespace pipegrasp::cli {

/// An optimise::BatchEvaluator that looks every grasp up in the memo store (one get_many per
/// batch), evaluates only the misses with an evaluate::ParallelEvaluator, with their cutoffs,
/// stores each complete one as an evaluation record (score and detail, cache_keys.hpp; encoded
/// on the evaluating thread) and flushes once per batch. A bounded score is not an evaluation
/// record and is not stored: a later run needing it evaluates the grasp again. Because a stored
/// score is the exact bytes of an earlier evaluation of the same key, and a bounded or an exact
/// score steer an optimiser alike, the results are bit-identical with a cold, warm or disabled
/// cache. A store failure after open (disk full, lock timeout) is reported once on stderr and
/// the evaluator carries on without the cache, with the same results.
///
/// Not thread-safe: one per optimiser run; the store itself may be shared between runs.
class CachedEvaluator {
 public:
  /// `store` may be null or disabled (then every grasp is evaluated). `context` is the
  /// order's context_key(); it must match `problem` and `options.single_ik`.
  CachedEvaluator(const evaluate::Problem& problem, int threads, evaluate::EvaluationOptions options,
                  cache::MemoStore* store, std::string context);

  void operator()(std::span<const frame::GridGrasp> grasps, std::span<const double> cutoffs,
                  std::span<evaluate::GraspScore> scores);

  /// From now on adds every request evaluated in full, afresh or from the store, to `tally`
  /// (evaluate/blocking.hpp): those sent without a cutoff, or every one when `in_full`, which
  /// then evaluates every grasp in full, ignoring the cutoffs (the run is the same, only slower).
  /// Without `in_full` the tally stops after the first batch with a feasible grasp: it is only
  /// wanted for an infeasible run.
  void collect_blocking(evaluate::BlockingTally& tally, bool in_full);
  evaluate::ParallelEvaluator& evaluator() noexcept { return evaluator_; }

  std::uint64_t hits() const noexcept { return hits_; }
  /// Requests answered with a bounded score (evaluated with their cutoff, not stored).
  std::uint64_t bounded() const noexcept { return bounded_; }
  std::uint64_t requested() const noexcept { return requested_; }
  /// Called after every batch with the number of grasps requested so far (for progress).
  std::function<void(std::uint64_t requested)> on_batch;

 private:
  const evaluate::Problem& problem_;
  evaluate::ParallelEvaluator evaluator_;
  cache::MemoStore* store_;
  std::string context_;
  void count_bounded(std::span<const evaluate::GraspScore> scores) {
    for (const evaluate::GraspScore& s : scores) bounded_ += s.bounded ? 1 : 0;
  }

  std::uint64_t hits_ = 0, bounded_ = 0, requested_ = 0;
  evaluate::BlockingTally* tally_ = nullptr;
  bool in_full_ = false;
  // Scratch reused between batches.
  std::vector<std::int64_t> indices_;
  std::vector<frame::GridGrasp> misses_;
  std::vector<double> miss_cutoffs_;
  std::vector<std::size_t> miss_at_;
  std::vector<evaluate::GraspScore> miss_scores_;
  std::vector<std::string> miss_records_;  ///< one slot per miss, written by its evaluating thread
  std::vector<std::string_view> tally_records_;
};

/// What run_order did with the deformation (O2) records of the memo store.
struct DeformationCacheUse {
  std::uint64_t loaded = 0;    ///< records preloaded into the problem's DeformationMemo
  std::uint64_t computed = 0;  ///< FEA solves during the run (DeformationMemo misses)
  std::uint64_t stored = 0;    ///< positions solved during the run and put into the store
};

/// Opens the evaluation cache named by a --cache option: "off" gives MemoStore::disabled();
/// otherwise the file is opened (created, or recovered with a warning on stderr, as
/// MemoStore::open does). A cache written by a newer pipegrasp is left untouched and the run
/// goes on without a cache, with a warning; so does a cache on a full disk. Any other file that
/// cannot be opened is bad input (InputError naming --cache).
cache::MemoStore open_cache(const std::string& option);

struct OrderRunSettings {
  parse::OptimiserSettings optimiser;  ///< the order's, with command-line overrides applied
  int threads = 1;                     ///< evaluation threads (≥ 1)
  bool single_ik = false;
  /// Exhaustive: also count the feasible grasps and their regions. The others: evaluate every
  /// grasp in full and say what blocks the order even when it is feasible.
  bool survey = false;
  bool pareto = false;                 ///< exhaustive only: also the Pareto front (RunInfo::pareto)
  cache::MemoStore* store = nullptr;   ///< null: no cache
  /// Called after every evaluation batch with the order's grasp count so far.
  std::function<void(std::uint64_t evaluations)> progress;
};

struct OrderRunOutcome {
  frame::GridGrasp best;
  evaluate::GraspReport report;  ///< the detailed evaluation of `best`
  RunInfo run;                   ///< everything but `seconds`
  std::string context_key;
  std::string deformation_context_key;
  DeformationCacheUse deformations;
  /// The exhaustive search's outcome came from the store (RecordKind::certified_result).
  bool certified_from_cache = false;
};

/// Optimises `context`'s order as `settings` say and evaluates the best grasp in detail. The
/// metaheuristics go through CachedEvaluator. The exhaustive search stores no evaluations (its
/// bounded ones are not complete scores) but its outcome: a certified result is stored under
/// the order's context_key() and answered from the store by any later search of the same
/// context (another order id, seed or optimiser setting, a rerun), with the same result.json. With a store, every algorithm first preloads the
/// problem's DeformationMemo with the stored O2 of every grid position (one get_many), and in
/// the end stores the positions the run solved. Throws InputError for settings the order
/// cannot use (--single-ik with exhaustive). The problem's memo keeps what the run solved or
/// loaded, so run an order's context once.
OrderRunOutcome run_order(const OrderContext& context, const OrderRunSettings& settings);

/// result.json's `input_hash`: a digest of the order file's contents, its evaluation context
/// (context_key) and the effective optimiser settings, and whether the Pareto front was asked
/// for (only when it was, so that other hashes stay as they were). `batch` skips an order whose
/// result has the same hash; every program carries it in its header.
std::string input_hash(const std::filesystem::path& order_file, const std::string& context,
                       const parse::OptimiserSettings& settings, bool pareto = false);

}  // namespace pipegrasp::cli
