// The solver as a whole: superposition, mesh independence, symmetry, equilibrium on the
// paper's Pipe1, symbolic reuse, the non-positive-definite guard, O2 and the memo.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <random>
#include <thread>

#include "fea/deformation.hpp"
#include "fea_test_util.hpp"

namespace pipegrasp::fea {
namespace {

using test::kG;

Eigen::Vector3d random_direction(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Vector3d v(n(rng), n(rng), n(rng));
  return v.normalized();
}

TEST(FeaSolver, SuperpositionEqualsDirectSolve) {
  const FeaModel model(test::pipe1());
  DeformationWorkspace ws;
  std::mt19937_64 rng(2022);
  for (int trial = 0; trial < 100; ++trial) {
    const int s = trial % model.section_count();
    const double len = model.section_length_m(s) * (trial % 7) / 6.0;
    const Eigen::Vector3d g = kG * random_direction(rng);
    const Eigen::VectorXd direct = ws.solve_direct(model, s, len, g);
    const auto& r = ws.solve(model, s, len);
    const auto sup = r.displacements(g);
    const Eigen::Map<const Eigen::VectorXd> sup_v(sup.data(), sup.size());
    ASSERT_EQ(sup_v.size(), direct.size());
    EXPECT_LE((sup_v - direct).cwiseAbs().maxCoeff(), 1e-12 * direct.cwiseAbs().maxCoeff())
        << "trial " << trial;
  }
}

// Frame nodes are model nodes 0 … N−1 whatever the subdivision.
Eigen::Matrix<double, 6, Eigen::Dynamic> frame_node_values(const UnitGravityResponse& r,
                                                           int frame_nodes,
                                                           const Eigen::Vector3d& g) {
  return r.displacements(g).leftCols(frame_nodes);
}

TEST(FeaSolver, NodalValuesDoNotDependOnTheElementCount) {
  // Pipe1: one element per section (and per part of the split section) against the default
  // 25 mm (4 to 16 per section) and against 6.25 mm (16 to 64). Exact in exact arithmetic;
  // the tolerance of the finest mesh allows for the round-off of a 1200-DOF solve.
  const frame::PipeFrame pipe = test::pipe1();
  FeaSettings coarse, fine;
  coarse.max_element_m = 10.0;
  fine.max_element_m = 0.1 / 16;
  const FeaModel mc(pipe, coarse), md(pipe), mf(pipe, fine);
  DeformationWorkspace wc, wd, wf;
  const int nf = static_cast<int>(pipe.nodes().size());
  for (const auto& [s, len] : {std::pair{1, 0.0731}, std::pair{4, 0.2}, std::pair{0, 0.0}}) {
    const auto& rc = wc.solve(mc, s, len);
    EXPECT_EQ(rc.model().elements.size(), pipe.sections().size() + (len > 0 ? 1u : 0u));
    const auto& rd = wd.solve(md, s, len);
    const auto& rf = wf.solve(mf, s, len);
    EXPECT_GE(rf.model().elements.size(), 16u * pipe.sections().size());
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d g = kG * Eigen::Vector3d::Unit(k);
      const auto uc = frame_node_values(rc, nf, g);
      const auto ud = frame_node_values(rd, nf, g);
      const auto uf = frame_node_values(rf, nf, g);
      const double scale = uc.cwiseAbs().maxCoeff();
      EXPECT_LE((uc - ud).cwiseAbs().maxCoeff(), 1e-9 * scale) << "section " << s << " axis " << k;
      EXPECT_LE((uc - uf).cwiseAbs().maxCoeff(), 1e-8 * scale) << "section " << s << " axis " << k;
    }
  }
  // An L-frame of equal arms: exactly 1 against exactly 16 elements per section.
  const frame::PipeFrame l = test::make_pipe(
      {{"O", {0, 0, 0}}, {"C", {200, 0, 0}}, {"T", {200, 200, -0}}}, {{"O", "C"}, {"C", "T"}});
  FeaSettings sixteen;
  sixteen.max_element_m = 0.2 / 16;
  const FeaModel l1(l, coarse), l16(l, sixteen);
  const auto& a = wc.solve(l1, 0, 0.0);
  EXPECT_EQ(a.model().elements.size(), 2u);
  const auto& b = wf.solve(l16, 0, 0.0);
  EXPECT_EQ(b.model().elements.size(), 32u);
  const Eigen::Vector3d g(0.5, -3.0, -9.0);
  EXPECT_LE((frame_node_values(a, 3, g) - frame_node_values(b, 3, g)).cwiseAbs().maxCoeff(),
            1e-9 * frame_node_values(b, 3, g).cwiseAbs().maxCoeff());
}

TEST(FeaSolver, SymmetricPipeGrippedAtItsSymmetryPointDeformsSymmetrically) {
  // A U, mirror-symmetric about the plane x = 0, gripped at the middle of its base.
  const FeaModel model(test::make_pipe(
      {{"A", {-150, 100, 0}}, {"B", {-150, 0, 0}}, {"C", {150, 0, 0}}, {"D", {150, 100, 0}}},
      {{"A", "B"}, {"B", "C"}, {"C", "D"}}));
  DeformationWorkspace ws;
  const auto& r = ws.solve(model, 1, 0.15);
  const BeamModel& m = r.model();
  const Eigen::Matrix3d M = Eigen::Vector3d(-1, 1, 1).asDiagonal();
  for (const Eigen::Vector3d& g : {Eigen::Vector3d(0, -3, -9), Eigen::Vector3d(kG, 0, 0)}) {
    // Displacement is a polar vector, rotation an axial one (it picks up det M = −1); a load
    // along x is antisymmetric and flips the sign of the mirrored field.
    const double sign = g.x() != 0 ? -1.0 : 1.0;
    const auto u = r.displacements(g);
    const double scale = u.cwiseAbs().maxCoeff();
    int pairs = 0;
    for (std::size_t i = 0; i < m.nodes.size(); ++i) {
      for (std::size_t j = 0; j < m.nodes.size(); ++j) {
        if ((m.nodes[j] - M * m.nodes[i]).norm() > 1e-12) continue;
        ++pairs;
        const auto ui = u.col(static_cast<Eigen::Index>(i));
        const auto uj = u.col(static_cast<Eigen::Index>(j));
        EXPECT_LE((uj.head<3>() - sign * M * ui.head<3>()).cwiseAbs().maxCoeff(), 1e-12 * scale);
        EXPECT_LE((uj.tail<3>() + sign * M * ui.tail<3>()).cwiseAbs().maxCoeff(), 1e-12 * scale);
      }
    }
    EXPECT_EQ(pairs, static_cast<int>(m.nodes.size()));
  }
}

TEST(FeaSolver, Pipe1IsInEquilibriumAndTheClampCarriesTheWeight) {
  const frame::PipeFrame pipe = test::pipe1();
  const FeaModel model(pipe);
  DeformationWorkspace ws;
  std::mt19937_64 rng(1);
  for (int s = 0; s < model.section_count(); ++s) {
    for (const double frac : {0.0, 0.37, 1.0}) {
      const double len = frac * model.section_length_m(s);
      const Eigen::Vector3d g = kG * random_direction(rng);
      const auto& r = ws.solve(model, s, len);
      const BeamModel& m = r.model();
      const auto u6 = r.displacements(g);
      const Eigen::Map<const Eigen::VectorXd> u(u6.data(), u6.size());
      const Eigen::SparseMatrix<double> K = assemble_full_stiffness(m);
      const Eigen::VectorXd f = assemble_full_gravity_load(m, g);
      const Eigen::VectorXd res = K * u - f;  // the reaction at the clamp, zero elsewhere
      const int c = m.clamped_node;
      // Backward error: the residual against the size of the terms that cancel in K·U.
      const Eigen::VectorXd terms = K.cwiseAbs() * u.cwiseAbs() + f.cwiseAbs();
      for (int i = 0; i < static_cast<int>(m.nodes.size()); ++i) {
        if (i == c) continue;
        ASSERT_LE(res.segment<6>(6 * i).cwiseAbs().maxCoeff(), 1e-12 * terms.cwiseAbs().maxCoeff())
            << "node " << i;
      }
      const Eigen::Vector3d weight = pipe.total_mass_kg() * g;
      EXPECT_LE((res.segment<3>(6 * c) + weight).norm(), 1e-9 * weight.norm());
      // Moment of the weight about the clamp, section by section at their centroids.
      Eigen::Vector3d moment = Eigen::Vector3d::Zero();
      const Eigen::Vector3d xc = m.nodes[static_cast<std::size_t>(c)];
      for (const frame::Section& sec : pipe.sections()) {
        const Eigen::Vector3d mid =
            0.5 * (pipe.nodes()[static_cast<std::size_t>(sec.from)].position +
                   pipe.nodes()[static_cast<std::size_t>(sec.to)].position);
        moment += (mid - xc).cross(sec.mass_per_length_kg_m * sec.length_m * g);
      }
      EXPECT_LE((res.segment<3>(6 * c + 3) + moment).norm(), 1e-9 * weight.norm() * 0.4);
      EXPECT_EQ(r.displacement(c, g).norm(), 0.0);
      // Sane magnitudes for a 12 mm copper tube about a metre long: far below a centimetre.
      EXPECT_GT(r.max_translation_m(g), 1e-7);
      EXPECT_LT(r.max_translation_m(g), 1e-2);
    }
  }
  // Gripping at the junction N4 (where half the tube meets) beats gripping at the free end N1.
  const Eigen::Vector3d down(0, 0, -kG);
  const double at_end = ws.solve(model, 0, 0.0).max_translation_m(down);
  const double at_junction = ws.solve(model, 3, 0.0).max_translation_m(down);
  EXPECT_LT(at_junction, at_end);
}

TEST(FeaSolver, SymbolicAnalysisIsReusedForTheSamePattern) {
  const FeaModel model(test::pipe1());
  DeformationWorkspace ws;
  ws.solve(model, 0, 0.101);
  ws.solve(model, 0, 0.102);  // still 5 + 4 elements on S1
  EXPECT_EQ(ws.symbolic_analyses(), 1u);
  EXPECT_EQ(ws.numeric_factorisations(), 2u);
  ws.solve(model, 0, 0.130);  // 6 + 3: a new pattern
  EXPECT_EQ(ws.symbolic_analyses(), 2u);
  ws.solve(model, 0, 0.109);
  EXPECT_EQ(ws.symbolic_analyses(), 2u);
  // A second pipe in the same workspace never shares the first one's patterns.
  const FeaModel other(test::pipe1());
  ws.solve(other, 0, 0.101);
  EXPECT_EQ(ws.symbolic_analyses(), 3u);
  // And reuse gives the same numbers as a fresh workspace.
  DeformationWorkspace fresh;
  const Eigen::Vector3d g(1, 2, -9);
  const auto a = ws.solve(model, 0, 0.104).displacements(g);
  const auto b = fresh.solve(model, 0, 0.104).displacements(g);
  EXPECT_EQ((a - b).cwiseAbs().maxCoeff(), 0.0);
}

BeamModel two_elements(double youngs_scale) {
  BeamModel m;
  m.nodes = {{0, 0, 0}, {0.2, 0, 0}, {0.2, 0.2, 0}};
  const TubeProperties p{3.8e6 * youngs_scale, 58.0 * youngs_scale, 42.0, 0.31};
  m.elements = {{0, 1, p, 0}, {1, 2, p, 1}};
  m.clamped_node = 0;
  return m;
}

TEST(FeaSolver, NotPositiveDefiniteIsAnErrorNotANumber) {
  DeformationWorkspace ws;
  EXPECT_NO_THROW(ws.solve(two_elements(1.0)));
  EXPECT_THROW(ws.solve(two_elements(-1.0)), FeaError);
  EXPECT_THROW(ws.solve(two_elements(0.0)), FeaError);
  // A piece that nothing holds.
  BeamModel loose = two_elements(1.0);
  loose.nodes.push_back({1, 1, 1});
  loose.nodes.push_back({1.2, 1, 1});
  loose.elements.push_back({3, 4, loose.elements[0].props, 2});
  EXPECT_THROW(ws.solve(loose), FeaError);
  // The workspace stays usable.
  const auto& r = ws.solve(two_elements(1.0));
  EXPECT_GT(r.max_translation_m({0, 0, -kG}), 0.0);
  EXPECT_THROW(ws.solve(FeaModel(test::pipe1()), 0, 0.3), std::out_of_range);
  EXPECT_THROW(ws.solve(FeaModel(test::pipe1()), 9, 0.0), std::out_of_range);
}

TEST(FeaSolver, O2SumsTheMaximaOfWaypointsOneToN) {
  const FeaModel model(test::make_pipe({{"A", {0, 0, 0}}, {"B", {400, 0, 0}}}, {{"A", "B"}}));
  const test::Tube t(12, 10, test::copper());
  const double L = 0.4;
  const double axial = t.w_per_g * L * L / (2 * t.E * t.A);               // per m/s²
  const double transverse = t.w_per_g * L * L * L * L / (8 * t.E * t.I);  // per m/s²
  std::mt19937_64 rng(5);
  std::vector<Eigen::Matrix3d> rs;
  for (int i = 0; i < 20; ++i) {
    rs.push_back(Eigen::AngleAxisd(3.0 * random_direction(rng).x(), random_direction(rng))
                     .toRotationMatrix());
  }
  DeformationWorkspace ws;
  const PositionDeformation d = deformation(model, 0, 0.0, rs, ws);
  ASSERT_EQ(d.max_deform_mm.size(), rs.size());
  double sum = 0;
  for (std::size_t i = 0; i < rs.size(); ++i) {
    const Eigen::Vector3d gp = rs[i].transpose() * Eigen::Vector3d(0, 0, -kG);
    // The tip moves most: axial and transverse deflection both grow along the cantilever.
    const double want =
        1000.0 * Eigen::Vector3d(axial * gp.x(), transverse * gp.y(), transverse * gp.z()).norm();
    EXPECT_LT(test::rel_err(d.max_deform_mm[i], want), 1e-9) << i;
    if (i > 0) sum += want;
  }
  EXPECT_LT(test::rel_err(d.o2_mm, sum), 1e-9);

  const DisplacedShape shape = displaced_shape(model, 0, 0.0, {0, 0, -kG}, ws, 100.0);
  EXPECT_EQ(shape.rest_m.size(), shape.displaced_m.size());
  EXPECT_EQ(shape.elements.size(), 16u);
  EXPECT_EQ(shape.displaced_m[0], shape.rest_m[0]);
  EXPECT_LT(test::rel_err(shape.rest_m[1].z() - shape.displaced_m[1].z(), 100.0 * kG * transverse),
            1e-9);
  EXPECT_LT(test::rel_err(shape.max_translation_m, kG * transverse), 1e-9);
}

TEST(FeaSolver, MemoIsSharedSafelyByThreads) {
  const FeaModel model(test::pipe1());
  std::vector<Eigen::Matrix3d> rs;
  std::mt19937_64 rng(9);
  for (int i = 0; i < 30; ++i) {
    rs.push_back(Eigen::AngleAxisd(1.0, random_direction(rng)).toRotationMatrix());
  }
  std::vector<std::pair<int, double>> positions;
  for (int s = 0; s < model.section_count(); ++s) {
    const int steps = static_cast<int>(std::lround(model.section_length_m(s) / 0.01));
    for (int j = 0; j <= steps; ++j) positions.emplace_back(s, j * 0.01);
  }
  // Serial reference without the memo.
  DeformationWorkspace serial;
  std::vector<double> want;
  for (const auto& [s, len] : positions)
    want.push_back(deformation(model, s, len, rs, serial).o2_mm);

  DeformationMemo memo(model, rs);
  std::vector<double> got_a(positions.size()), got_b(positions.size());
  auto worker = [&](std::vector<double>& got, bool reverse) {
    DeformationWorkspace ws;
    for (int repeat = 0; repeat < 3; ++repeat) {  // every φ, θ asks again
      for (std::size_t k = 0; k < positions.size(); ++k) {
        const std::size_t i = reverse ? positions.size() - 1 - k : k;
        got[i] = memo.o2_mm(positions[i].first, positions[i].second, ws);
      }
    }
  };
  std::thread ta(worker, std::ref(got_a), false), tb(worker, std::ref(got_b), true);
  ta.join();
  tb.join();
  EXPECT_EQ(got_a, want);  // bit-identical
  EXPECT_EQ(got_b, want);
  EXPECT_EQ(memo.size(), positions.size());
  EXPECT_GE(memo.misses(), positions.size());
  EXPECT_EQ(memo.hits() + memo.misses(), 6 * positions.size());
}

TEST(FeaSolver, MemoPreloadedWithEarlierResultsSolvesNothingAndListsOnlyWhatItSolved) {
  const FeaModel model(test::pipe1());
  std::vector<Eigen::Matrix3d> rs;
  std::mt19937_64 rng(4);
  for (int i = 0; i < 5; ++i) rs.push_back(Eigen::AngleAxisd(0.7, random_direction(rng)).toRotationMatrix());
  DeformationWorkspace ws;
  DeformationMemo earlier(model, rs);
  for (int s = 0; s < 3; ++s) (void)earlier.get(s, 0.05, ws);
  const std::vector<MemoEntry> solved = earlier.snapshot();
  ASSERT_EQ(solved.size(), 3u);
  for (std::size_t k = 0; k < solved.size(); ++k) {
    EXPECT_EQ(solved[k].section, static_cast<int>(k));  // sorted
    EXPECT_EQ(solved[k].len_m, 0.05);
    EXPECT_TRUE(solved[k].computed);
  }

  DeformationMemo later(model, rs);
  for (const MemoEntry& e : solved) EXPECT_TRUE(later.insert(e.section, e.len_m, e.deformation));
  EXPECT_FALSE(later.insert(0, 0.05, solved[1].deformation));  // the held value is kept
  for (const MemoEntry& e : solved) {
    const PositionDeformation& got = later.get(e.section, e.len_m, ws);
    EXPECT_EQ(got.o2_mm, e.deformation.o2_mm);
    EXPECT_EQ(got.max_deform_mm, e.deformation.max_deform_mm);
  }
  EXPECT_EQ(later.misses(), 0u);
  EXPECT_EQ(later.hits(), 3u);
  (void)later.get(3, -0.0, ws);  // −0 is position 0
  EXPECT_FALSE(later.insert(3, 0.0, solved[0].deformation));
  const std::vector<MemoEntry> all = later.snapshot();
  ASSERT_EQ(all.size(), 4u);
  EXPECT_EQ(std::count_if(all.begin(), all.end(), [](const MemoEntry& e) { return e.computed; }), 1);
  EXPECT_EQ(all.back().section, 3);
  EXPECT_EQ(all.back().deformation.o2_mm, deformation(model, 3, 0.0, rs, ws).o2_mm);

  PositionDeformation short_value = solved[0].deformation;
  short_value.max_deform_mm.pop_back();
  EXPECT_THROW(later.insert(0, 0.1, short_value), std::invalid_argument);
  EXPECT_THROW(later.insert(model.section_count(), 0.0, solved[0].deformation), std::out_of_range);
  EXPECT_EQ(later.waypoint_count(), rs.size());
}

}  // namespace
}  // namespace pipegrasp::fea
