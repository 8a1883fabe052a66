// Test helper: writes deterministic records into a cache file, as an evaluator process would.
//   cache_test_writer FILE FIRST COUNT BATCH [forever]
// writes indices FIRST .. FIRST+COUNT-1 for contexts 0 and 1 and both record kinds, flushing
// every BATCH records; with "forever" it starts over at the next indices until killed.
// Exit status 0 on success, 3 when the cache failed, 4 when a conflict was counted.

#include <cstdlib>
#include <iostream>
#include <string>

#include "cache/memo_store.hpp"
#include "test_support.hpp"

int main(int argc, char** argv) {
  using namespace pipegrasp::cache;
  if (argc < 5) {
    std::cerr << "usage: cache_test_writer FILE FIRST COUNT BATCH [forever]\n";
    return 2;
  }
  const std::string file = argv[1];
  std::int64_t first = std::stoll(argv[2]);
  const std::int64_t count = std::stoll(argv[3]);
  MemoStoreOptions options;
  options.flush_every = std::stoul(argv[4]);
  options.recover = false;  // a writer must never meet a bad file in these tests
  const bool forever = argc > 5 && std::string(argv[5]) == "forever";
  const std::string contexts[] = {testing::test_context(0), testing::test_context(1)};
  try {
    MemoStore store = MemoStore::open(file, options);
    do {
      for (std::int64_t i = first; i < first + count; ++i) {
        for (const auto& context : contexts) {
          for (const RecordKind kind : {RecordKind::grasp_evaluation, RecordKind::deformation}) {
            store.put(kind, context, i, testing::test_value(kind, context, i));
          }
        }
      }
      first += count;
    } while (forever);
    store.flush();
    if (store.counters().put_conflicts != 0) return 4;
  } catch (const std::exception& e) {
    std::cerr << "cache_test_writer: " << e.what() << '\n';
    return 3;
  }
  return 0;
}
