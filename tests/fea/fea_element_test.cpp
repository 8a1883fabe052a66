// The element matrices against their textbook definitions: the local 12 × 12 Euler–Bernoulli
// matrix rotated with Tᵀ K T, rigid-body modes, and the resultant of the consistent loads.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "fea/beam_model.hpp"

namespace pipegrasp::fea {
namespace {

// McGuire/Przemieniecki local stiffness, x along the element, I_y = I_z = I.
Eigen::Matrix<double, 12, 12> local_stiffness(double L, const TubeProperties& p) {
  const double EA = p.ea_n, EI = p.ei_nm2, GJ = p.gj_nm2;
  Eigen::Matrix<double, 12, 12> k = Eigen::Matrix<double, 12, 12>::Zero();
  const double a = EA / L, t = GJ / L;
  const double b12 = 12 * EI / (L * L * L), b6 = 6 * EI / (L * L), b4 = 4 * EI / L, b2 = 2 * EI / L;
  k(0, 0) = k(6, 6) = a;
  k(0, 6) = k(6, 0) = -a;
  k(3, 3) = k(9, 9) = t;
  k(3, 9) = k(9, 3) = -t;
  // bending in the x–y plane: v, θz
  k(1, 1) = k(7, 7) = b12;
  k(1, 7) = k(7, 1) = -b12;
  k(1, 5) = k(5, 1) = k(1, 11) = k(11, 1) = b6;
  k(7, 5) = k(5, 7) = k(7, 11) = k(11, 7) = -b6;
  k(5, 5) = k(11, 11) = b4;
  k(5, 11) = k(11, 5) = b2;
  // bending in the x–z plane: w, θy
  k(2, 2) = k(8, 8) = b12;
  k(2, 8) = k(8, 2) = -b12;
  k(2, 4) = k(4, 2) = k(2, 10) = k(10, 2) = -b6;
  k(8, 4) = k(4, 8) = k(8, 10) = k(10, 8) = b6;
  k(4, 4) = k(10, 10) = b4;
  k(4, 10) = k(10, 4) = b2;
  return k;
}

TubeProperties some_tube() { return {3.8e6, 58.0, 42.0, 0.31}; }

TEST(FeaElement, StiffnessEqualsRotatedLocalMatrix) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Vector3d a(u(rng), u(rng), u(rng));
    const Eigen::Vector3d b = a + 0.3 * Eigen::Vector3d(u(rng), u(rng), u(rng));
    const double L = (b - a).norm();
    const Eigen::Vector3d ex = (b - a) / L;
    // Any roll of the local y, z axes about x gives the same tube matrix.
    Eigen::Vector3d ey = ex.unitOrthogonal();
    ey = Eigen::AngleAxisd(u(rng) * 3.0, ex) * ey;
    const Eigen::Vector3d ez = ex.cross(ey);
    Eigen::Matrix3d R;
    R.row(0) = ex;
    R.row(1) = ey;
    R.row(2) = ez;
    Eigen::Matrix<double, 12, 12> T = Eigen::Matrix<double, 12, 12>::Zero();
    for (int i = 0; i < 4; ++i) T.block<3, 3>(3 * i, 3 * i) = R;
    const auto want = (T.transpose() * local_stiffness(L, some_tube()) * T).eval();
    const auto got = element_stiffness(a, b, some_tube());
    EXPECT_LE((got - want).cwiseAbs().maxCoeff(), 1e-12 * want.cwiseAbs().maxCoeff());
    EXPECT_LE((got - got.transpose()).cwiseAbs().maxCoeff(), 0.0);
  }
}

TEST(FeaElement, RigidBodyMotionsCostNoForce) {
  const Eigen::Vector3d a(0.1, -0.2, 0.05), b(0.12, -0.18, 0.07);
  const auto k = element_stiffness(a, b, some_tube());
  const Eigen::Vector3d x0(0.3, 0.1, -0.4);
  for (int mode = 0; mode < 6; ++mode) {
    Eigen::Matrix<double, 12, 1> q;
    if (mode < 3) {
      const Eigen::Vector3d t = Eigen::Vector3d::Unit(mode);
      q << t, Eigen::Vector3d::Zero(), t, Eigen::Vector3d::Zero();
    } else {
      const Eigen::Vector3d th = Eigen::Vector3d::Unit(mode - 3);
      q << th.cross(a - x0), th, th.cross(b - x0), th;
    }
    EXPECT_LE((k * q).cwiseAbs().maxCoeff(), 1e-9 * k.cwiseAbs().maxCoeff()) << "mode " << mode;
  }
}

TEST(FeaElement, ConsistentLoadHasTheWeightsResultant) {
  const Eigen::Vector3d a(0.0, 0.0, 0.0), b(0.3, 0.4, 0.0);  // L = 0.5
  const Eigen::Vector3d g(0.3, -2.0, -9.0);
  const TubeProperties p = some_tube();
  const auto f = element_gravity_load(a, b, p, g);
  const double L = 0.5;
  const Eigen::Vector3d weight = p.mass_per_length_kg_m * L * g;
  EXPECT_LE((f.segment<3>(0) + f.segment<3>(6) - weight).norm(), 1e-15 * weight.norm());
  // Moment about node a: the weight acts at the midpoint.
  const Eigen::Vector3d moment = f.segment<3>(3) + f.segment<3>(9) + (b - a).cross(f.segment<3>(6));
  const Eigen::Vector3d want = (0.5 * (b - a)).cross(weight);
  EXPECT_LE((moment - want).norm(), 1e-14 * want.norm());
  // End moments ±(L²/12) ê × w.
  const Eigen::Vector3d e = (b - a) / L;
  const Eigen::Vector3d m1 = L * L / 12.0 * e.cross(p.mass_per_length_kg_m * g);
  EXPECT_LE((f.segment<3>(3) - m1).norm(), 1e-15 * m1.norm());
  EXPECT_LE((f.segment<3>(9) + m1).norm(), 1e-15 * m1.norm());
}

}  // namespace
}  // namespace pipegrasp::fea
