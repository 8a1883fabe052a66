// Closed-form answers: Euler–Bernoulli cantilevers and an L-frame under their own weight, with
// standard gravity, and Timoshenko cantilevers (fea.shear) under their own weight and a tip
// load. Consistent loads make the nodal values exact, so the tolerance is 1e-9.

#include <gtest/gtest.h>

#include <Eigen/Cholesky>

#include "fea/deformation.hpp"
#include "fea_test_util.hpp"

namespace pipegrasp::fea {
namespace {

using test::kG;
using test::rel_err;
using test::Tube;

constexpr double kTol = 1e-9;

frame::PipeFrame cantilever() {
  return test::make_pipe({{"A", {0, 0, 0}}, {"B", {400, 0, 0}}}, {{"A", "B"}});
}

TEST(FeaClosedForm, CantileverTransverseTipDeflectionAndSlope) {
  const FeaModel model(cantilever());
  DeformationWorkspace ws;
  const auto& r = ws.solve(model, 0, 0.0);
  const Tube t(12, 10, test::copper());
  const double w = t.w_per_g * kG, L = 0.4, EI = t.E * t.I;
  const auto u = r.displacement(1, {0, 0, -kG});
  EXPECT_LT(rel_err(u(2), -w * L * L * L * L / (8 * EI)), kTol);
  EXPECT_NEAR(-u(2) * 1000.0, 0.167616256, 0.5e-9);  // the specified closed-form value, mm
  // A downward tip on a +x cantilever is a positive rotation about y.
  EXPECT_LT(rel_err(u(4), w * L * L * L / (6 * EI)), kTol);
  EXPECT_LE(std::abs(u(0)) + std::abs(u(1)) + std::abs(u(3)) + std::abs(u(5)),
            1e-12 * std::abs(u(2)));
  // Gravity along y is the same bending turned about the axis.
  const auto v = r.displacement(1, {0, -kG, 0});
  EXPECT_LT(rel_err(v(1), -w * L * L * L * L / (8 * EI)), kTol);
  EXPECT_LT(rel_err(v(5), -w * L * L * L / (6 * EI)), kTol);
}

TEST(FeaClosedForm, CantileverAxial) {
  const FeaModel model(cantilever());
  DeformationWorkspace ws;
  const auto& r = ws.solve(model, 0, 0.0);
  const Tube t(12, 10, test::copper());
  const double w = t.w_per_g * kG, L = 0.4;
  const auto u = r.displacement(1, {-kG, 0, 0});
  EXPECT_LT(rel_err(u(0), -w * L * L / (2 * t.E * t.A)), kTol);
  EXPECT_LE(u.tail<5>().cwiseAbs().maxCoeff(), 1e-12 * std::abs(u(0)));
}

TEST(FeaClosedForm, CantileverClampedAtItsEndNode) {
  const FeaModel model(cantilever());
  DeformationWorkspace ws;
  const auto& r = ws.solve(model, 0, model.section_length_m(0));  // len = L: clamp at B
  EXPECT_EQ(r.model().clamped_node, 1);
  const Tube t(12, 10, test::copper());
  const double w = t.w_per_g * kG, L = 0.4, EI = t.E * t.I;
  const auto u = r.displacement(0, {0, 0, -kG});
  EXPECT_LT(rel_err(u(2), -w * L * L * L * L / (8 * EI)), kTol);
  EXPECT_LT(rel_err(u(4), -w * L * L * L / (6 * EI)), kTol);  // mirrored slope
  EXPECT_EQ(r.displacement(1, {0, 0, -kG}).norm(), 0.0);
}

TEST(FeaClosedForm, GraspInsideASectionMakesTwoCantilevers) {
  const FeaModel model(cantilever());
  DeformationWorkspace ws;
  const auto& r = ws.solve(model, 0, 0.15);
  const Tube t(12, 10, test::copper());
  const double w = t.w_per_g * kG, EI = t.E * t.I;
  const double l1 = 0.15, l2 = 0.25;
  EXPECT_LT(rel_err(r.displacement(0, {0, 0, -kG})(2), -w * l1 * l1 * l1 * l1 / (8 * EI)), kTol);
  EXPECT_LT(rel_err(r.displacement(1, {0, 0, -kG})(2), -w * l2 * l2 * l2 * l2 / (8 * EI)), kTol);
  EXPECT_NEAR(r.model().nodes[static_cast<std::size_t>(r.model().clamped_node)].x(), 0.15, 1e-15);
}

// L-frame clamped at its start: a = 300 mm along x, then b = 200 mm along y.
struct LFrame {
  double a = 0.3, b = 0.2;
  Tube ta{12, 10, test::copper()}, tb{12, 10, test::copper()};
  // Tip displacements (m) for gravity −z, −x, −y by hand: bending of both arms, b's weight
  // and moment carried by a (bending and torsion), axial stretch.
  double uz() const {
    const double wa = ta.w_per_g * kG, wb = tb.w_per_g * kG;
    const double EIa = ta.E * ta.I, EIb = tb.E * tb.I, GJa = ta.G * ta.J;
    return -(wb * b * b * b * b / (8 * EIb) + wa * a * a * a * a / (8 * EIa) +
             wb * b * a * a * a / (3 * EIa) + wb * a * b * b * b / (2 * GJa));
  }
  double ux() const {
    const double wa = ta.w_per_g * kG, wb = tb.w_per_g * kG;
    const double EIa = ta.E * ta.I, EIb = tb.E * tb.I, EAa = ta.E * ta.A;
    return -(wa * a * a / (2 * EAa) + wb * b * a / EAa + wb * b * b * b * b / (8 * EIb) +
             wb * a * b * b * b / (2 * EIa));
  }
  double uy() const {
    const double wa = ta.w_per_g * kG, wb = tb.w_per_g * kG;
    const double EIa = ta.E * ta.I, EAb = tb.E * tb.A;
    return -(wa * a * a * a * a / (8 * EIa) + wb * b * a * a * a / (3 * EIa) +
             wb * b * b / (2 * EAb));
  }
};

frame::PipeFrame l_frame(test::TubeSection second = {"C", "T"},
                         std::vector<frame::Material> materials = {test::copper()}) {
  second.from = "C";
  second.to = "T";
  return test::make_pipe({{"O", {0, 0, 0}}, {"C", {300, 0, 0}}, {"T", {300, 200, 0}}},
                         {{"O", "C"}, second}, std::move(materials));
}

TEST(FeaClosedForm, LFrameBendingAndTorsion) {
  const FeaModel model(l_frame());
  DeformationWorkspace ws;
  const auto& r = ws.solve(model, 0, 0.0);
  const LFrame lf;
  const int tip = 2;
  EXPECT_LT(rel_err(r.displacement(tip, {0, 0, -kG})(2), lf.uz()), kTol);
  EXPECT_LT(rel_err(r.displacement(tip, {-kG, 0, 0})(0), lf.ux()), kTol);
  EXPECT_LT(rel_err(r.displacement(tip, {0, -kG, 0})(1), lf.uy()), kTol);
  // The specified values (mm), to their printed digits.
  EXPECT_NEAR(r.displacement(tip, {0, 0, -kG})(2) * 1000.0, -0.244222122, 0.5e-9);
  EXPECT_NEAR(r.displacement(tip, {-kG, 0, 0})(0) * 1000.0, -0.073416, 0.5e-6);
  EXPECT_NEAR(r.displacement(tip, {0, -kG, 0})(1) * 1000.0, -0.147335, 0.5e-6);
}

TEST(FeaClosedForm, DoublingOneSectionsModulusScalesItsTerms) {
  frame::Material stiff = test::copper();
  stiff.name = "stiff";
  stiff.youngs_modulus_pa *= 2;
  const FeaModel model(l_frame({"", "", 12, 10, "stiff"}, {test::copper(), stiff}));
  DeformationWorkspace ws;
  const auto& r = ws.solve(model, 0, 0.0);
  LFrame lf;
  lf.tb = Tube(12, 10, stiff);
  const int tip = 2;
  EXPECT_LT(rel_err(r.displacement(tip, {0, 0, -kG})(2), lf.uz()), kTol);
  EXPECT_LT(rel_err(r.displacement(tip, {-kG, 0, 0})(0), lf.ux()), kTol);
  EXPECT_LT(rel_err(r.displacement(tip, {0, -kG, 0})(1), lf.uy()), kTol);
  // Only arm b's bending term halves: the rest is carried by arm a.
  const LFrame base;
  const Tube t(12, 10, test::copper());
  const double wb4 = t.w_per_g * kG * 0.2 * 0.2 * 0.2 * 0.2 / (8 * t.E * t.I);
  EXPECT_LT(rel_err(lf.uz() - base.uz(), 0.5 * wb4), 1e-12);
}

TEST(FeaClosedForm, DoublingEveryModulusHalvesEveryDisplacement) {
  frame::Material c2 = test::copper();
  c2.youngs_modulus_pa *= 2;
  c2.shear_modulus_pa *= 2;
  const FeaModel m1(test::pipe1());
  const FeaModel m2(test::pipe1(c2));
  DeformationWorkspace w1, w2;
  const Eigen::Vector3d g(1.0, -2.0, -9.0);
  const auto u1 = w1.solve(m1, 3, 0.077).displacements(g);
  const auto u2 = w2.solve(m2, 3, 0.077).displacements(g);
  EXPECT_LE((u2 - 0.5 * u1).cwiseAbs().maxCoeff(), 1e-10 * u1.cwiseAbs().maxCoeff());
}

TEST(FeaClosedForm, CopperAndPvcWithTheirOwnDiameters) {
  const FeaModel model(l_frame({"", "", 16, 12, "pvc"}, {test::copper(), test::pvc()}));
  DeformationWorkspace ws;
  const auto& r = ws.solve(model, 0, 0.0);
  LFrame lf;
  lf.tb = Tube(16, 12, test::pvc());
  const int tip = 2;
  EXPECT_LT(rel_err(r.displacement(tip, {0, 0, -kG})(2), lf.uz()), kTol);
  EXPECT_LT(rel_err(r.displacement(tip, {-kG, 0, 0})(0), lf.ux()), kTol);
  EXPECT_LT(rel_err(r.displacement(tip, {0, -kG, 0})(1), lf.uy()), kTol);
}

// T: arms of 200 (−x), 250 (+x) and 150 (+y) mm from junction J, gripped at J.
frame::PipeFrame t_junction() {
  return test::make_pipe(
      {{"A", {-200, 0, 0}}, {"J", {0, 0, 0}}, {"B", {250, 0, 0}}, {"D", {0, 150, 0}}},
      {{"A", "J"}, {"J", "B"}, {"J", "D"}});
}

TEST(FeaClosedForm, GraspAtATJunctionFromEverySection) {
  const FeaModel model(t_junction());
  const Tube t(12, 10, test::copper());
  const double w = t.w_per_g * kG, EI = t.E * t.I;
  const Eigen::Vector3d g(0, 0, -kG);
  DeformationWorkspace ws;
  // The same node reached as S1's end, S2's start and S3's start.
  const std::pair<int, double> ways[] = {{0, model.section_length_m(0)}, {1, 0.0}, {2, 0.0}};
  Eigen::Matrix<double, 6, Eigen::Dynamic> first;
  for (const auto& [s, len] : ways) {
    const auto& r = ws.solve(model, s, len);
    EXPECT_EQ(r.model().clamped_node, 1);
    // Each arm is a cantilever from the clamp.
    EXPECT_LT(rel_err(r.displacement(0, g)(2), -w * std::pow(0.2, 4) / (8 * EI)), kTol);
    EXPECT_LT(rel_err(r.displacement(2, g)(2), -w * std::pow(0.25, 4) / (8 * EI)), kTol);
    EXPECT_LT(rel_err(r.displacement(3, g)(2), -w * std::pow(0.15, 4) / (8 * EI)), kTol);
    const auto u = r.displacements(g);
    if (first.size() == 0) {
      first = u;
    } else {
      EXPECT_LE((u - first).cwiseAbs().maxCoeff(), 1e-12 * first.cwiseAbs().maxCoeff());
    }
  }
}

// ----- shear (Timoshenko beams) -------------------------------------------------------------

// κ GA of the 12/10 mm copper tube from Cowper's coefficient, ν = E/(2G) − 1.
double tube_shear_rigidity(const Tube& t) {
  return shear_coefficient(10.0 / 12.0, t.E / (2 * t.G) - 1) * t.G * t.A;
}

TEST(FeaClosedForm, CowperShearCoefficientOfSolidAndThinCircles) {
  // Cowper (1966), Table 1: solid circle 6(1+ν)/(7+6ν); thin-walled tube 2(1+ν)/(4+3ν).
  for (const double nu : {0.0, 0.3, 0.375, 0.5}) {
    EXPECT_NEAR(shear_coefficient(0.0, nu), 6 * (1 + nu) / (7 + 6 * nu), 1e-15) << nu;
    EXPECT_NEAR(shear_coefficient(1.0, nu), 2 * (1 + nu) / (4 + 3 * nu), 1e-15) << nu;
  }
  // The paper's 12/10 mm copper (ν = 0.375) lies between, near the thin wall's 0.537.
  EXPECT_NEAR(shear_coefficient(10.0 / 12.0, 0.375), 0.5436, 1e-4);
}

TEST(FeaClosedForm, CantileverWithShearUnderItsOwnWeight) {
  // Tip deflection wL⁴/8EI + wL²/2κGA; the section's rotation wL³/6EI is the bending one.
  FeaSettings settings;
  settings.shear = true;
  const Tube t(12, 10, test::copper());
  const double kga = tube_shear_rigidity(t), EI = t.E * t.I, w = t.w_per_g * kG;
  for (const double length_mm : {400.0, 50.0}) {
    const FeaModel model(test::make_pipe({{"A", {0, 0, 0}}, {"B", {length_mm, 0, 0}}}, {{"A", "B"}}), settings);
    DeformationWorkspace ws;
    const auto& r = ws.solve(model, 0, 0.0);
    const double L = length_mm / 1000.0;
    const double bending = w * L * L * L * L / (8 * EI), shear = w * L * L / (2 * kga);
    EXPECT_GT(shear, 1e-3 * bending);  // far above the tolerance: the test sees the shear part
    const auto u = r.displacement(1, {0, 0, -kG});
    EXPECT_LT(rel_err(u(2), -(bending + shear)), kTol) << length_mm;
    EXPECT_LT(rel_err(u(4), w * L * L * L / (6 * EI)), kTol) << length_mm;
  }
  // Off (the default), the same cantilever is Euler–Bernoulli's.
  const FeaModel plain(cantilever());
  EXPECT_EQ(plain.section(0).props.shear_rigidity_n, std::numeric_limits<double>::infinity());
}

TEST(FeaClosedForm, CantileverWithShearUnderATipLoad) {
  // PL³/3EI + PL/κGA at the tip of a 100 mm cantilever of four elements, through the reference
  // assembly (clamped node 0, load P on node 4); and PL³/3EI when rigid in shear.
  const Tube t(12, 10, test::copper());
  const double L = 0.1, P = 25.0, EI = t.E * t.I, kga = tube_shear_rigidity(t);
  for (const double rigidity : {kga, std::numeric_limits<double>::infinity()}) {
    BeamModel beam;
    TubeProperties props;
    props.ea_n = t.E * t.A;
    props.ei_nm2 = EI;
    props.gj_nm2 = t.G * t.J;
    props.mass_per_length_kg_m = t.w_per_g;
    props.shear_rigidity_n = rigidity;
    for (int n = 0; n <= 4; ++n) beam.nodes.emplace_back(L * n / 4.0, 0.0, 0.0);
    for (int e = 0; e < 4; ++e) beam.elements.push_back(BeamElement{e, e + 1, props, e});
    const Eigen::MatrixXd k = Eigen::MatrixXd(assemble_full_stiffness(beam)).bottomRightCorner(24, 24);
    Eigen::VectorXd f = Eigen::VectorXd::Zero(24);
    f(18 + 2) = -P;  // node 4, z
    const Eigen::VectorXd u = k.ldlt().solve(f);
    const double expected = P * L * L * L / (3 * EI) + P * L / rigidity;
    EXPECT_LT(rel_err(u(18 + 2), -expected), kTol) << rigidity;
    EXPECT_LT(rel_err(u(18 + 4), P * L * L / (2 * EI)), kTol) << rigidity;  // tip rotation
  }
}

}  // namespace
}  // namespace pipegrasp::fea
