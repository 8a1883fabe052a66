// The workspace's promise: a warm evaluation (a position whose pattern the workspace has seen)
// does not allocate. Counted by interposing malloc in this test executable only.

#include <gtest/gtest.h>

#include <cstddef>
#include <cstdlib>
#include <vector>

#include "fea/deformation.hpp"
#include "fea_test_util.hpp"

extern "C" void* __libc_malloc(std::size_t);
extern "C" void* __libc_calloc(std::size_t, std::size_t);
extern "C" void* __libc_realloc(void*, std::size_t);

namespace {
long g_allocations = 0;
bool g_counting = false;
}  // namespace

extern "C" void* malloc(std::size_t n) {
  if (g_counting) ++g_allocations;
  return __libc_malloc(n);
}
extern "C" void* calloc(std::size_t a, std::size_t b) {
  if (g_counting) ++g_allocations;
  return __libc_calloc(a, b);
}
extern "C" void* realloc(void* p, std::size_t n) {
  if (g_counting) ++g_allocations;
  return __libc_realloc(p, n);
}

namespace pipegrasp::fea {
namespace {

TEST(FeaAllocation, WarmEvaluationsDoNotAllocate) {
  const FeaModel model(test::pipe1());
  DeformationWorkspace ws;
  const std::vector<Eigen::Matrix3d> rs(12, Eigen::Matrix3d::Identity());
  std::vector<double> out(rs.size());
  ws.solve(model, 4, 0.201);  // pattern (S5, 9 + 8 elements) and buffers
  ws.solve(model, 4, 0.202);
  double o2 = 0;
  g_counting = true;
  for (int k = 0; k < 50; ++k) {
    const auto& r = ws.solve(model, 4, 0.201 + 0.0001 * k);
    o2 += max_deformations_mm(r, rs, model.settings().gravity_world, out);
  }
  g_counting = false;
  EXPECT_EQ(g_allocations, 0);
  EXPECT_GT(o2, 0.0);
}

}  // namespace
}  // namespace pipegrasp::fea
