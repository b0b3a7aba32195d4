// The condensed KKT solver against the full augmented system, assembled densely here.
#if STYLECOST_CONDENSED_KKT
#include "core/planning/kkt_solver.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <IpDenseVector.hpp>
#include <catch2/catch.hpp>
#include <random>

#include "core/planning/third_party/ipopt/IpGenTMatrix.hpp"
#include "core/planning/third_party/ipopt/IpSymTMatrix.hpp"

using namespace stylecost;
using Ipopt::SmartPtr;

namespace {

struct System {
  int n = 0, mc = 0, md = 0;
  SmartPtr<Ipopt::SymTMatrix> W;
  SmartPtr<Ipopt::GenTMatrix> Jc, Jd;
  SmartPtr<Ipopt::DenseVector> Dx, Ds, Dc, Dd;
  double dx = 0, ds = 0, dc = 0, dd = 0;
  Eigen::MatrixXd Wd, Jcd, Jdd;  // dense copies
};

SmartPtr<Ipopt::DenseVector> Vec(const Eigen::VectorXd& v) {
  SmartPtr<Ipopt::DenseVectorSpace> sp = new Ipopt::DenseVectorSpace(static_cast<int>(v.size()));
  SmartPtr<Ipopt::DenseVector> out = sp->MakeNewDenseVector();
  if (v.size() > 0) Eigen::Map<Eigen::VectorXd>(out->Values(), v.size()) = v;
  return out;
}

Eigen::VectorXd Get(const Ipopt::DenseVector& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.ExpandedValues(), v.Dim());
}

// Banded W (band half-width 3, some entries duplicated), rows of J spanning up to 4 columns.
System Random(std::mt19937_64* rng, int n, int mc, int md, double w_shift, bool with_dd) {
  std::normal_distribution<double> g(0, 1);
  std::uniform_real_distribution<double> u(0.01, 3);
  System s;
  s.n = n;
  s.mc = mc;
  s.md = md;
  std::vector<int> ir, jc;
  std::vector<double> val;
  s.Wd.setZero(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = std::max(0, i - 3); j <= i; ++j) {
      const double v = g(*rng) + (i == j ? w_shift : 0.0);
      ir.push_back(i + 1);
      jc.push_back(j + 1);
      val.push_back(v);
      s.Wd(i, j) += v;
      if (i != j) s.Wd(j, i) += v;
    }
  ir.push_back(1);  // a duplicate entry: Ipopt sums them
  jc.push_back(1);
  val.push_back(0.5);
  s.Wd(0, 0) += 0.5;
  SmartPtr<Ipopt::SymTMatrixSpace> wsp =
      new Ipopt::SymTMatrixSpace(n, static_cast<int>(ir.size()), ir.data(), jc.data());
  s.W = wsp->MakeNewSymTMatrix();
  s.W->SetValues(val.data());
  auto jac = [&](int m, Eigen::MatrixXd* dense) {
    std::vector<int> r, c;
    std::vector<double> v;
    dense->setZero(m, n);
    std::uniform_int_distribution<int> first(0, std::max(0, n - 4));
    for (int row = 0; row < m; ++row) {
      const int c0 = first(*rng);
      for (int k = 0; k < 4 && c0 + k < n; ++k) {
        r.push_back(row + 1);
        c.push_back(c0 + k + 1);
        v.push_back(g(*rng));
        (*dense)(row, c0 + k) += v.back();
      }
      if (row % 5 == 1) {  // a duplicated entry: Ipopt sums them
        r.push_back(row + 1);
        c.push_back(c0 + 1);
        v.push_back(g(*rng));
        (*dense)(row, c0) += v.back();
      }
    }
    SmartPtr<Ipopt::GenTMatrixSpace> sp =
        new Ipopt::GenTMatrixSpace(m, n, static_cast<int>(r.size()), r.data(), c.data());
    SmartPtr<Ipopt::GenTMatrix> M = sp->MakeNewGenTMatrix();
    if (!v.empty()) M->SetValues(v.data());
    return M;
  };
  s.Jc = jac(mc, &s.Jcd);
  s.Jd = jac(md, &s.Jdd);
  Eigen::VectorXd dxv(n), dsv(md), ddv(md), dcv(mc);
  for (int i = 0; i < n; ++i) dxv[i] = u(*rng);
  for (int i = 0; i < md; ++i) dsv[i] = std::pow(10.0, 4 * u(*rng) - 6);  // z/s: 1e-6 .. 1e6
  for (int i = 0; i < md; ++i) ddv[i] = with_dd ? -u(*rng) : 0.0;
  for (int i = 0; i < mc; ++i) dcv[i] = -u(*rng);
  s.Dx = Vec(dxv);
  s.Ds = Vec(dsv);
  s.Dd = Vec(ddv);
  s.Dc = Vec(dcv);
  s.dx = 1e-4;
  s.ds = 1e-8;
  s.dc = 1e-6;
  s.dd = 1e-6;
  return s;
}

// The full system of IpAugSystemSolver.hpp, in the order x, s, c, d.
Eigen::MatrixXd Full(const System& s) {
  const int n = s.n, mc = s.mc, md = s.md, N = n + md + mc + md;
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(N, N);
  K.topLeftCorner(n, n) = s.Wd;
  K.topLeftCorner(n, n).diagonal() += Get(*s.Dx) + Eigen::VectorXd::Constant(n, s.dx);
  K.block(n, n, md, md).diagonal() = Get(*s.Ds).array() + s.ds;
  K.block(n, n + md + mc, md, md) = -Eigen::MatrixXd::Identity(md, md);
  K.block(n + md + mc, n, md, md) = -Eigen::MatrixXd::Identity(md, md);
  K.block(n + md, 0, mc, n) = s.Jcd;
  K.block(0, n + md, n, mc) = s.Jcd.transpose();
  K.block(n + md, n + md, mc, mc).diagonal() = Get(*s.Dc).array() - s.dc;
  K.block(n + md + mc, 0, md, n) = s.Jdd;
  K.block(0, n + md + mc, n, md) = s.Jdd.transpose();
  K.block(n + md + mc, n + md + mc, md, md).diagonal() = Get(*s.Dd).array() - s.dd;
  return K;
}

Ipopt::ESymSolverStatus Solve(CondensedKktSolver* solver, const System& s,
                              const Eigen::VectorXd& rhs, Eigen::VectorXd* sol) {
  const int n = s.n, mc = s.mc, md = s.md;
  SmartPtr<Ipopt::DenseVector> rx = Vec(rhs.segment(0, n)), rs = Vec(rhs.segment(n, md)),
                               rc = Vec(rhs.segment(n + md, mc)),
                               rd = Vec(rhs.segment(n + md + mc, md));
  SmartPtr<Ipopt::DenseVector> sx = Vec(Eigen::VectorXd::Zero(n)),
                               ss = Vec(Eigen::VectorXd::Zero(md)),
                               sc = Vec(Eigen::VectorXd::Zero(mc)),
                               sd = Vec(Eigen::VectorXd::Zero(md));
  const auto st =
      solver->Solve(GetRawPtr(s.W), 1.0, GetRawPtr(s.Dx), s.dx, GetRawPtr(s.Ds), s.ds,
                    GetRawPtr(s.Jc), GetRawPtr(s.Dc), s.dc, GetRawPtr(s.Jd), GetRawPtr(s.Dd), s.dd,
                    *rx, *rs, *rc, *rd, *sx, *ss, *sc, *sd, true, mc + md);
  sol->resize(rhs.size());
  *sol << Get(*sx), Get(*ss), Get(*sc), Get(*sd);
  return st;
}

}  // namespace

TEST_CASE("The condensed KKT solver solves Ipopt's augmented system and reports its inertia") {
  std::mt19937_64 rng(7);
  int solved = 0, refused = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const int n = 5 + trial % 9, mc = trial % 3 == 0 ? 2 : 0, md = 3 + trial % 17;
    // Diagonal shifts from clearly indefinite to clearly definite W.
    const double shift = -4.0 + 0.2 * trial;
    System s = Random(&rng, n, mc, md, shift, trial % 2 == 0);
    const Eigen::MatrixXd K = Full(s);
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(K);
    const int negative = static_cast<int>((eig.eigenvalues().array() < 0).count());
    const bool inertia_right = negative == mc + md;
    std::normal_distribution<double> g(0, 1);
    Eigen::VectorXd rhs(K.rows());
    for (int i = 0; i < rhs.size(); ++i) rhs[i] = g(rng);
    CondensedKktSolver solver;
    Eigen::VectorXd sol;
    const auto st = Solve(&solver, s, rhs, &sol);
    INFO("trial " << trial << ": negative eigenvalues " << negative << ", expected " << mc + md);
    if (inertia_right) {
      REQUIRE(st == Ipopt::SYMSOLVER_SUCCESS);
      const double rel = (K * sol - rhs).norm() / rhs.norm();
      CHECK(rel < 1e-8 * std::max(1.0, K.norm()));
      CHECK(solver.NumberOfNegEVals() == mc + md);
      CHECK(solver.bandwidth() <= 3);
      ++solved;
    } else {
      CHECK(st == Ipopt::SYMSOLVER_WRONG_INERTIA);
      CHECK(solver.NumberOfNegEVals() > mc + md);
      ++refused;
    }
  }
  CHECK(solved >= 20);  // both kinds occur
  CHECK(refused >= 10);
}

TEST_CASE("The condensed KKT solver factors once per system and again when a value changes") {
  std::mt19937_64 rng(3);
  System s = Random(&rng, 9, 0, 12, 8.0, false);
  CondensedKktSolver solver;
  Eigen::VectorXd rhs = Eigen::VectorXd::Ones(9 + 24), sol, sol2;
  REQUIRE(Solve(&solver, s, rhs, &sol) == Ipopt::SYMSOLVER_SUCCESS);
  REQUIRE(Solve(&solver, s, 2 * rhs, &sol2) == Ipopt::SYMSOLVER_SUCCESS);
  CHECK(solver.factorizations() == 1);
  CHECK((sol2 - 2 * sol).norm() < 1e-9 * sol.norm());
  Eigen::VectorXd ds = Get(*s.Ds);
  ds[0] *= 10;
  Eigen::Map<Eigen::VectorXd>(s.Ds->Values(), ds.size()) = ds;  // a new tag
  REQUIRE(Solve(&solver, s, rhs, &sol2) == Ipopt::SYMSOLVER_SUCCESS);
  CHECK(solver.factorizations() == 2);
  const double rel = (Full(s) * sol2 - rhs).norm() / rhs.norm();
  CHECK(rel < 1e-9);
}
#endif
