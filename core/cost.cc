#include "core/cost.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace stylecost {

BlockTridiagonal::BlockTridiagonal(int D_, int T_) : D(D_), T(T_) {
  diag.assign(T, Eigen::MatrixXd::Zero(D, D));
  lower.assign(T > 0 ? T - 1 : 0, Eigen::MatrixXd::Zero(D, D));
}

void BlockTridiagonal::SetZero() {
  for (auto& b : diag) b.setZero();
  for (auto& b : lower) b.setZero();
}

Eigen::MatrixXd BlockTridiagonal::ToDense() const {
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(D * T, D * T);
  for (int t = 0; t < T; ++t) H.block(t * D, t * D, D, D) = diag[t];
  for (int t = 0; t + 1 < T; ++t) {
    H.block((t + 1) * D, t * D, D, D) = lower[t];
    H.block(t * D, (t + 1) * D, D, D) = lower[t].transpose();
  }
  return H;
}

void Cost::CheckSize(const Eigen::Ref<const Eigen::MatrixXd>& x) const {
  const int want = ExpectedDof();
  if (want >= 0 && x.rows() != want) {
    std::ostringstream os;
    os << Describe() << ": expected a trajectory with " << want << " joints, got " << x.rows();
    throw std::invalid_argument(os.str());
  }
  if (x.cols() < 2) throw std::invalid_argument(Describe() + ": expected at least 2 waypoints");
}

double Cost::Eval(const Eigen::Ref<const Eigen::MatrixXd>& x, Eigen::MatrixXd* grad) const {
  CheckSize(x);
  if (grad) grad->setZero(x.rows(), x.cols());
  return DoEval(x, grad);
}

void Cost::AddHessian(const Eigen::Ref<const Eigen::MatrixXd>& x, double weight,
                      BlockTridiagonal* H) const {
  CheckSize(x);
  if (H->D != x.rows() || H->T != x.cols())
    throw std::invalid_argument(Describe() + ": Hessian blocks do not match the trajectory size");
  DoAddHessian(x, weight, H);
}

void Cost::AddDenseHessian(const Eigen::Ref<const Eigen::MatrixXd>& x, double weight,
                           Eigen::MatrixXd* H) const {
  CheckSize(x);
  const Eigen::Index n = x.size();
  if (H->rows() != n || H->cols() != n)
    throw std::invalid_argument(Describe() + ": dense Hessian does not match the trajectory size");
  DoAddDenseHessian(x, weight, H);
}

void Cost::DoAddDenseHessian(const Eigen::Ref<const Eigen::MatrixXd>& x, double weight,
                             Eigen::MatrixXd* H) const {
  BlockTridiagonal B(static_cast<int>(x.rows()), static_cast<int>(x.cols()));
  DoAddHessian(x, weight, &B);
  *H += B.ToDense();
}

void AddDifferencedHessian(const Cost& cost, const Eigen::Ref<const Eigen::MatrixXd>& x,
                           double weight, Eigen::MatrixXd* H) {
  const int n = static_cast<int>(x.size());
  if (H->rows() != n || H->cols() != n)
    throw std::invalid_argument(cost.Describe() + ": dense Hessian does not match the trajectory");
  constexpr double h = 1e-6;  // rad
  Eigen::MatrixXd g0, g1, xx = x, Hx(n, n);
  cost.Eval(x, &g0);
  for (int i = 0; i < n; ++i) {
    xx.data()[i] += h;
    cost.Eval(xx, &g1);
    g1 -= g0;
    Hx.col(i) = Eigen::Map<const Eigen::VectorXd>(g1.data(), n) / h;
    xx.data()[i] = x.data()[i];
  }
  *H += weight * PsdPart(0.5 * (Hx + Hx.transpose()));
}

Eigen::MatrixXd PsdPart(const Eigen::MatrixXd& symmetric) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(symmetric);
  return es.eigenvectors() * es.eigenvalues().cwiseMax(0).asDiagonal() *
         es.eigenvectors().transpose();
}

double SsdCost::DoEval(const Eigen::Ref<const Eigen::MatrixXd>& x, Eigen::MatrixXd* grad) const {
  double c = 0.0;
  for (int t = 0; t + 1 < x.cols(); ++t) {
    const Eigen::VectorXd d = x.col(t + 1) - x.col(t);
    c += d.squaredNorm();
    if (grad) {
      grad->col(t + 1) += 2.0 * d;
      grad->col(t) -= 2.0 * d;
    }
  }
  return c;
}

void SsdCost::DoAddHessian(const Eigen::Ref<const Eigen::MatrixXd>& x, double weight,
                           BlockTridiagonal* H) const {
  const int T = static_cast<int>(x.cols());
  for (int t = 0; t + 1 < T; ++t) {
    H->diag[t].diagonal().array() += 2.0 * weight;
    H->diag[t + 1].diagonal().array() += 2.0 * weight;
    H->lower[t].diagonal().array() -= 2.0 * weight;
  }
}

void WeightedSumCost::AddCost(const std::string& name, std::shared_ptr<const Cost> cost,
                              double weight, bool base) {
  if (!cost) throw std::invalid_argument("cost term '" + name + "' is null");
  if (!std::isfinite(weight))
    throw std::invalid_argument("cost term '" + name + "' has a non-finite weight");
  for (const auto& t : terms_)
    if (t.name == name) throw std::invalid_argument("duplicate cost term name '" + name + "'");
  if (base && this->base())
    throw std::invalid_argument("cost term '" + name + "': a second base term");
  terms_.push_back({name, std::move(cost), weight, base});
}

const WeightedSumCost::Term* WeightedSumCost::base() const {
  for (const auto& t : terms_)
    if (t.base) return &t;
  return nullptr;
}

std::vector<double> WeightedSumCost::TermValues(const Eigen::Ref<const Eigen::MatrixXd>& x) const {
  std::vector<double> v;
  for (const auto& t : terms_) v.push_back(t.cost->Eval(x, nullptr));
  return v;
}

bool WeightedSumCost::HasDenseHessian() const {
  for (const Term& t : terms_)
    if (t.cost->HasDenseHessian()) return true;
  return false;
}

bool WeightedSumCost::HessianIsExact() const {
  for (const auto& t : terms_)
    if (!t.cost->HessianIsExact()) return false;
  return true;
}

int WeightedSumCost::ExpectedDof() const {
  int d = -1;
  for (const auto& t : terms_) {
    const int e = t.cost->ExpectedDof();
    if (e >= 0 && d >= 0 && e != d)
      throw std::invalid_argument("cost terms disagree on the number of joints");
    if (e >= 0) d = e;
  }
  return d;
}

std::string WeightedSumCost::Describe() const {
  std::ostringstream os;
  for (size_t i = 0; i < terms_.size(); ++i)
    os << (i ? " + " : "") << terms_[i].weight << " * " << terms_[i].name;
  return terms_.empty() ? "0" : os.str();
}

double WeightedSumCost::DoEval(const Eigen::Ref<const Eigen::MatrixXd>& x,
                               Eigen::MatrixXd* grad) const {
  double c = 0.0;
  Eigen::MatrixXd g;
  for (const auto& t : terms_) {
    if (t.weight == 0.0) continue;
    c += t.weight * t.cost->Eval(x, grad ? &g : nullptr);
    if (grad) *grad += t.weight * g;
  }
  return c;
}

void WeightedSumCost::DoAddHessian(const Eigen::Ref<const Eigen::MatrixXd>& x, double weight,
                                   BlockTridiagonal* H) const {
  for (const auto& t : terms_)
    if (t.weight != 0.0) t.cost->AddHessian(x, weight * t.weight, H);
}

void WeightedSumCost::DoAddDenseHessian(const Eigen::Ref<const Eigen::MatrixXd>& x, double weight,
                                        Eigen::MatrixXd* H) const {
  for (const auto& t : terms_)
    if (t.weight != 0.0) t.cost->AddDenseHessian(x, weight * t.weight, H);
}

}  // namespace stylecost
