#pragma once

#include <Eigen/SparseCholesky>
#include <memory>
#include <string>
#include <vector>

#include "solver/conic/cone_set.h"
#include "solver/conic/problem.h"
#include "solver/conic/sparse_ldl.h"

namespace vertiplan::conic {

// The quasi-definite KKT matrix
//   [ P + eps I        Ahat'      ]
//   [ Ahat       -(H + eps I)     ]     Ahat = [A; G], H = blkdiag(0_p, W'W)
// with second-order cones of dimension >= expansion_min_dim written as a
// diagonal plus two extra rows each (so the factor sees O(k) entries), its
// AMD ordering, symbolic analysis and LDL' factorisation, and solves with
// iterative refinement against the unregularised matrix.
//
// Orthant rows of Ahat with exactly one nonzero g in column j (variable
// bounds) can be eliminated (Options::eliminate_bounds): row i of the
// regularised system, g x_j - (H_i + eps) z_i = r_i, gives
// z_i = (g x_j - r_i) / (H_i + eps), so the factored matrix keeps only the
// other rows and gets g^2 / (H_i + eps) added to its (j, j) entry. The
// refinement still computes the residual of the FULL unregularised system
// (bound rows included, explicitly, in O(#bounds)), so its tolerances and the
// residual Solve() returns mean what they meant without elimination.
//
// Setup() does all analysis and allocation; the Fill*(), Factor() and
// Solve() members do not allocate (backend "ldl").
class KktSystem {
 public:
  struct Options {
    std::string backend = "ldl";  // "ldl" or "eigen"
    int expansion_min_dim = 3;
    bool eliminate_bounds = false;  // Settings::eliminate_bounds
    bool condense_socs = false;     // Settings::condense_socs
    double static_reg = 1e-8;
    double dynamic_eps = 1e-13;
    double dynamic_delta = 2e-7;
    int refinement_steps = 10;
    double refinement_abs_tol = 1e-12;
    double refinement_rel_tol = 1e-13;
  };

  // P: upper triangle (n x n), Ahat: (p + m) x n with the first p rows the
  // equalities and the remaining rows in the order of `cones`.
  // Returns "" or an error message.
  std::string Setup(const SparseMatrix& P, const SparseMatrix& Ahat, int p,
                    const ConeSet& cones, const Options& options);

  // Writes the values of P, Ahat (same pattern as at Setup) and the static
  // regularisation. Call after data updates.
  void FillData(const SparseMatrix& P, const SparseMatrix& Ahat);
  // Writes -(H + eps I) for the current scaling of `cones` (identity scaling
  // gives the matrix used for the initial point). Returns false if a cone
  // expansion is not representable.
  bool FillCones(const ConeSet& cones);
  // Numeric factorisation. Returns false on a non-finite pivot. After such
  // a failure the dynamic regularisation switches to the relative mode
  // (SparseLdl::Factor) until ResetPivoting(); the call that failed is
  // retried once in that mode.
  bool Factor();
  void ResetPivoting() { relative_pivoting_ = false; }
  bool relative_pivoting() const { return relative_pivoting_; }

  // Solves K [x; z] = [rx; rz] (sizes n and p + m). rhs and sol may alias.
  // Returns the final refinement residual (inf-norm).
  double Solve(const double* rx, const double* rz, double* x, double* z);
  // Two systems with the same factorisation in fused passes (the constant and
  // the affine direction). Returns the two final residuals in err[0..1] and
  // the right-hand sides' inf-norms in rhs_norm[0..1]. rel_floor (optional):
  // the refinement of system c also stops once its residual is below
  // rel_floor[c] * max(1, rhs_norm[c]).
  void Solve2(const double* rx1, const double* rz1, double* x1, double* z1,
              const double* rx2, const double* rz2, double* x2, double* z2,
              double* err, double* rhs_norm, const double* rel_floor = nullptr);

  // Changes the dynamic regularisation and refinement parameters (the
  // numeric fields of Options; the structural ones stay). Does not allocate.
  void SetNumericOptions(double dynamic_eps, double dynamic_delta,
                         int refinement_steps, double refinement_abs_tol,
                         double refinement_rel_tol);
  // Changes the static regularisation; call FillData() and FillCones()
  // afterwards. Does not allocate.
  void SetStaticRegularization(double eps);
  double static_regularization() const { return options_.static_reg; }
  // Residuals below `a` (inf-norm) end the refinement even when above the
  // refinement tolerances: the caller knows how accurate a direction must be.
  // 0 (the default) restores the plain tolerances. Does not allocate.
  void SetAcceptableResidual(double a) { acceptable_ = a; }
  // Inf-norm of the right-hand side of the last Solve().
  double last_rhs_norm() const { return last_rhs_norm_; }

  int n() const { return n_; }
  // Dimension of the factored matrix (eliminated bound rows excluded).
  int dim() const { return dim_; }
  int eliminated_rows() const { return nb_; }
  long kkt_nnz() const { return static_cast<long>(rows_.size()); }
  long factor_nnz() const;
  // Supernodes of the LDL' factor (0 for the "eigen" backend).
  int factor_supernodes() const { return use_eigen_ ? 0 : ldl_.supernodes(); }
  int regularised_pivots() const { return regularised_; }
  const std::string& backend() const { return options_.backend; }
  // The stored matrix in the original order (upper triangle, values incl.
  // the static regularisation, without eliminated rows and without their
  // diagonal contributions): for tests.
  SparseMatrix Matrix() const;
  // Refinement steps taken by the last Solve().
  double Refinements() const { return last_refinements_; }

 private:
  void MulUnshifted(const double* x, double* y) const;
  // r = b - K x (unregularised, permuted order, no bound rows); returns
  // ||r||_inf. RowResidual2 does two in one pass over the rows, each row
  // summed in MulUnshifted's order (the same bits).
  double RowResidual(const double* b, const double* x, double* r) const;
  // Also adds the eliminated rows' columns (g zb; zb1, zb2 unused without
  // eliminated rows), in the order Residual() adds them.
  void RowResidual2(const double* b1, const double* x1, const double* zb1,
                    double* r1, double* e1, const double* b2, const double* x2,
                    const double* zb2, double* r2, double* e2) const;
  // One right-hand side in permuted order with its refinement state.
  // Bound rows: bb their right-hand side, zb, rb, dzb their parts of x, r,
  // dx.
  struct Rhs {
    std::vector<double> b, x, r, dx;
    std::vector<double> bb, zb, rb, dzb;
    double err = 0.0, rhs_norm = 0.0, tol = 0.0;
    int steps = 0;
    bool active = false;
  };
  // Sets b and x (the start of the solve) and rhs_norm (factored rows).
  void Load(const double* rx, const double* rz, Rhs* r);
  void Store(const Rhs& r, double* x, double* z) const;
  // Solves and refines rhs_[0 .. count).
  void SolveRefine(int count, const double* rel_floor = nullptr);
  void SolveInPlace(double* v);
  // Bound rows: v (reduced, permuted) += g rb / (H + eps) on their columns.
  void ReduceRhs(const double* rb, double* v) const;
  // zb = (g v_j - rb) / (H + eps).
  void RecoverBounds(const double* v, const double* rb, double* zb) const;
  // Condensed cone cc: its z from v and rb, and its rows G x - H z into rb
  // (bb - (G x - H z) with bb, returning the inf-norm).
  void RecoverCone(int cc, const double* v, const double* rb, double* zb) const;
  double ConeRows(int cc, const double* x, const double* zb, const double* bb,
                  double* rb) const;
  // Residual of the full unregularised system at (x, zb) against (b, bb),
  // into (r, rb); returns its inf-norm.
  double Residual(const Rhs& q, const double* x, const double* zb, double* r,
                  double* rb) const;
  // The eliminated rows of the full unregularised system at (x, zb) against
  // bb, into rb; returns its inf-norm.
  double EliminatedRowsResidual(const double* bb, const double* x,
                                const double* zb, double* rb) const;
  // RecoverBounds(v, bb, zb) and then EliminatedRowsResidual(bb, v, zb, rb)
  // in one pass (the same operations, so the same bits).
  double RecoverBoundsResidual(const double* v, const double* bb, double* zb,
                               double* rb) const;
  // Residual() with the eliminated rows' part already in rb and elim_err.
  double ReducedResidual(const Rhs& q, const double* zb, double* r,
                         double elim_err) const;

  Options options_;
  int n_ = 0, p_ = 0, m_ = 0, dim_ = 0;
  // Permuted upper-triangular pattern (CSC).
  std::vector<int> colptr_, rows_;
  std::vector<double> values_;
  std::vector<double> shift_;       // signed static regularisation per row
  std::vector<signed char> signs_;  // expected pivot signs (permuted)
  std::vector<int> newpos_;         // original index -> permuted index
  // Strict upper triangle by rows: row i has columns tcol_[tptr_[i] ..
  // tptr_[i+1]) ascending, their values at values_[tslot_[.]].
  std::vector<int> tptr_, tcol_, tslot_;
  // Value maps into values_.
  std::vector<int> pmap_, amap_, diag_;
  std::vector<int> soc_block_start_;  // per SOC: first slot in block_slots_
  std::vector<int> block_slots_;      // dense blocks: upper triangle, col-wise
  std::vector<int> soc_expanded_;     // per SOC: index of expansion or -1
  // Expanded SOC: slots of the v column (rows 1..k-1) and u column (0..k-1)
  // and their diagonal indices.
  std::vector<int> exp_vslot_start_, exp_uslot_start_, exp_slots_;
  std::vector<int> exp_vdiag_, exp_udiag_;
  // Constraint row (0 .. p+m) -> index in the unpermuted KKT order, or -1
  // for an eliminated bound row.
  std::vector<int> kidx_;
  // Constraint row -> permuted index, or -1 (eliminated bound row).
  std::vector<int> zpos_;
  std::vector<int> zkept_src_, zkept_dst_;  // kept rows: constraint, position
  // Eliminated bound rows: orthant row, Ahat value index, permuted position
  // of x_j, slot of the (j, j) entry; value g, H (unregularised) and
  // 1 / (H + eps) as of the last FillData / FillCones / Factor.
  // Eliminated rows: nbounds_ bound rows first, then the rows of the
  // condensed SOCs (nb_ in all); bnd_k_, bnd_px_, bnd_slot_ are -1 for a
  // condensed SOC row without a nonzero (the t-row).
  int nb_ = 0, nbounds_ = 0, nkept_ = 0;
  std::vector<int> bnd_row_, bnd_k_, bnd_px_, bnd_slot_;
  // Condensed SOCs: first eliminated row (cs_first_[cc] .. cs_first_[cc +
  // 1]), slots of their (column, column) pairs in Factor()'s order, and w
  // (indexed from nbounds_) and eta^2, eta^-2 of the last FillCones().
  std::vector<int> soc_condensed_;  // per SOC: condensed index or -1
  std::vector<int> cs_first_, cs_pair_start_, cs_pair_slots_;
  // Per pair: its eliminated rows a <= b and g_a g_b (FillData).
  std::vector<int> cs_pair_a_, cs_pair_b_;
  std::vector<double> cs_pair_gg_;
  int condensed_cones() const { return static_cast<int>(cs_first_.size()) - 1; }
  std::vector<double> cs_w_, cs_e2_, cs_ie2_;  // w, eta^2, eta^-2
  // Permuted row i of x: eliminated rows eidx_[eptr_[i] .. eptr_[i+1]) have
  // their nonzero in its column.
  std::vector<int> eptr_, eidx_;
  std::vector<double> bnd_g_, bnd_h_, bnd_inv_;
  std::vector<double> fvalues_;  // values_ plus the bound contributions
  bool fvalues_stale_ = true;    // a data refill since the last Factor()
  // A cone entry, written to the factored copy too when there is one.
  void Put(int slot, double v) {
    values_[slot] = v;
    if (!fvalues_.empty()) fvalues_[slot] = v;
  }

  SparseLdl ldl_;
  std::unique_ptr<Eigen::SimplicialLDLT<SparseMatrix, Eigen::Upper,
                                        Eigen::NaturalOrdering<int>>>
      eigen_;
  SparseMatrix eigen_matrix_;
  bool use_eigen_ = false;
  bool eigen_factorized_ = false;
  int regularised_ = 0;
  bool relative_pivoting_ = false;
  double last_refinements_ = 0;
  double last_rhs_norm_ = 0;
  double acceptable_ = 0;
  // Work vectors (permuted order).
  Rhs rhs_[2];
  Eigen::VectorXd eigen_work_;
};

}  // namespace vertiplan::conic
