#pragma once

#include <Eigen/Sparse>
#include <string>
#include <vector>

namespace vertiplan::conic {

using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

// Cone K = R_+^nonnegative x Q^{soc[0]} x ... ; rows of G in that order.
// Each second-order cone block (t, u) has t as its FIRST row: ||u||_2 <= t.
struct Cones {
  int nonnegative = 0;
  std::vector<int> soc;
  int rows() const;  // nonnegative + sum(soc)
};

// minimize 1/2 x'Px + q'x + objective_constant
// subject to A x = b,  G x + s = h,  s in K.
// P is symmetric positive semidefinite; only its upper triangle is read.
struct Problem {
  SparseMatrix P;  // n x n (may be empty: an LP/SOCP)
  Eigen::VectorXd q;
  SparseMatrix A;  // p x n (p may be 0)
  Eigen::VectorXd b;
  SparseMatrix G;  // m x n
  Eigen::VectorXd h;
  Cones cones;
  double objective_constant = 0.0;

  int num_variables() const { return static_cast<int>(q.size()); }
  // Empty when consistent; otherwise names the first bad field and the rule.
  std::string Validate() const;
};

}  // namespace vertiplan::conic
