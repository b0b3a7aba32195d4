// Ipopt's augmented (KKT) system solved by condensing it onto the primal variables, for problems
// whose constraints are all inequalities (or equalities with a dual regularization): slacks and
// multipliers are eliminated, leaving S = W + D_x + delta_x I + J_d' Sigma_d J_d + J_c' Sigma_c
// J_c (n x n), which is banded for trajectories (a constraint row couples a few neighbouring
// waypoints). A banded Cholesky (LAPACK dpbtrf) factors S; S positive definite is exactly the
// inertia Ipopt asks for (n + m_s positive, m_c + m_d negative eigenvalues), so a failed
// factorization reports wrong inertia and Ipopt regularizes. Replaces MUMPS on the ~n + 2m
// sparse system, whose per-call set-up dominated small planning problems.
//
// Needs Ipopt's internal headers, which Debian does not ship: core/planning/third_party/ipopt holds
// those of the installed version (3.11.9), and CMake enables this only for that version.
#pragma once

#include <Eigen/Core>
#include <Eigen/LU>
#include <vector>

#include "core/planning/third_party/ipopt/IpAugSystemSolver.hpp"

namespace stylecost {

class CondensedKktSolver : public Ipopt::AugSystemSolver {
 public:
  CondensedKktSolver() = default;
  bool InitializeImpl(const Ipopt::OptionsList&, const std::string&) override { return true; }
  Ipopt::ESymSolverStatus MultiSolve(const Ipopt::SymMatrix* W, double W_factor,
                                     const Ipopt::Vector* D_x, double delta_x,
                                     const Ipopt::Vector* D_s, double delta_s,
                                     const Ipopt::Matrix* J_c, const Ipopt::Vector* D_c,
                                     double delta_c, const Ipopt::Matrix* J_d,
                                     const Ipopt::Vector* D_d, double delta_d,
                                     std::vector<Ipopt::SmartPtr<const Ipopt::Vector>>& rhs_xV,
                                     std::vector<Ipopt::SmartPtr<const Ipopt::Vector>>& rhs_sV,
                                     std::vector<Ipopt::SmartPtr<const Ipopt::Vector>>& rhs_cV,
                                     std::vector<Ipopt::SmartPtr<const Ipopt::Vector>>& rhs_dV,
                                     std::vector<Ipopt::SmartPtr<Ipopt::Vector>>& sol_xV,
                                     std::vector<Ipopt::SmartPtr<Ipopt::Vector>>& sol_sV,
                                     std::vector<Ipopt::SmartPtr<Ipopt::Vector>>& sol_cV,
                                     std::vector<Ipopt::SmartPtr<Ipopt::Vector>>& sol_dV,
                                     bool check_NegEVals, Ipopt::Index numberOfNegEVals) override;
  // Negative eigenvalues of the last factorized system: exactly m_c + m_d when S was positive
  // definite, otherwise a lower bound (m_c + m_d + 1).
  Ipopt::Index NumberOfNegEVals() const override { return neg_evals_; }
  bool ProvidesInertia() const override { return true; }
  bool IncreaseQuality() override { return false; }  // Cholesky has no pivot tolerance

  int factorizations() const { return factorizations_; }
  int bandwidth() const { return kd_; }  // sub-diagonals of S in the last factorization

 private:
  struct Triplets {
    std::vector<int> row, col;  // 0-based
    std::vector<double> val;
  };
  struct Tags {
    const void* ptr[7] = {};
    unsigned int tag[7] = {};
    double scalar[5] = {};
    bool operator==(const Tags& o) const;
  };
  // Factors S for the given system; returns false on a malformed system (message in error_).
  bool Factor(const Ipopt::SymMatrix* W, double W_factor, const Ipopt::Vector* D_x, double delta_x,
              const Ipopt::Vector* D_s, double delta_s, const Ipopt::Matrix* J_c,
              const Ipopt::Vector* D_c, double delta_c, const Ipopt::Matrix* J_d,
              const Ipopt::Vector* D_d, double delta_d, int n, int mc, int md);
  static void Read(const Ipopt::Matrix* M, Triplets* t);
  // S into band_ from the triplets, Sigmas, w_factor_ and dx_ of the last Factor.
  void AssembleBand();
  // Rows of a triplet matrix grouped by their column lists, for J' Sigma J.
  struct RowGroups {
    struct G {
      std::vector<int> cols;     // ascending (a duplicated entry appears twice)
      std::vector<int> rows;     // rows of the group
      std::vector<int> entries;  // triplet index of rows[i]'s c-th column: [i * cols + c]
    };
    std::vector<int> row, col;  // the structure this grouping is for
    int m = -1;
    std::vector<G> groups;
  };
  static void Group(const Triplets& t, int m, RowGroups* out);

  Tags tags_;
  bool have_factor_ = false;
  bool positive_definite_ = false;
  int n_ = 0, mc_ = 0, md_ = 0, kd_ = 0;
  Ipopt::Index neg_evals_ = 0;
  int factorizations_ = 0;
  Triplets jc_, jd_, w_;
  Eigen::VectorXd a_s_, sigma_d_, sigma_c_;
  Eigen::MatrixXd band_;  // (kd + 1) x n, LAPACK lower band storage; Cholesky factor once factored
  double w_factor_ = 1;
  Eigen::VectorXd dx_;                       // D_x + delta_x
  Eigen::PartialPivLU<Eigen::MatrixXd> lu_;  // of S when it is not positive definite
  bool lu_ready_ = false;
  RowGroups groups_c_, groups_d_;
  Eigen::MatrixXd scratch_v_, scratch_m_;  // S when it is not positive definite (for a plain solve)
};

}  // namespace stylecost
