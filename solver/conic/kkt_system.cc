#include "solver/conic/kkt_system.h"

#include <Eigen/OrderingMethods>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <utility>

namespace vertiplan::conic {

namespace {

double InfNorm(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

}  // namespace

std::string KktSystem::Setup(const SparseMatrix& P, const SparseMatrix& Ahat,
                             int p, const ConeSet& cones,
                             const Options& options) {
  options_ = options;
  if (options_.backend == "auto") options_.backend = "ldl";
  if (options_.backend != "ldl" && options_.backend != "eigen") {
    return "unknown KKT backend \"" + options_.backend + "\"";
  }
  use_eigen_ = options_.backend == "eigen";
  n_ = static_cast<int>(Ahat.cols());
  p_ = p;
  m_ = cones.rows();
  const int nc = p_ + m_;
  if (Ahat.rows() != nc) return "KKT: Ahat rows do not match the cones";

  const int nsoc = cones.num_soc();
  soc_expanded_.assign(nsoc, -1);
  int nexp = 0;
  for (int c = 0; c < nsoc; ++c) {
    if (cones.soc_dim(c) >= options_.expansion_min_dim) {
      soc_expanded_[c] = nexp++;
    }
  }
  dim_ = n_ + nc + 2 * nexp;

  // Entries of the upper triangle in the original order; slot = index.
  std::vector<std::pair<int, int>> entries;
  entries.reserve(static_cast<size_t>(dim_ + P.nonZeros() + Ahat.nonZeros()));
  auto add = [&entries](int i, int j) {
    entries.emplace_back(std::min(i, j), std::max(i, j));
    return static_cast<int>(entries.size()) - 1;
  };
  diag_.assign(dim_, -1);
  for (int j = 0; j < dim_; ++j) diag_[j] = add(j, j);
  pmap_.assign(P.nonZeros(), -1);
  if (P.nonZeros() > 0) {
    for (int j = 0; j < P.outerSize(); ++j) {
      for (int k = P.outerIndexPtr()[j]; k < P.outerIndexPtr()[j + 1]; ++k) {
        const int i = P.innerIndexPtr()[k];
        if (i == j) {
          pmap_[k] = diag_[j];
        } else if (i < j) {
          pmap_[k] = add(i, j);
        }
      }
    }
  }
  amap_.assign(Ahat.nonZeros(), -1);
  for (int j = 0; j < Ahat.outerSize(); ++j) {
    for (int k = Ahat.outerIndexPtr()[j]; k < Ahat.outerIndexPtr()[j + 1];
         ++k) {
      amap_[k] = add(j, n_ + Ahat.innerIndexPtr()[k]);
    }
  }
  soc_block_start_.assign(nsoc + 1, 0);
  block_slots_.clear();
  exp_vslot_start_.assign(nexp, 0);
  exp_uslot_start_.assign(nexp, 0);
  exp_vdiag_.assign(nexp, 0);
  exp_udiag_.assign(nexp, 0);
  exp_slots_.clear();
  for (int c = 0; c < nsoc; ++c) {
    soc_block_start_[c] = static_cast<int>(block_slots_.size());
    const int k = cones.soc_dim(c);
    const int base = n_ + p_ + cones.soc_offset(c);
    const int e = soc_expanded_[c];
    if (e < 0) {
      for (int col = 1; col < k; ++col) {
        for (int r = 0; r < col; ++r) {
          block_slots_.push_back(add(base + r, base + col));
        }
      }
    } else {
      const int dv = n_ + nc + 2 * e;
      const int du = dv + 1;
      exp_vslot_start_[e] = static_cast<int>(exp_slots_.size());
      for (int r = 1; r < k; ++r) exp_slots_.push_back(add(base + r, dv));
      exp_uslot_start_[e] = static_cast<int>(exp_slots_.size());
      for (int r = 0; r < k; ++r) exp_slots_.push_back(add(base + r, du));
      exp_vdiag_[e] = diag_[dv];
      exp_udiag_[e] = diag_[du];
    }
  }
  soc_block_start_[nsoc] = static_cast<int>(block_slots_.size());

  // Signs and static shifts in the original order.
  std::vector<signed char> sign0(dim_, -1);
  for (int j = 0; j < n_; ++j) sign0[j] = 1;
  for (int e = 0; e < nexp; ++e) sign0[n_ + nc + 2 * e + 1] = 1;

  // Fill-reducing ordering on the symmetric pattern.
  SparseMatrix pattern(dim_, dim_);
  {
    std::vector<Eigen::Triplet<double, int>> trip;
    trip.reserve(entries.size());
    for (const auto& [i, j] : entries) trip.emplace_back(i, j, 1.0);
    pattern.setFromTriplets(trip.begin(), trip.end());
  }
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> perm;
  Eigen::AMDOrdering<int> amd;
  amd(pattern, perm);
  newpos_.assign(dim_, 0);
  for (int k = 0; k < dim_; ++k) newpos_[perm.indices()[k]] = k;

  // Permuted upper pattern with sorted rows; slot -> position.
  const int nnz = static_cast<int>(entries.size());
  std::vector<int> pr(nnz), pc(nnz);
  colptr_.assign(dim_ + 1, 0);
  for (int s = 0; s < nnz; ++s) {
    const int a = newpos_[entries[s].first];
    const int b = newpos_[entries[s].second];
    pr[s] = std::min(a, b);
    pc[s] = std::max(a, b);
    colptr_[pc[s] + 1]++;
  }
  for (int j = 0; j < dim_; ++j) colptr_[j + 1] += colptr_[j];
  std::vector<int> order(nnz);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return pc[a] != pc[b] ? pc[a] < pc[b] : pr[a] < pr[b];
  });
  rows_.assign(nnz, 0);
  std::vector<int> slotpos(nnz);
  for (int t = 0; t < nnz; ++t) {
    rows_[t] = pr[order[t]];
    slotpos[order[t]] = t;
  }
  for (int t = 1; t < nnz; ++t) {
    if (pc[order[t]] == pc[order[t - 1]] && rows_[t] == rows_[t - 1]) {
      return "KKT: duplicate entry in the pattern";
    }
  }
  auto remap = [&slotpos](std::vector<int>& v) {
    for (int& s : v) {
      if (s >= 0) s = slotpos[s];
    }
  };
  remap(diag_);
  remap(pmap_);
  remap(amap_);
  remap(block_slots_);
  remap(exp_slots_);
  remap(exp_vdiag_);
  remap(exp_udiag_);
  values_.assign(nnz, 0.0);
  signs_.assign(dim_, 1);
  shift_.assign(dim_, 0.0);
  for (int i = 0; i < dim_; ++i) {
    signs_[newpos_[i]] = sign0[i];
    shift_[newpos_[i]] = sign0[i] * options_.static_reg;
  }
  b_.assign(dim_, 0.0);
  x_.assign(dim_, 0.0);
  r_.assign(dim_, 0.0);
  dx_.assign(dim_, 0.0);

  if (use_eigen_) {
    eigen_matrix_ = SparseMatrix(dim_, dim_);
    eigen_matrix_.resizeNonZeros(nnz);
    std::copy(colptr_.begin(), colptr_.end(), eigen_matrix_.outerIndexPtr());
    std::copy(rows_.begin(), rows_.end(), eigen_matrix_.innerIndexPtr());
    std::fill(eigen_matrix_.valuePtr(), eigen_matrix_.valuePtr() + nnz, 1.0);
    eigen_ =
        std::make_unique<Eigen::SimplicialLDLT<SparseMatrix, Eigen::Upper,
                                               Eigen::NaturalOrdering<int>>>();
    eigen_->analyzePattern(eigen_matrix_);
    eigen_work_.resize(dim_);
  } else if (!ldl_.Analyze(dim_, colptr_.data(), rows_.data())) {
    return "KKT: symbolic analysis failed";
  }
  FillData(P, Ahat);
  ConeSet identity = cones;
  identity.SetIdentityScaling();
  FillCones(identity);
  return "";
}

void KktSystem::FillData(const SparseMatrix& P, const SparseMatrix& Ahat) {
  const double eps = options_.static_reg;
  for (int s : pmap_) {
    if (s >= 0) values_[s] = 0.0;
  }
  for (int j = 0; j < n_; ++j) values_[diag_[j]] = eps;
  for (int k = 0; k < static_cast<int>(pmap_.size()); ++k) {
    const int s = pmap_[k];
    if (s >= 0) values_[s] += P.valuePtr()[k];
  }
  for (int k = 0; k < static_cast<int>(amap_.size()); ++k) {
    values_[amap_[k]] = Ahat.valuePtr()[k];
  }
  for (int r = 0; r < p_; ++r) values_[diag_[n_ + r]] = -eps;
}

bool KktSystem::FillCones(const ConeSet& cones) {
  const double eps = options_.static_reg;
  const int base = n_ + p_;
  for (int i = 0; i < cones.nonnegative(); ++i) {
    values_[diag_[base + i]] = -(cones.OrthantH(i) + eps);
  }
  bool ok = true;
  for (int c = 0; c < cones.num_soc(); ++c) {
    const int k = cones.soc_dim(c);
    const int off = base + cones.soc_offset(c);
    const int e = soc_expanded_[c];
    if (e < 0) {
      int t = soc_block_start_[c];
      for (int col = 1; col < k; ++col) {
        for (int r = 0; r < col; ++r) {
          values_[block_slots_[t++]] = -cones.SocH(c, r, col);
        }
      }
      for (int r = 0; r < k; ++r) {
        values_[diag_[off + r]] = -(cones.SocH(c, r, r) + eps);
      }
    } else {
      double d, u0, u1, v1;
      if (!cones.SocExpansion(c, &d, &u0, &u1, &v1)) {
        ok = false;
        d = 1.0;
        u0 = u1 = v1 = 0.0;
      }
      const double eta = cones.SocEta(c);
      const double e2 = eta * eta;
      const double* w = cones.SocW(c);
      values_[diag_[off]] = -(e2 * d + eps);
      for (int r = 1; r < k; ++r) values_[diag_[off + r]] = -(e2 + eps);
      const int vs = exp_vslot_start_[e];
      for (int r = 1; r < k; ++r) {
        values_[exp_slots_[vs + r - 1]] = -e2 * v1 * w[r];
      }
      const int us = exp_uslot_start_[e];
      values_[exp_slots_[us]] = -e2 * u0;
      for (int r = 1; r < k; ++r) values_[exp_slots_[us + r]] = -e2 * u1 * w[r];
      values_[exp_vdiag_[e]] = -(e2 + eps);
      values_[exp_udiag_[e]] = e2 + eps;
    }
  }
  return ok;
}

bool KktSystem::Factor() {
  if (use_eigen_) {
    std::copy(values_.begin(), values_.end(), eigen_matrix_.valuePtr());
    eigen_->factorize(eigen_matrix_);
    regularised_ = 0;
    return eigen_->info() == Eigen::Success;
  }
  regularised_ = ldl_.Factor(values_.data(), signs_.data(),
                             options_.dynamic_eps, options_.dynamic_delta);
  return regularised_ >= 0;
}

long KktSystem::factor_nnz() const {
  if (use_eigen_) {
    return eigen_ ? static_cast<long>(
                        eigen_->matrixL().nestedExpression().nonZeros()) -
                        dim_
                  : 0;
  }
  return ldl_.factor_nnz();
}

void KktSystem::MulUnshifted(const double* x, double* y) const {
  for (int j = 0; j < dim_; ++j) y[j] = -shift_[j] * x[j];
  for (int j = 0; j < dim_; ++j) {
    const double xj = x[j];
    double acc = 0.0;
    for (int k = colptr_[j]; k < colptr_[j + 1]; ++k) {
      const int i = rows_[k];
      const double v = values_[k];
      if (i == j) {
        acc += v * xj;
      } else {
        y[i] += v * xj;
        acc += v * x[i];
      }
    }
    y[j] += acc;
  }
}

double KktSystem::Solve(const double* rx, const double* rz, double* x,
                        double* z) {
  const int nc = p_ + m_;
  for (int i = 0; i < n_; ++i) b_[newpos_[i]] = rx[i];
  for (int i = 0; i < nc; ++i) b_[newpos_[n_ + i]] = rz[i];
  for (int i = n_ + nc; i < dim_; ++i) b_[newpos_[i]] = 0.0;
  auto solve_in_place = [this](std::vector<double>& v) {
    if (use_eigen_) {
      eigen_work_ = Eigen::Map<const Eigen::VectorXd>(v.data(), dim_);
      eigen_work_ = eigen_->solve(eigen_work_);
      std::copy(eigen_work_.data(), eigen_work_.data() + dim_, v.begin());
    } else {
      ldl_.Solve(v.data());
    }
  };
  x_ = b_;
  solve_in_place(x_);
  const double tol =
      options_.refinement_abs_tol + options_.refinement_rel_tol * InfNorm(b_);
  MulUnshifted(x_.data(), r_.data());
  for (int i = 0; i < dim_; ++i) r_[i] = b_[i] - r_[i];
  double err = InfNorm(r_);
  int steps = 0;
  for (; steps < options_.refinement_steps && err > tol; ++steps) {
    dx_ = r_;
    solve_in_place(dx_);
    for (int i = 0; i < dim_; ++i) dx_[i] += x_[i];
    // r_ is free once dx_ holds the candidate; reuse it for its residual.
    MulUnshifted(dx_.data(), r_.data());
    for (int i = 0; i < dim_; ++i) r_[i] = b_[i] - r_[i];
    const double err_new = InfNorm(r_);
    if (!(err_new < err)) {
      // Not better: keep x_, restore its residual norm only.
      break;
    }
    std::swap(x_, dx_);
    const double ratio = err / err_new;
    err = err_new;
    if (ratio < 5.0) break;
  }
  last_refinements_ = steps;
  for (int i = 0; i < n_; ++i) x[i] = x_[newpos_[i]];
  for (int i = 0; i < nc; ++i) z[i] = x_[newpos_[n_ + i]];
  return err;
}

SparseMatrix KktSystem::Matrix() const {
  std::vector<int> order(dim_);
  for (int i = 0; i < dim_; ++i) order[newpos_[i]] = i;
  std::vector<Eigen::Triplet<double, int>> trip;
  for (int j = 0; j < dim_; ++j) {
    for (int k = colptr_[j]; k < colptr_[j + 1]; ++k) {
      const int a = order[rows_[k]], b = order[j];
      trip.emplace_back(std::min(a, b), std::max(a, b), values_[k]);
    }
  }
  SparseMatrix m(dim_, dim_);
  m.setFromTriplets(trip.begin(), trip.end());
  return m;
}

}  // namespace vertiplan::conic
