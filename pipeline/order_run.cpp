#include "order_run.hpp"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <optional>

#include "cache/content_hash.hpp"
#include "cache_keys.hpp"
#include "core/input_error.hpp"
#include "optimise/exhaustive.hpp"
#include "optimise/optimiser.hpp"
#include "optimise/pareto.hpp"

namespace pipegrasp::cli {
namespace {

// The best grasp by Deb's rules (then grid index) over the whole grid: the answer for an
// order without a feasible grasp, where no bound can prune. Every grasp is evaluated in full,
// so all of them go into `tally`.
frame::GridGrasp best_infeasible(const evaluate::Problem& problem, int threads, std::uint64_t& evaluations,
                                 evaluate::BlockingTally& tally) {
  const frame::GraspGrid& grid = problem.grid();
  evaluate::ParallelEvaluator evaluator(problem, threads);
  constexpr std::uint64_t kBatch = 4096;
  std::vector<frame::GridGrasp> grasps;
  std::vector<evaluate::GraspScore> scores;
  std::vector<std::string> records;
  std::vector<std::string_view> views;
  frame::GridGrasp best = grid.at(0);
  evaluate::GraspScore best_score;
  best_score.constraint_cost = std::numeric_limits<int>::max();
  for (std::uint64_t start = 0; start < grid.size(); start += kBatch) {
    const std::uint64_t count = std::min(kBatch, grid.size() - start);
    grasps.resize(count);
    scores.resize(count);
    records.resize(count);
    for (std::uint64_t i = 0; i < count; ++i) grasps[i] = grid.at(start + i);
    evaluator.evaluate(grasps, {}, scores, [&](std::size_t i, const evaluate::EvaluationDetail& detail) {
      evaluate::begin_evaluation_record(detail, records[i]);
    });
    views.assign(count, std::string_view());
    for (std::uint64_t i = 0; i < count; ++i) {
      evaluate::finish_evaluation_record(scores[i], records[i]);
      views[i] = records[i];
      if (evaluate::better(scores[i], best_score)) {
        best_score = scores[i];
        best = grasps[i];
      }
    }
    tally.add(grasps, views);
    tally.find_pairs(evaluator, false);  // per batch, so that the pending grasps stay few
  }
  evaluations = grid.size();
  return best;
}

nlohmann::ordered_json exhaustive_json(const evaluate::Problem& problem, const optimise::ExhaustiveResult& r) {
  nlohmann::ordered_json doc{{"grid_size", r.grid_size},
                             {"reachable", r.reachable},
                             {"full_evaluations", r.full_evaluations},
                             {"bounded", r.bounded}};
  nlohmann::ordered_json near = nlohmann::ordered_json::array();
  for (const auto& n : r.near_optimal) {
    near.push_back({{"grasp", problem.grid().label(problem.pipe(), n.grasp)}, {"total", n.score.total}});
  }
  doc["near_optimal"] = std::move(near);
  if (r.surveyed) {
    doc["feasible"] = r.feasible;
    doc["feasible_share"] = static_cast<double>(r.feasible) / static_cast<double>(r.grid_size);
    doc["regions"] = r.region_sizes;
  }
  return doc;
}

// Puts every stored O2 of a grid position into the problem's memo, so that the run solves
// only positions no earlier run solved. Returns how many were loaded.
std::uint64_t preload_deformations(const evaluate::Problem& problem, cache::MemoStore& store,
                                   const std::string& context) {
  const frame::GraspGrid& grid = problem.grid();
  std::vector<std::int64_t> indices(grid.position_count());
  for (std::size_t i = 0; i < indices.size(); ++i) indices[i] = static_cast<std::int64_t>(i);
  const auto found = store.get_many(cache::RecordKind::deformation, context, indices);
  fea::DeformationMemo& memo = problem.deformation_memo();
  std::uint64_t loaded = 0;
  for (std::size_t i = 0; i < indices.size(); ++i) {
    if (!found[i]) continue;
    std::optional<fea::PositionDeformation> value = decode_deformation(*found[i], memo.waypoint_count());
    if (!value) continue;  // another format or damaged: solved again
    const frame::Grasp position = grid.grasp(grid.position_at(i));
    if (memo.insert(position.section, position.len_m, std::move(*value))) ++loaded;
  }
  return loaded;
}

// Puts the O2 of every grid position the run solved into the store and flushes. Returns how
// many. A memo entry off the grid (none today) has no position index and is not stored.
std::uint64_t store_deformations(const evaluate::Problem& problem, cache::MemoStore& store,
                                 const std::string& context) {
  const frame::GraspGrid& grid = problem.grid();
  std::uint64_t stored = 0;
  for (const fea::MemoEntry& entry : problem.deformation_memo().snapshot()) {
    if (!entry.computed) continue;
    const std::optional<frame::GridGrasp> position = grid.position_of(entry.section, entry.len_m);
    if (!position) continue;
    store.put(cache::RecordKind::deformation, context, static_cast<std::int64_t>(grid.position_index(*position)),
              encode_deformation(entry.deformation));
    ++stored;
  }
  store.flush();
  return stored;
}

// A certified search, as stored: the best grasp's grid index, whether a feasible grasp exists,
// the evaluation count, result.json's `exhaustive` object and, without a feasible grasp, its
// `blocking`. Record format 2: the line "pipegrasp.certified/2" and that object as JSON
// (nlohmann::json writes every double so that it reads back to the same bits). Its key is the
// order's grasp context (context_key: the robot, cell, pipe, trajectory, settings and
// evaluator version the search's result depends on) and the search index
// 2 × (optimise::kExhaustiveVersion + format − 1) + survey, so that another search version, a
// record format (the store keeps the first value of a key) or a survey is another record.
constexpr int kCertifiedRecordFormat = 2;
constexpr std::string_view kCertifiedRecordHeader = "pipegrasp.certified/2\n";

std::int64_t certified_search_index(bool survey) {
  return 2 * (optimise::kExhaustiveVersion + kCertifiedRecordFormat - 1) + (survey ? 1 : 0);
}

struct CertifiedSearch {
  std::uint64_t best_index = 0;
  bool found = false;
  std::uint64_t evaluations = 0;
  nlohmann::ordered_json exhaustive;
  nlohmann::ordered_json blocking;  ///< null when a feasible grasp exists
};

std::string encode_certified(const CertifiedSearch& search) {
  const nlohmann::ordered_json doc{{"best", search.best_index},
                                   {"found", search.found},
                                   {"evaluations", search.evaluations},
                                   {"exhaustive", search.exhaustive},
                                   {"blocking", search.blocking}};
  return std::string(kCertifiedRecordHeader) + doc.dump();
}

// The search a record holds, or nothing when it is not a format-1 record of a grasp on this
// grid (another format or damaged: searched again).
std::optional<CertifiedSearch> decode_certified(std::string_view bytes, const frame::GraspGrid& grid) {
  if (!bytes.starts_with(kCertifiedRecordHeader)) return std::nullopt;
  try {
    const auto doc = nlohmann::ordered_json::parse(bytes.substr(kCertifiedRecordHeader.size()));
    CertifiedSearch search{doc.at("best").get<std::uint64_t>(), doc.at("found").get<bool>(),
                           doc.at("evaluations").get<std::uint64_t>(), doc.at("exhaustive"), doc.at("blocking")};
    if (search.best_index >= grid.size() || !search.exhaustive.is_object()) return std::nullopt;
    if (search.found != search.blocking.is_null()) return std::nullopt;
    return search;
  } catch (const nlohmann::json::exception&) {
    return std::nullopt;
  }
}

// The exhaustive search of `problem`, or the one stored for its context.
CertifiedSearch certified_search(const evaluate::Problem& problem, const OrderRunSettings& settings,
                                 cache::MemoStore* store, const std::string& context, bool& from_cache) {
  const std::int64_t index = certified_search_index(settings.survey);
  from_cache = false;
  if (store != nullptr) {
    try {
      if (const auto bytes = store->get(cache::RecordKind::certified_result, context, index)) {
        if (auto search = decode_certified(*bytes, problem.grid())) {
          from_cache = true;
          return std::move(*search);
        }
      }
    } catch (const cache::CacheError& e) {
      std::cerr << "pipegrasp: warning: cache read failed, searching again: " << e.what() << '\n';
    }
  }
  optimise::ExhaustiveSettings exhaustive;
  exhaustive.threads = settings.threads;
  exhaustive.survey = settings.survey;
  const optimise::ExhaustiveResult result = optimise::exhaustive(problem, exhaustive);
  CertifiedSearch search;
  search.found = result.found;
  search.evaluations = result.full_evaluations;
  search.exhaustive = exhaustive_json(problem, result);
  frame::GridGrasp best = result.best.grasp;
  if (!result.found) {
    evaluate::BlockingTally tally(problem);
    best = best_infeasible(problem, settings.threads, search.evaluations, tally);
    evaluate::GraspReport report;
    evaluate::EvaluationWorkspace workspace(problem);
    evaluate::evaluate(problem, workspace, best, {}, &report);
    search.blocking = blocking_json(problem, tally, best, report);
  }
  search.best_index = problem.grid().index_of(best);
  if (store != nullptr) {
    try {
      store->put(cache::RecordKind::certified_result, context, index, encode_certified(search));
      store->flush();
    } catch (const cache::CacheError& e) {
      std::cerr << "pipegrasp: warning: cache write failed, the certified result is not stored: " << e.what()
                << '\n';
    }
  }
  return search;
}

// result.json's `pareto` object: the counts and the front, each point's objectives under
// result.json's cost keys; and whether the weighted optimum, grasp `best` with score `optimum`,
// is one of its points (when the grid has a feasible grasp).
nlohmann::ordered_json pareto_json(const evaluate::Problem& problem, const optimise::ParetoResult& r,
                                   const frame::GridGrasp& best, const evaluate::GraspScore& optimum) {
  const frame::GraspGrid& grid = problem.grid();
  nlohmann::ordered_json doc{{"reachable", r.reachable}, {"evaluated", r.evaluated}, {"feasible", r.feasible},
                             {"skipped", r.skipped},     {"front_size", r.front.size()}};
  nlohmann::ordered_json front = nlohmann::ordered_json::array();
  bool optimum_on_front = false;
  for (const optimise::RankedGrasp& point : r.front) {
    nlohmann::ordered_json item{{"grasp", grid.label(problem.pipe(), point.grasp)}, {"total", point.score.total}};
    for (const evaluate::ObjectiveDefinition& objective : evaluate::kObjectives) {
      item[std::string(objective.value_key)] = point.score.objectives[objective.objective];
    }
    front.push_back(std::move(item));
    optimum_on_front = optimum_on_front || grid.index_of(point.grasp) == grid.index_of(best);
  }
  if (optimum.feasible()) {
    doc["optimum_on_front"] = optimum_on_front;
    if (!optimum_on_front) {
      // Dominated, as it may be by rounding alone: its θ twin's O1 a few units in the last place lower.
      for (const optimise::RankedGrasp& point : r.front) {
        if (!optimise::dominates(point.score.objectives, optimum.objectives)) continue;
        doc["optimum_dominated_by"] = grid.label(problem.pipe(), point.grasp);
        break;
      }
    }
  }
  doc["front"] = std::move(front);
  return doc;
}

}  // namespace

cache::MemoStore open_cache(const std::string& option) {
  if (option == "off") return cache::MemoStore::disabled();
  try {
    cache::MemoStore store = cache::MemoStore::open(option);
    for (const auto& warning : store.warnings()) std::cerr << "pipegrasp: warning: " << warning << '\n';
    return store;
  } catch (const cache::CacheVersionError& e) {
    std::cerr << "pipegrasp: warning: " << e.what() << "; going on without the cache\n";
    return cache::MemoStore::disabled();
  } catch (const cache::CacheDiskFullError& e) {
    std::cerr << "pipegrasp: warning: cache " << option << ": " << e.what() << "; going on without the cache\n";
    return cache::MemoStore::disabled();
  } catch (const cache::CacheError& e) {
    throw InputError({option}, "--cache", e.what());
  }
}

CachedEvaluator::CachedEvaluator(const evaluate::Problem& problem, int threads,
                                 evaluate::EvaluationOptions options, cache::MemoStore* store,
                                 std::string context)
    : problem_(problem),
      evaluator_(problem, threads, options),
      store_(store != nullptr && store->enabled() ? store : nullptr),
      context_(std::move(context)) {}

void CachedEvaluator::collect_blocking(evaluate::BlockingTally& tally, bool in_full) {
  tally_ = &tally;
  in_full_ = in_full;
}

void CachedEvaluator::operator()(std::span<const frame::GridGrasp> grasps, std::span<const double> requested_cutoffs,
                                 std::span<evaluate::GraspScore> scores) {
  requested_ += grasps.size();
  // Evaluated in full, every grasp is tallied; the run is the same (optimiser.hpp, Cutoffs).
  const std::span<const double> cutoffs = in_full_ ? std::span<const double>() : requested_cutoffs;
  auto cutoff_of = [&](std::size_t i) { return cutoffs.empty() ? evaluate::GraspScore::kInfinityCost : cutoffs[i]; };
  const frame::GraspGrid& grid = problem_.grid();
  indices_.resize(grasps.size());
  for (std::size_t i = 0; i < grasps.size(); ++i) indices_[i] = static_cast<std::int64_t>(grid.index_of(grasps[i]));
  std::vector<std::optional<std::string>> found;
  if (store_ != nullptr) {
    try {
      found = store_->get_many(cache::RecordKind::grasp_evaluation, context_, indices_);
    } catch (const cache::CacheError& e) {
      std::cerr << "pipegrasp: warning: cache read failed, going on without the cache: " << e.what() << '\n';
      store_ = nullptr;
    }
  }
  misses_.clear();
  miss_cutoffs_.clear();
  miss_at_.clear();
  // The records tallied: only what an evaluation without a cache gives in full whatever the
  // cache holds (a grasp sent with a cutoff may be bounded evaluated afresh, complete stored).
  tally_records_.assign(grasps.size(), std::string_view());
  for (std::size_t i = 0; i < grasps.size(); ++i) {
    std::optional<evaluate::GraspScore> score;
    if (!found.empty() && found[i]) {
      score = evaluate::decode_evaluation_score(*found[i], problem_.waypoint_count(), problem_.robot().joint_count());
    }
    if (score) {
      scores[i] = *score;
      ++hits_;
      if (!(cutoff_of(i) < evaluate::GraspScore::kInfinityCost)) tally_records_[i] = *found[i];
    } else {
      misses_.push_back(grasps[i]);
      miss_cutoffs_.push_back(cutoff_of(i));
      miss_at_.push_back(i);
    }
  }
  if (!misses_.empty()) {
    miss_scores_.resize(misses_.size());
    if (miss_records_.size() < misses_.size()) miss_records_.resize(misses_.size());
    // The detail is a view into the evaluating thread's workspace, valid only during the call:
    // its part of the record is encoded there, the score's part afterwards.
    const bool records_wanted = store_ != nullptr || tally_ != nullptr;
    evaluator_.evaluate(misses_, miss_cutoffs_, miss_scores_,
                        [this, records_wanted](std::size_t j, const evaluate::EvaluationDetail& detail) {
                          if (records_wanted && !miss_scores_[j].bounded) {
                            evaluate::begin_evaluation_record(detail, miss_records_[j]);
                          }
                        });
    for (std::size_t j = 0; j < misses_.size(); ++j) scores[miss_at_[j]] = miss_scores_[j];
    count_bounded(miss_scores_);
    if (records_wanted) {
      for (std::size_t j = 0; j < misses_.size(); ++j) {
        if (!miss_scores_[j].bounded) evaluate::finish_evaluation_record(miss_scores_[j], miss_records_[j]);
      }
    }
    if (store_ != nullptr) {
      try {
        for (std::size_t j = 0; j < misses_.size(); ++j) {
          if (miss_scores_[j].bounded) continue;
          store_->put(cache::RecordKind::grasp_evaluation, context_, indices_[miss_at_[j]], miss_records_[j]);
        }
        store_->flush();
      } catch (const cache::CacheError& e) {
        std::cerr << "pipegrasp: warning: cache write failed, going on without the cache: " << e.what() << '\n';
        store_ = nullptr;
      }
    }
  }
  if (tally_ != nullptr) {
    for (std::size_t j = 0; j < misses_.size(); ++j) {
      if (!miss_scores_[j].bounded && !(miss_cutoffs_[j] < evaluate::GraspScore::kInfinityCost)) {
        tally_records_[miss_at_[j]] = miss_records_[j];
      }
    }
    tally_->add(grasps, tally_records_);
    // A feasible grasp makes the order feasible, whose blocking only a survey wants: the
    // rest of the run is not tallied.
    if (!in_full_ && std::any_of(scores.begin(), scores.end(),
                                 [](const evaluate::GraspScore& s) { return s.feasible() && !s.bounded; })) {
      tally_ = nullptr;
    }
  }
  if (on_batch) on_batch(requested_);
}

OrderRunOutcome run_order(const OrderContext& context, const OrderRunSettings& settings) {
  const evaluate::Problem& problem = *context.problem;
  const parse::OptimiserSettings& optimiser = settings.optimiser;
  evaluate::EvaluationOptions evaluation;
  evaluation.single_ik = settings.single_ik;

  if (optimiser.algorithm == "exhaustive" && settings.single_ik) {
    throw InputError({"<command line>"}, "--single-ik", "the exhaustive search certifies the multi-IK optimum only");
  }
  if (settings.pareto && optimiser.algorithm != "exhaustive") {
    throw InputError({"<command line>"}, "--pareto", "the Pareto front is found by the exhaustive search (--algo exhaustive)");
  }
  OrderRunOutcome outcome;
  outcome.context_key = context_key(problem, settings.single_ik);
  outcome.deformation_context_key = deformation_context_key(problem);
  cache::MemoStore* store = settings.store != nullptr && settings.store->enabled() ? settings.store : nullptr;
  if (store != nullptr) {
    try {
      outcome.deformations.loaded = preload_deformations(problem, *store, outcome.deformation_context_key);
    } catch (const cache::CacheError& e) {
      std::cerr << "pipegrasp: warning: cache read failed, solving every deformation: " << e.what() << '\n';
    }
  }
  const std::uint64_t solves_before = problem.deformation_memo().misses();
  RunInfo& run = outcome.run;
  run.algorithm = optimiser.algorithm;
  run.single_ik = settings.single_ik;
  if (optimiser.algorithm == "exhaustive") {
    CertifiedSearch search = certified_search(problem, settings, store, outcome.context_key, outcome.certified_from_cache);
    run.certified = search.found;
    run.evaluations = search.evaluations;
    run.exhaustive = std::move(search.exhaustive);
    if (!search.blocking.is_null()) run.blocking = std::move(search.blocking);
    outcome.best = problem.grid().at(search.best_index);
  } else {
    run.strategy = optimiser.algorithm == "bees" ? std::optional<std::string>(optimiser.strategy) : std::nullopt;
    run.seed = optimiser.seed;
    CachedEvaluator evaluator(problem, settings.threads, evaluation, settings.store, outcome.context_key);
    evaluator.on_batch = settings.progress;
    evaluate::BlockingTally tally(problem);
    evaluator.collect_blocking(tally, settings.survey);
    const optimise::OptimiserResult result = optimise::optimise(
        problem.pipe(), problem.grid(), optimiser,
        [&](std::span<const frame::GridGrasp> grasps, std::span<const double> cutoffs,
            std::span<evaluate::GraspScore> scores) { evaluator(grasps, cutoffs, scores); },
        {},
        [&](std::span<const frame::GridGrasp> grasps, std::span<double> bounds) {
          evaluator.evaluator().lower_bounds(grasps, bounds);
        });
    // An infeasible search sends every grasp without a cutoff (the cutoffs beat feasible
    // incumbents), so the tally holds every grasp it evaluated.
    if (!result.score.feasible() || settings.survey) {
      tally.find_pairs(evaluator.evaluator(), settings.single_ik);
      evaluate::GraspReport nearest_report;
      frame::GridGrasp nearest = result.best;
      if (tally.nearest_miss()) {
        nearest = problem.grid().at(tally.nearest_miss()->grid_index);
        evaluate::EvaluationWorkspace workspace(problem);
        evaluate::evaluate(problem, workspace, nearest, evaluation, &nearest_report);
      }
      run.blocking = blocking_json(problem, tally, nearest, nearest_report);
    }
    outcome.best = result.best;
    run.evaluations = result.evaluations;
    run.cache_hits = evaluator.hits();
    run.bounded = evaluator.bounded();
    run.iterations = result.iterations;
    for (const auto& entry : result.trace) {
      evaluate::GraspScore score;
      score.constraint_cost = entry.best_constraint_cost;
      score.total = entry.best_total;
      run.trace.push_back({entry.iteration, entry.evaluations, score});
    }
  }
  evaluate::EvaluationWorkspace workspace(problem);
  evaluate::evaluate(problem, workspace, outcome.best, evaluation, &outcome.report);
  if (settings.pareto) {
    optimise::ParetoSettings pareto;
    pareto.threads = settings.threads;
    run.pareto = pareto_json(problem, optimise::pareto_front(problem, pareto), outcome.best, outcome.report.score);
  }
  outcome.deformations.computed = problem.deformation_memo().misses() - solves_before;
  if (store != nullptr && outcome.deformations.computed > 0) {
    try {
      outcome.deformations.stored = store_deformations(problem, *store, outcome.deformation_context_key);
    } catch (const cache::CacheError& e) {
      std::cerr << "pipegrasp: warning: cache write failed, deformations not stored: " << e.what() << '\n';
    }
  }
  return outcome;
}

// Bump when result.json's content for the same inputs changes, so old results are redone.
constexpr std::uint64_t kResultFormat = 2;

std::string input_hash(const std::filesystem::path& order_file, const std::string& context, const parse::OptimiserSettings& s,
                       bool pareto) {
  cache::ContentHasher h;
  h.add_label("pipegrasp.batch_input").add_uint(kResultFormat);
  h.add_label("order_file").add_file(order_file);
  h.add_label("context").add_string(context);
  h.add_label("optimiser").add_string(s.algorithm).add_string(s.strategy).add_uint(s.seed).add_int(s.max_iterations);
  h.add_bool(s.target_cost.has_value()).add_double(s.target_cost.value_or(0));
  const auto& b = s.bees;
  for (int v : {b.ns, b.ne, b.nb, b.nre, b.nrb, b.stlim}) h.add_int(v);
  h.add_double(b.neighbourhood).add_double(b.shrink);
  h.add_int(s.ga.population).add_double(s.ga.mutation_rate);
  h.add_int(s.pso.population).add_double(s.pso.connectivity);
  if (pareto) h.add_label("pareto");
  return h.hex_digest();
}

}  // namespace pipegrasp::cli
