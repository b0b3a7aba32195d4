#include "core/planning/kkt_solver.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <map>
#include <utility>

#include "core/planning/third_party/ipopt/IpTripletHelper.hpp"

// LAPACK (Fortran ABI: trailing hidden lengths of the character arguments).
extern "C" {
void dpbtrf_(const char* uplo, const int* n, const int* kd, double* ab, const int* ldab, int* info,
             size_t uplo_len);
void dpbtrs_(const char* uplo, const int* n, const int* kd, const int* nrhs, const double* ab,
             const int* ldab, double* b, const int* ldb, int* info, size_t uplo_len);
}

namespace stylecost {

using Ipopt::ESymSolverStatus;
using Ipopt::SmartPtr;
using Ipopt::TripletHelper;

namespace {

// Values of an Ipopt vector (any kind: dense, homogeneous, compound); null is zero.
Eigen::VectorXd Values(const Ipopt::Vector* v, int n) {
  Eigen::VectorXd out = Eigen::VectorXd::Zero(n);
  if (v && n > 0) TripletHelper::FillValuesFromVector(n, *v, out.data());
  return out;
}

}  // namespace

bool CondensedKktSolver::Tags::operator==(const Tags& o) const {
  for (int i = 0; i < 7; ++i)
    if (ptr[i] != o.ptr[i] || tag[i] != o.tag[i]) return false;
  for (int i = 0; i < 5; ++i)
    if (scalar[i] != o.scalar[i]) return false;
  return true;
}

void CondensedKktSolver::Read(const Ipopt::Matrix* M, Triplets* t) {
  t->row.clear();
  t->col.clear();
  t->val.clear();
  if (!M) return;
  const int nz = TripletHelper::GetNumberEntries(*M);
  t->row.resize(nz);
  t->col.resize(nz);
  t->val.resize(nz);
  if (nz == 0) return;
  TripletHelper::FillRowCol(nz, *M, t->row.data(), t->col.data(), 0, 0);
  TripletHelper::FillValues(nz, *M, t->val.data());
  for (int k = 0; k < nz; ++k) {  // Ipopt's triplets count from 1
    --t->row[k];
    --t->col[k];
  }
}

void CondensedKktSolver::Group(const Triplets& t, int m, RowGroups* out) {
  out->row = t.row;
  out->col = t.col;
  out->m = m;
  out->groups.clear();
  // Each row's entries in ascending column order; a duplicated entry keeps its own slot.
  std::vector<std::vector<std::pair<int, int>>> rows(m);  // (column, entry)
  for (size_t k = 0; k < t.row.size(); ++k)
    rows[t.row[k]].push_back({t.col[k], static_cast<int>(k)});
  std::map<std::vector<int>, int> index;
  std::vector<int> cols;
  for (int r = 0; r < m; ++r) {
    auto& e = rows[r];
    if (e.empty()) continue;
    std::sort(e.begin(), e.end());
    cols.clear();
    for (const auto& ce : e) cols.push_back(ce.first);
    auto it = index.find(cols);
    if (it == index.end()) {
      it = index.emplace(cols, static_cast<int>(out->groups.size())).first;
      out->groups.push_back({});
      out->groups.back().cols = cols;
    }
    RowGroups::G& g = out->groups[it->second];
    g.rows.push_back(r);
    for (const auto& ce : e) g.entries.push_back(ce.second);
  }
}

bool CondensedKktSolver::Factor(const Ipopt::SymMatrix* W, double W_factor,
                                const Ipopt::Vector* D_x, double delta_x, const Ipopt::Vector* D_s,
                                double delta_s, const Ipopt::Matrix* J_c, const Ipopt::Vector* D_c,
                                double delta_c, const Ipopt::Matrix* J_d, const Ipopt::Vector* D_d,
                                double delta_d, int n, int mc, int md) {
  n_ = n;
  mc_ = mc;
  md_ = md;
  Read(W_factor != 0.0 ? W : nullptr, &w_);
  Read(J_c, &jc_);
  Read(J_d, &jd_);
  // Eliminated blocks: s = (r_s + d) / a_s, d = Sigma_d (J_d x - r_d - r_s / a_s),
  // c = Sigma_c (J_c x - r_c), with a_s = D_s + delta_s > 0, Sigma_d = 1 / (1 / a_s - e_d),
  // e_d = D_d - delta_d <= 0, Sigma_c = -1 / e_c, e_c = D_c - delta_c < 0.
  a_s_ = Values(D_s, md).array() + delta_s;
  const Eigen::VectorXd e_d = Values(D_d, md).array() - delta_d;
  const Eigen::VectorXd e_c = Values(D_c, mc).array() - delta_c;
  if (md > 0 && !(a_s_.minCoeff() > 0 && e_d.maxCoeff() <= 0)) return false;
  if (mc > 0 && !(e_c.maxCoeff() < 0)) return false;  // equalities need delta_c > 0 here
  sigma_d_ = (a_s_.cwiseInverse() - e_d).cwiseInverse();
  sigma_c_ = -e_c.cwiseInverse();

  // Bandwidth of S: the Hessian's entries and each constraint row's column span.
  kd_ = 0;
  for (size_t k = 0; k < w_.row.size(); ++k) kd_ = std::max(kd_, std::abs(w_.row[k] - w_.col[k]));
  auto row_spans = [&](const Triplets& t, int m) {
    std::vector<int> lo(m, n), hi(m, -1);
    for (size_t k = 0; k < t.row.size(); ++k) {
      lo[t.row[k]] = std::min(lo[t.row[k]], t.col[k]);
      hi[t.row[k]] = std::max(hi[t.row[k]], t.col[k]);
    }
    for (int r = 0; r < m; ++r)
      if (hi[r] >= lo[r]) kd_ = std::max(kd_, hi[r] - lo[r]);
  };
  row_spans(jc_, mc);
  row_spans(jd_, md);
  kd_ = std::min(kd_, std::max(0, n - 1));

  w_factor_ = W_factor;
  dx_ = Values(D_x, n).array() + delta_x;
  AssembleBand();
  ++factorizations_;
  const int ldab = kd_ + 1;
  int info = 0;
  if (n > 0) dpbtrf_("L", &n, &kd_, band_.data(), &ldab, &info, 1);
  positive_definite_ = info == 0;
  neg_evals_ = mc + md + (positive_definite_ ? 0 : 1);
  lu_ready_ = false;
  have_factor_ = true;
  return true;
}

void CondensedKktSolver::AssembleBand() {
  const int n = n_;
  band_.setZero(kd_ + 1, n);  // band_(i - j, j) = S(i, j), i >= j
  auto add = [&](int i, int j, double v) {
    if (i < j) std::swap(i, j);
    band_(i - j, j) += v;
  };
  for (size_t k = 0; k < w_.row.size(); ++k) {
    // A symmetric triplet matrix stores one triangle; an off-diagonal entry stands for two.
    add(w_.row[k], w_.col[k], w_factor_ * w_.val[k]);
  }
  for (int j = 0; j < n; ++j) band_(0, j) += dx_[j];
  // J' Sigma J by groups of rows with the same columns (a trajectory's rows share their
  // segment's window): one small dense product per group.
  auto add_rows = [&](const Triplets& t, int m, const Eigen::VectorXd& sigma, RowGroups* cache) {
    if (!(cache->row == t.row && cache->col == t.col && cache->m == m)) Group(t, m, cache);
    for (const RowGroups::G& g : cache->groups) {
      const int k = static_cast<int>(g.rows.size()), w = static_cast<int>(g.cols.size());
      Eigen::MatrixXd& V = scratch_v_;
      V.resize(k, w);
      for (int i = 0; i < k; ++i) {
        const double sq = std::sqrt(sigma[g.rows[i]]);
        for (int c = 0; c < w; ++c) V(i, c) = sq * t.val[g.entries[i * w + c]];
      }
      Eigen::MatrixXd& M = scratch_m_;
      M.setZero(w, w);
      M.selfadjointView<Eigen::Lower>().rankUpdate(V.transpose());
      for (int b = 0; b < w; ++b)
        for (int a = b; a < w; ++a)  // two slots of one column: both products of the pair
          add(g.cols[a], g.cols[b], (a != b && g.cols[a] == g.cols[b] ? 2 : 1) * M(a, b));
    }
  };
  add_rows(jd_, md_, sigma_d_, &groups_d_);
  add_rows(jc_, mc_, sigma_c_, &groups_c_);
}

ESymSolverStatus CondensedKktSolver::MultiSolve(
    const Ipopt::SymMatrix* W, double W_factor, const Ipopt::Vector* D_x, double delta_x,
    const Ipopt::Vector* D_s, double delta_s, const Ipopt::Matrix* J_c, const Ipopt::Vector* D_c,
    double delta_c, const Ipopt::Matrix* J_d, const Ipopt::Vector* D_d, double delta_d,
    std::vector<SmartPtr<const Ipopt::Vector>>& rhs_xV,
    std::vector<SmartPtr<const Ipopt::Vector>>& rhs_sV,
    std::vector<SmartPtr<const Ipopt::Vector>>& rhs_cV,
    std::vector<SmartPtr<const Ipopt::Vector>>& rhs_dV,
    std::vector<SmartPtr<Ipopt::Vector>>& sol_xV, std::vector<SmartPtr<Ipopt::Vector>>& sol_sV,
    std::vector<SmartPtr<Ipopt::Vector>>& sol_cV, std::vector<SmartPtr<Ipopt::Vector>>& sol_dV,
    bool check_NegEVals, Ipopt::Index numberOfNegEVals) {
  if (rhs_xV.empty()) return Ipopt::SYMSOLVER_SUCCESS;
  const int n = rhs_xV[0]->Dim(), mc = rhs_cV[0]->Dim(), md = rhs_dV[0]->Dim();
  if (rhs_sV[0]->Dim() != md) return Ipopt::SYMSOLVER_FATAL_ERROR;

  Tags now;
  const Ipopt::TaggedObject* objs[7] = {W, D_x, D_s, J_c, D_c, J_d, D_d};
  for (int i = 0; i < 7; ++i) {
    now.ptr[i] = objs[i];
    now.tag[i] = objs[i] ? objs[i]->GetTag() : 0;
  }
  const double scalars[5] = {W_factor, delta_x, delta_s, delta_c, delta_d};
  std::copy(scalars, scalars + 5, now.scalar);
  if (!have_factor_ || !(now == tags_) || n != n_ || mc != mc_ || md != md_) {
    have_factor_ = false;
    if (!Factor(W, W_factor, D_x, delta_x, D_s, delta_s, J_c, D_c, delta_c, J_d, D_d, delta_d, n,
                mc, md))
      return Ipopt::SYMSOLVER_FATAL_ERROR;
    tags_ = now;
  }
  if (check_NegEVals && (!positive_definite_ || numberOfNegEVals != neg_evals_))
    return Ipopt::SYMSOLVER_WRONG_INERTIA;

  auto mult = [](const Triplets& t, const Eigen::VectorXd& x, int m) {  // J x
    Eigen::VectorXd y = Eigen::VectorXd::Zero(m);
    for (size_t k = 0; k < t.row.size(); ++k) y[t.row[k]] += t.val[k] * x[t.col[k]];
    return y;
  };
  auto mult_t = [](const Triplets& t, const Eigen::VectorXd& y, Eigen::VectorXd* x) {  // += J'y
    for (size_t k = 0; k < t.row.size(); ++k) (*x)[t.col[k]] += t.val[k] * y[t.row[k]];
  };
  for (size_t i = 0; i < rhs_xV.size(); ++i) {
    const Eigen::VectorXd rx = Values(GetRawPtr(rhs_xV[i]), n);
    const Eigen::VectorXd rs = Values(GetRawPtr(rhs_sV[i]), md);
    const Eigen::VectorXd rc = Values(GetRawPtr(rhs_cV[i]), mc);
    const Eigen::VectorXd rd = Values(GetRawPtr(rhs_dV[i]), md);
    const Eigen::VectorXd rd_s = rd + rs.cwiseQuotient(a_s_);
    Eigen::VectorXd x = rx;
    mult_t(jd_, sigma_d_.cwiseProduct(rd_s), &x);
    mult_t(jc_, sigma_c_.cwiseProduct(rc), &x);
    if (positive_definite_) {
      const int ldab = kd_ + 1, one = 1;
      int info = 0;
      if (n > 0) dpbtrs_("L", &n, &kd_, &one, band_.data(), &ldab, x.data(), &n, &info, 1);
      if (info != 0) return Ipopt::SYMSOLVER_FATAL_ERROR;
    } else {
      if (!lu_ready_) {  // a solve without an inertia check (Ipopt rarely asks for one)
        AssembleBand();  // the failed Cholesky overwrote it
        Eigen::MatrixXd S = Eigen::MatrixXd::Zero(n, n);
        for (int j = 0; j < n; ++j)
          for (int o = 0; o <= kd_ && j + o < n; ++o) S(j + o, j) = S(j, j + o) = band_(o, j);
        lu_.compute(S);
        lu_ready_ = true;
      }
      x = lu_.solve(x);
      if (!x.allFinite()) return Ipopt::SYMSOLVER_SINGULAR;
    }
    const Eigen::VectorXd d = sigma_d_.cwiseProduct(mult(jd_, x, md) - rd_s);
    const Eigen::VectorXd s = (rs + d).cwiseQuotient(a_s_);
    const Eigen::VectorXd c = sigma_c_.cwiseProduct(mult(jc_, x, mc) - rc);
    if (n > 0) TripletHelper::PutValuesInVector(n, x.data(), *sol_xV[i]);
    if (md > 0) {
      TripletHelper::PutValuesInVector(md, s.data(), *sol_sV[i]);
      TripletHelper::PutValuesInVector(md, d.data(), *sol_dV[i]);
    }
    if (mc > 0) TripletHelper::PutValuesInVector(mc, c.data(), *sol_cV[i]);
  }
  return Ipopt::SYMSOLVER_SUCCESS;
}

}  // namespace stylecost
