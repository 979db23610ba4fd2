#include "solver/conic/kkt_system.h"

#include <Eigen/OrderingMethods>
#include <algorithm>
#include <cmath>
#include <utility>

namespace vertiplan::conic {

namespace {

// Four independent maxima: one running maximum is a chain of dependent
// max instructions, and these norms run over the whole KKT dimension several
// times per solve (measured: 12% of the solve time in the refinement loop).
double InfNorm(const double* v, int n) {
  double m0 = 0.0, m1 = 0.0, m2 = 0.0, m3 = 0.0;
  int i = 0;
  for (; i + 4 <= n; i += 4) {
    m0 = std::max(m0, std::abs(v[i]));
    m1 = std::max(m1, std::abs(v[i + 1]));
    m2 = std::max(m2, std::abs(v[i + 2]));
    m3 = std::max(m3, std::abs(v[i + 3]));
  }
  for (; i < n; ++i) m0 = std::max(m0, std::abs(v[i]));
  return std::max(std::max(m0, m1), std::max(m2, m3));
}

// r := b - r; returns the inf-norm of the result.
double SubtractNorm(const double* b, double* r, int n) {
  double m0 = 0.0, m1 = 0.0, m2 = 0.0, m3 = 0.0;
  int i = 0;
  for (; i + 4 <= n; i += 4) {
    r[i] = b[i] - r[i];
    r[i + 1] = b[i + 1] - r[i + 1];
    r[i + 2] = b[i + 2] - r[i + 2];
    r[i + 3] = b[i + 3] - r[i + 3];
    m0 = std::max(m0, std::abs(r[i]));
    m1 = std::max(m1, std::abs(r[i + 1]));
    m2 = std::max(m2, std::abs(r[i + 2]));
    m3 = std::max(m3, std::abs(r[i + 3]));
  }
  for (; i < n; ++i) {
    r[i] = b[i] - r[i];
    m0 = std::max(m0, std::abs(r[i]));
  }
  return std::max(std::max(m0, m1), std::max(m2, m3));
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

  // Bound rows: orthant rows with exactly one structural nonzero.
  const int l = cones.nonnegative();
  std::vector<int> row_count(nc, 0), row_k(nc, -1), row_col(nc, -1);
  for (int j = 0; j < Ahat.outerSize(); ++j) {
    for (int k = Ahat.outerIndexPtr()[j]; k < Ahat.outerIndexPtr()[j + 1];
         ++k) {
      const int r = Ahat.innerIndexPtr()[k];
      row_count[r]++;
      row_k[r] = k;
      row_col[r] = j;
    }
  }
  const int nsoc = cones.num_soc();
  // Condensable SOCs: an empty t-row and at most one nonzero in each other
  // row, in distinct columns.
  soc_condensed_.assign(nsoc, -1);
  std::vector<char> row_condensed(nc, 0);
  int ncs = 0;
  if (options_.condense_socs) {
    std::vector<int> seen;
    for (int c = 0; c < nsoc; ++c) {
      const int r0 = p_ + cones.soc_offset(c);
      const int k = cones.soc_dim(c);
      bool ok = row_count[r0] == 0;
      seen.clear();
      for (int i = 1; i < k && ok; ++i) {
        if (row_count[r0 + i] > 1) ok = false;
        if (row_count[r0 + i] == 1) seen.push_back(row_col[r0 + i]);
      }
      std::sort(seen.begin(), seen.end());
      if (ok && std::adjacent_find(seen.begin(), seen.end()) != seen.end()) {
        ok = false;
      }
      if (!ok) continue;
      soc_condensed_[c] = ncs++;
      for (int i = 0; i < k; ++i) row_condensed[r0 + i] = 1;
    }
  }
  // Eliminated rows: the bound rows first, then the condensed SOCs' rows.
  bnd_row_.clear();
  bnd_k_.clear();
  std::vector<int> bnd_col;
  kidx_.assign(nc, -1);
  int kept = 0;
  for (int r = 0; r < nc; ++r) {
    const bool orthant = r >= p_ && r < p_ + l;
    if (options_.eliminate_bounds && orthant && row_count[r] == 1) {
      bnd_row_.push_back(r - p_);
      bnd_k_.push_back(row_k[r]);
      bnd_col.push_back(row_col[r]);
    } else if (!row_condensed[r]) {
      kidx_[r] = n_ + kept++;
    }
  }
  nbounds_ = static_cast<int>(bnd_row_.size());
  cs_first_.assign(ncs + 1, nbounds_);
  for (int c = 0; c < nsoc; ++c) {
    const int cc = soc_condensed_[c];
    if (cc < 0) continue;
    const int r0 = p_ + cones.soc_offset(c);
    cs_first_[cc] = static_cast<int>(bnd_row_.size());
    for (int i = 0; i < cones.soc_dim(c); ++i) {
      bnd_row_.push_back(r0 + i - p_);
      bnd_k_.push_back(row_count[r0 + i] == 1 ? row_k[r0 + i] : -1);
      bnd_col.push_back(row_count[r0 + i] == 1 ? row_col[r0 + i] : -1);
    }
  }
  nb_ = static_cast<int>(bnd_row_.size());
  cs_first_[ncs] = nb_;

  soc_expanded_.assign(nsoc, -1);
  int nexp = 0;
  for (int c = 0; c < nsoc; ++c) {
    if (soc_condensed_[c] < 0 &&
        cones.soc_dim(c) >= options_.expansion_min_dim) {
      soc_expanded_[c] = nexp++;
    }
  }
  const int nkept = n_ + kept;  // x and the kept constraint rows
  nkept_ = nkept;
  dim_ = nkept + 2 * nexp;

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
      const int ki = kidx_[Ahat.innerIndexPtr()[k]];
      if (ki >= 0) amap_[k] = add(j, ki);
    }
  }
  // Condensed SOCs: the (column, column) entries of G_c' H_c^-1 G_c, found
  // among the entries so far or added.
  cs_pair_start_.assign(ncs + 1, 0);
  cs_pair_slots_.clear();
  cs_pair_a_.clear();
  cs_pair_b_.clear();
  if (ncs > 0) {
    // The pairs are (x, x) entries: look them up per column among the
    // entries of the x block (P's and the diagonal), a few per column.
    std::vector<std::vector<std::pair<int, int>>> xcol(n_);  // (row, slot)
    for (int t = 0; t < static_cast<int>(entries.size()); ++t) {
      const auto [i, j] = entries[t];
      if (j < n_) xcol[j].emplace_back(i, t);
    }
    for (int cc = 0; cc < ncs; ++cc) {
      cs_pair_start_[cc] = static_cast<int>(cs_pair_slots_.size());
      for (int a = cs_first_[cc]; a < cs_first_[cc + 1]; ++a) {
        if (bnd_col[a] < 0) continue;
        for (int b = a; b < cs_first_[cc + 1]; ++b) {
          if (bnd_col[b] < 0) continue;
          const int i = std::min(bnd_col[a], bnd_col[b]);
          const int j = std::max(bnd_col[a], bnd_col[b]);
          int slot = -1;
          for (const auto& [row, t] : xcol[j]) {
            if (row == i) slot = t;
          }
          if (slot < 0) {
            slot = add(i, j);
            xcol[j].emplace_back(i, slot);
          }
          cs_pair_slots_.push_back(slot);
          cs_pair_a_.push_back(a);
          cs_pair_b_.push_back(b);
        }
      }
    }
    cs_pair_start_[ncs] = static_cast<int>(cs_pair_slots_.size());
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
    if (soc_condensed_[c] >= 0) continue;
    const int k = cones.soc_dim(c);
    // SOC rows are never eliminated and follow the orthant: contiguous.
    const int base = kidx_[p_ + cones.soc_offset(c)];
    const int e = soc_expanded_[c];
    if (e < 0) {
      for (int col = 1; col < k; ++col) {
        for (int r = 0; r < col; ++r) {
          block_slots_.push_back(add(base + r, base + col));
        }
      }
    } else {
      const int dv = nkept + 2 * e;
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
  for (int e = 0; e < nexp; ++e) sign0[nkept + 2 * e + 1] = 1;

  // Fill-reducing ordering on the pattern of the FULL matrix, in the index
  // order used without elimination, then restricted to the kept rows: the
  // ordering (and so the factor and its roundoff) is the one the full matrix
  // gets, minus the bound rows, which minimum degree takes first anyway.
  // (Condensed SOC rows are not part of it: their pairs are entries.)
  const int full_dim = dim_ + nbounds_;
  std::vector<int> full_row(nc, -1);
  {
    int t = n_;
    for (int r = 0; r < nc; ++r) {
      if (!row_condensed[r]) full_row[r] = t++;
    }
  }
  std::vector<int> full_index(dim_);
  for (int j = 0; j < n_; ++j) full_index[j] = j;
  for (int r = 0; r < nc; ++r) {
    if (kidx_[r] >= 0) full_index[kidx_[r]] = full_row[r];
  }
  for (int i = nkept; i < dim_; ++i) full_index[i] = i + nbounds_;
  SparseMatrix pattern(full_dim, full_dim);
  {
    std::vector<Eigen::Triplet<double, int>> trip;
    trip.reserve(entries.size() + 2 * nbounds_);
    for (const auto& [i, j] : entries) {
      trip.emplace_back(full_index[i], full_index[j], 1.0);
    }
    for (int b = 0; b < nbounds_; ++b) {
      const int r = full_row[p_ + bnd_row_[b]];
      trip.emplace_back(bnd_col[b], r, 1.0);
      trip.emplace_back(r, r, 1.0);
    }
    pattern.setFromTriplets(trip.begin(), trip.end());
  }
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> perm;
  Eigen::AMDOrdering<int> amd;
  amd(pattern, perm);
  std::vector<int> full_pos(full_dim, 0);
  for (int k = 0; k < full_dim; ++k) full_pos[perm.indices()[k]] = k;
  // The kept rows in the order of their full positions (distinct, so a
  // bucket pass instead of a sort).
  {
    std::vector<int> at(full_dim, -1);
    for (int a = 0; a < dim_; ++a) at[full_pos[full_index[a]]] = a;
    newpos_.assign(dim_, 0);
    int k = 0;
    for (int f = 0; f < full_dim; ++f) {
      if (at[f] >= 0) newpos_[at[f]] = k++;
    }
  }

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
  // Entries by (column, row): a counting pass by row, then a stable one by
  // column.
  std::vector<int> order(nnz);
  {
    std::vector<int> by_row(nnz), rowptr(dim_ + 1, 0);
    for (int t = 0; t < nnz; ++t) rowptr[pr[t] + 1]++;
    for (int i = 0; i < dim_; ++i) rowptr[i + 1] += rowptr[i];
    for (int t = 0; t < nnz; ++t) by_row[rowptr[pr[t]]++] = t;
    std::vector<int> next(colptr_.begin(), colptr_.end() - 1);
    for (int t : by_row) order[next[pc[t]]++] = t;
  }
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
  remap(cs_pair_slots_);
  values_.assign(nnz, 0.0);
  fvalues_.assign(nb_ > 0 ? nnz : 0, 0.0);
  bnd_px_.assign(nb_, 0);
  bnd_slot_.assign(nb_, 0);
  for (int b = 0; b < nb_; ++b) {
    bnd_px_[b] = bnd_col[b] >= 0 ? newpos_[bnd_col[b]] : -1;
    bnd_slot_[b] = bnd_col[b] >= 0 ? diag_[bnd_col[b]] : -1;
  }
  cs_w_.assign(nb_ - nbounds_, 0.0);
  cs_e2_.assign(ncs, 1.0);
  cs_ie2_.assign(ncs, 1.0);
  // Row-wise lists of the eliminated rows' columns (for RowResidual2), in
  // the order Residual() adds them.
  eptr_.assign(dim_ + 1, 0);
  for (int b = 0; b < nb_; ++b) {
    if (bnd_px_[b] >= 0) ++eptr_[bnd_px_[b] + 1];
  }
  for (int i = 0; i < dim_; ++i) eptr_[i + 1] += eptr_[i];
  eidx_.assign(eptr_[dim_], 0);
  {
    std::vector<int> next(eptr_.begin(), eptr_.end() - 1);
    for (int b = 0; b < nb_; ++b) {
      if (bnd_px_[b] >= 0) eidx_[next[bnd_px_[b]]++] = b;
    }
  }
  bnd_g_.assign(nb_, 0.0);
  cs_pair_gg_.assign(cs_pair_slots_.size(), 0.0);
  bnd_h_.assign(nb_, 1.0);
  bnd_inv_.assign(nb_, 1.0);
  signs_.assign(dim_, 1);
  shift_.assign(dim_, 0.0);
  for (int i = 0; i < dim_; ++i) {
    signs_[newpos_[i]] = sign0[i];
    shift_[newpos_[i]] = sign0[i] * options_.static_reg;
  }
  for (Rhs& r : rhs_) {
    r.b.assign(dim_, 0.0);
    r.x.assign(dim_, 0.0);
    r.r.assign(dim_, 0.0);
    r.dx.assign(dim_, 0.0);
    r.bb.assign(nb_, 0.0);
    r.zb.assign(nb_, 0.0);
    r.rb.assign(nb_, 0.0);
    r.dzb.assign(nb_, 0.0);
  }

  zpos_.assign(p_ + m_, -1);
  for (int i = 0; i < p_ + m_; ++i) {
    if (kidx_[i] >= 0) zpos_[i] = newpos_[kidx_[i]];
  }
  zkept_src_.clear();
  zkept_dst_.clear();
  for (int i = 0; i < p_ + m_; ++i) {
    if (zpos_[i] >= 0) {
      zkept_src_.push_back(i);
      zkept_dst_.push_back(zpos_[i]);
    }
  }

  // Row-wise view of the strict upper triangle for the residual.
  tptr_.assign(dim_ + 1, 0);
  for (int j = 0; j < dim_; ++j) {
    for (int k = colptr_[j]; k < colptr_[j + 1] - 1; ++k) ++tptr_[rows_[k] + 1];
  }
  for (int i = 0; i < dim_; ++i) tptr_[i + 1] += tptr_[i];
  tcol_.assign(tptr_[dim_], 0);
  tslot_.assign(tptr_[dim_], 0);
  {
    std::vector<int> next(tptr_.begin(), tptr_.end() - 1);
    for (int j = 0; j < dim_; ++j) {
      for (int k = colptr_[j]; k < colptr_[j + 1] - 1; ++k) {
        const int t = next[rows_[k]]++;
        tcol_[t] = j;
        tslot_[t] = k;
      }
    }
  }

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

void KktSystem::SetNumericOptions(double dynamic_eps, double dynamic_delta,
                                  int refinement_steps,
                                  double refinement_abs_tol,
                                  double refinement_rel_tol) {
  options_.dynamic_eps = dynamic_eps;
  options_.dynamic_delta = dynamic_delta;
  options_.refinement_steps = refinement_steps;
  options_.refinement_abs_tol = refinement_abs_tol;
  options_.refinement_rel_tol = refinement_rel_tol;
}

void KktSystem::SetStaticRegularization(double eps) {
  options_.static_reg = eps;
  for (int i = 0; i < dim_; ++i) shift_[i] = signs_[i] * eps;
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
    if (amap_[k] >= 0) values_[amap_[k]] = Ahat.valuePtr()[k];
  }
  for (int b = 0; b < nb_; ++b) {
    bnd_g_[b] = bnd_k_[b] >= 0 ? Ahat.valuePtr()[bnd_k_[b]] : 0.0;
  }
  for (int r = 0; r < p_; ++r) values_[diag_[kidx_[r]]] = -eps;
  fvalues_stale_ = true;
  // Per condensed pair (a, b): g_a g_b, the same product Factor() formed.
  for (size_t t = 0; t < cs_pair_a_.size(); ++t) {
    cs_pair_gg_[t] = bnd_g_[cs_pair_a_[t]] * bnd_g_[cs_pair_b_[t]];
  }
}

bool KktSystem::FillCones(const ConeSet& cones) {
  const double eps = options_.static_reg;
  for (int i = 0; i < cones.nonnegative(); ++i) {
    const int ki = kidx_[p_ + i];
    if (ki >= 0) Put(diag_[ki], -(cones.OrthantH(i) + eps));
  }
  for (int b = 0; b < nbounds_; ++b) bnd_h_[b] = cones.OrthantH(bnd_row_[b]);
  bool ok = true;
  for (int c = 0; c < cones.num_soc(); ++c) {
    const int k = cones.soc_dim(c);
    const int cc = soc_condensed_[c];
    if (cc >= 0) {
      const double* w = cones.SocW(c);
      std::copy(w, w + k, cs_w_.data() + cs_first_[cc] - nbounds_);
      const double eta = cones.SocEta(c);
      cs_e2_[cc] = eta * eta;
      cs_ie2_[cc] = 1.0 / (eta * eta);
      continue;
    }
    const int off = kidx_[p_ + cones.soc_offset(c)];
    const int e = soc_expanded_[c];
    if (e < 0) {
      int t = soc_block_start_[c];
      for (int col = 1; col < k; ++col) {
        for (int r = 0; r < col; ++r) {
          Put(block_slots_[t++], -cones.SocH(c, r, col));
        }
      }
      for (int r = 0; r < k; ++r) {
        Put(diag_[off + r], -(cones.SocH(c, r, r) + eps));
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
      Put(diag_[off], -(e2 * d + eps));
      for (int r = 1; r < k; ++r) Put(diag_[off + r], -(e2 + eps));
      const int vs = exp_vslot_start_[e];
      for (int r = 1; r < k; ++r) {
        Put(exp_slots_[vs + r - 1], -e2 * v1 * w[r]);
      }
      const int us = exp_uslot_start_[e];
      Put(exp_slots_[us], -e2 * u0);
      for (int r = 1; r < k; ++r) Put(exp_slots_[us + r], -e2 * u1 * w[r]);
      Put(exp_vdiag_[e], -(e2 + eps));
      Put(exp_udiag_[e], e2 + eps);
    }
  }
  return ok;
}

bool KktSystem::Factor() {
  const double* fv = values_.data();
  if (nb_ > 0) {
    // The Schur complement of the regularised bound rows.
    const double eps = options_.static_reg;
    // FillCones() writes its slots to both arrays: only a data refill needs
    // the whole copy, otherwise the Schur targets are reset from values_.
    if (fvalues_stale_) {
      std::copy(values_.begin(), values_.end(), fvalues_.begin());
      fvalues_stale_ = false;
    } else {
      for (int b = 0; b < nbounds_; ++b) {
        fvalues_[bnd_slot_[b]] = values_[bnd_slot_[b]];
      }
      for (int slot : cs_pair_slots_) fvalues_[slot] = values_[slot];
    }
    for (int b = 0; b < nbounds_; ++b) {
      bnd_inv_[b] = 1.0 / (bnd_h_[b] + eps);
      fvalues_[bnd_slot_[b]] += bnd_g_[b] * bnd_g_[b] * bnd_inv_[b];
    }
    // Condensed SOCs: G' H^-1 G with H^-1 = eta^-2 (2 Jw (Jw)' - J), whose
    // u-block eta^-2 (I + 2 w_u w_u') is a sum of positive terms (the t-row
    // is empty, so the cancelling t entries never enter).
    // The pairs (a, b), a <= b, with a column, listed at setup.
    const int ncs = condensed_cones();
    const double* w = cs_w_.data();
    for (int cc = 0; cc < ncs; ++cc) {
      const double ie2 = cs_ie2_[cc];
      for (int t = cs_pair_start_[cc]; t < cs_pair_start_[cc + 1]; ++t) {
        const int a = cs_pair_a_[t], b = cs_pair_b_[t];
        const double hinv = ie2 * ((a == b ? 1.0 : 0.0) +
                                   2.0 * w[a - nbounds_] * w[b - nbounds_]);
        fvalues_[cs_pair_slots_[t]] += cs_pair_gg_[t] * hinv;
      }
    }
    fv = fvalues_.data();
  }
  if (use_eigen_) {
    std::copy(fv, fv + values_.size(), eigen_matrix_.valuePtr());
    eigen_->factorize(eigen_matrix_);
    regularised_ = 0;
    eigen_factorized_ = eigen_->info() == Eigen::Success;
    return eigen_factorized_;
  }
  regularised_ = ldl_.Factor(fv, signs_.data(), options_.dynamic_eps,
                             options_.dynamic_delta, relative_pivoting_);
  if (regularised_ < 0 && !relative_pivoting_) {
    relative_pivoting_ = true;
    regularised_ = ldl_.Factor(fv, signs_.data(), options_.dynamic_eps,
                               options_.dynamic_delta, true);
  }
  return regularised_ >= 0;
}

long KktSystem::factor_nnz() const {
  if (use_eigen_) {
    return eigen_factorized_
               ? static_cast<long>(
                     eigen_->matrixL().nestedExpression().nonZeros()) -
                     dim_
               : 0;
  }
  return ldl_.factor_nnz();
}

void KktSystem::MulUnshifted(const double* x, double* y) const {
  // Column j adds to rows above j only, so y[j] can start here.
  for (int j = 0; j < dim_; ++j) {
    const double xj = x[j];
    y[j] = -shift_[j] * xj;
    const int last = colptr_[j + 1] - 1;  // the diagonal (rows sorted)
    double acc = values_[last] * xj;
    for (int k = colptr_[j]; k < last; ++k) {
      const int i = rows_[k];
      const double v = values_[k];
      y[i] += v * xj;
      acc += v * x[i];
    }
    y[j] += acc;
  }
}

double KktSystem::RowResidual(const double* b, const double* x,
                              double* r) const {
  // For one vector the column pass plus a subtraction measured faster than
  // the row-wise pass (whose indexed upper-triangle reads the pair shares).
  MulUnshifted(x, r);
  return SubtractNorm(b, r, dim_);
}

void KktSystem::RowResidual2(const double* b1, const double* x1,
                             const double* zb1, double* r1, double* e1,
                             const double* b2, const double* x2,
                             const double* zb2, double* r2, double* e2) const {
  // Row i of K x summed in the order MulUnshifted uses (shift, then column
  // i, then the later columns), so the result is the same to the bit.
  const int* cp = colptr_.data();
  const int* ri = rows_.data();
  const int* tp = tptr_.data();
  const int* tc = tcol_.data();
  const int* ts = tslot_.data();
  const double* v = values_.data();
  const int* ep = eptr_.data();
  const int* ei = eidx_.data();
  double m1 = 0.0, m2 = 0.0;
  for (int i = 0; i < dim_; ++i) {
    const double a1 = x1[i], a2 = x2[i];
    const int last = cp[i + 1] - 1;
    double acc1 = v[last] * a1, acc2 = v[last] * a2;
    for (int k = cp[i]; k < last; ++k) {
      const double vk = v[k];
      const int c = ri[k];
      acc1 += vk * x1[c];
      acc2 += vk * x2[c];
    }
    double y1 = -shift_[i] * a1, y2 = -shift_[i] * a2;
    y1 += acc1;
    y2 += acc2;
    for (int t = tp[i]; t < tp[i + 1]; ++t) {
      const double vt = v[ts[t]];
      const int c = tc[t];
      y1 += vt * x1[c];
      y2 += vt * x2[c];
    }
    // The eliminated rows' columns (none without elimination).
    for (int t = ep[i]; t < ep[i + 1]; ++t) {
      const int k = ei[t];
      y1 += bnd_g_[k] * zb1[k];
      y2 += bnd_g_[k] * zb2[k];
    }
    const double d1 = b1[i] - y1, d2 = b2[i] - y2;
    r1[i] = d1;
    r2[i] = d2;
    m1 = std::max(m1, std::abs(d1));
    m2 = std::max(m2, std::abs(d2));
  }
  *e1 = m1;
  *e2 = m2;
}

void KktSystem::Load(const double* rx, const double* rz, Rhs* r) {
  // Permutes into b and into x (where the solve starts) in one pass, with
  // the inf-norm of the factored rows.
  double* b = r->b.data();
  double* x = r->x.data();
  const int* np = newpos_.data();
  double m0 = 0.0, m1 = 0.0;
  for (int i = 0; i < n_; ++i) {
    const double v = rx[i];
    b[np[i]] = v;
    x[np[i]] = v;
    m0 = std::max(m0, std::abs(v));
  }
  // The kept constraint rows as a list: no branch per eliminated row.
  const int* zs = zkept_src_.data();
  const int* zd = zkept_dst_.data();
  const int nz = static_cast<int>(zkept_src_.size());
  for (int t = 0; t < nz; ++t) {
    const double v = rz[zs[t]];
    b[zd[t]] = v;
    x[zd[t]] = v;
    m1 = std::max(m1, std::abs(v));
  }
  for (int i = nkept_; i < dim_; ++i) b[np[i]] = x[np[i]] = 0.0;
  r->rhs_norm = std::max(m0, m1);
  for (int k = 0; k < nb_; ++k) r->bb[k] = rz[p_ + bnd_row_[k]];
}

void KktSystem::Store(const Rhs& r, double* x, double* z) const {
  const int* np = newpos_.data();
  const double* v = r.x.data();
  for (int i = 0; i < n_; ++i) x[i] = v[np[i]];
  const int* zs = zkept_src_.data();
  const int* zd = zkept_dst_.data();
  const int nz = static_cast<int>(zkept_src_.size());
  for (int t = 0; t < nz; ++t) z[zs[t]] = v[zd[t]];
  for (int k = 0; k < nb_; ++k) z[p_ + bnd_row_[k]] = r.zb[k];
}

void KktSystem::ReduceRhs(const double* rb, double* v) const {
  for (int k = 0; k < nbounds_; ++k)
    v[bnd_px_[k]] += bnd_g_[k] * rb[k] * bnd_inv_[k];
  // Condensed SOCs: v += G' H^-1 r; (H^-1 r)_a = eta^-2 (r_a - 2 w_a (Jw)'r)
  // on the u rows.
  const int ncs = condensed_cones();
  for (int cc = 0; cc < ncs; ++cc) {
    const int first = cs_first_[cc], last = cs_first_[cc + 1];
    const double* w = cs_w_.data() + first - nbounds_;
    const double* r = rb + first;
    double jwr = w[0] * r[0];
    for (int a = 1; a < last - first; ++a) jwr -= w[a] * r[a];
    const double ie2 = cs_ie2_[cc];
    for (int a = first + 1; a < last; ++a) {
      if (bnd_px_[a] < 0) continue;
      const int i = a - first;
      v[bnd_px_[a]] += bnd_g_[a] * ie2 * (r[i] - 2.0 * w[i] * jwr);
    }
  }
}

// Forced inline: called per cone on the refinement path.
[[gnu::always_inline]] inline void KktSystem::RecoverCone(int cc,
                                                          const double* v,
                                                          const double* rb,
                                                          double* zb) const {
  // z = H^-1 (G x - r) = eta^-2 (2 Jw (Jw)'q - J q).
  const int first = cs_first_[cc], last = cs_first_[cc + 1];
  const int k = last - first;
  const double* w = cs_w_.data() + first - nbounds_;
  double* z = zb + first;
  // q into z first (G's t-row is empty).
  for (int a = first; a < last; ++a) {
    z[a - first] = (bnd_px_[a] >= 0 ? bnd_g_[a] * v[bnd_px_[a]] : 0.0) - rb[a];
  }
  double jwq = w[0] * z[0];
  for (int i = 1; i < k; ++i) jwq -= w[i] * z[i];
  const double ie2 = cs_ie2_[cc];
  z[0] = ie2 * (2.0 * w[0] * jwq - z[0]);
  for (int i = 1; i < k; ++i) z[i] = ie2 * (z[i] - 2.0 * w[i] * jwq);
}

[[gnu::always_inline]] inline double KktSystem::ConeRows(int cc,
                                                         const double* x,
                                                         const double* zb,
                                                         const double* bb,
                                                         double* rb) const {
  // G x - H z with H z = eta^2 (2 w w'z - J z); with bb, bb minus that and
  // its inf-norm.
  const int first = cs_first_[cc], last = cs_first_[cc + 1];
  const int k = last - first;
  const double* w = cs_w_.data() + first - nbounds_;
  const double* z = zb + first;
  double wz = 0.0;
  for (int i = 0; i < k; ++i) wz += w[i] * z[i];
  const double e2 = cs_e2_[cc];
  double m = 0.0;
  for (int a = first; a < last; ++a) {
    const int i = a - first;
    const double hz = e2 * (2.0 * w[i] * wz - (i == 0 ? z[i] : -z[i]));
    const double gx = bnd_px_[a] >= 0 ? bnd_g_[a] * x[bnd_px_[a]] : 0.0;
    if (bb) {
      rb[a] = bb[a] - (gx - hz);
      m = std::max(m, std::abs(rb[a]));
    } else {
      rb[a] = gx - hz;
    }
  }
  return m;
}

void KktSystem::RecoverBounds(const double* v, const double* rb,
                              double* zb) const {
  for (int k = 0; k < nbounds_; ++k) {
    zb[k] = (bnd_g_[k] * v[bnd_px_[k]] - rb[k]) * bnd_inv_[k];
  }
  for (int cc = 0; cc < condensed_cones(); ++cc) RecoverCone(cc, v, rb, zb);
}

double KktSystem::EliminatedRowsResidual(const double* bb, const double* x,
                                         const double* zb, double* rb) const {
  for (int k = 0; k < nbounds_; ++k) {
    rb[k] = bnd_g_[k] * x[bnd_px_[k]] - bnd_h_[k] * zb[k];
  }
  for (int cc = 0; cc < condensed_cones(); ++cc) {
    ConeRows(cc, x, zb, nullptr, rb);
  }
  return nb_ > 0 ? SubtractNorm(bb, rb, nb_) : 0.0;
}

double KktSystem::RecoverBoundsResidual(const double* v, const double* bb,
                                        double* zb, double* rb) const {
  // The bound rows in one pass (their recovery and residual share g v_j).
  double m = 0.0;
  for (int k = 0; k < nbounds_; ++k) {
    const double gx = bnd_g_[k] * v[bnd_px_[k]];
    const double zk = (gx - bb[k]) * bnd_inv_[k];
    zb[k] = zk;
    const double d = bb[k] - (gx - bnd_h_[k] * zk);
    rb[k] = d;
    m = std::max(m, std::abs(d));
  }
  for (int cc = 0; cc < condensed_cones(); ++cc) {
    RecoverCone(cc, v, bb, zb);
    m = std::max(m, ConeRows(cc, v, zb, bb, rb));
  }
  return m;
}

double KktSystem::ReducedResidual(const Rhs& q, const double* zb, double* r,
                                  double elim_err) const {
  for (int k = 0; k < nb_; ++k) {
    if (bnd_px_[k] >= 0) r[bnd_px_[k]] += bnd_g_[k] * zb[k];
  }
  const double e = SubtractNorm(q.b.data(), r, dim_);
  return std::max(e, elim_err);
}

double KktSystem::Residual(const Rhs& q, const double* x, const double* zb,
                           double* r, double* rb) const {
  // r already holds the reduced matrix times x; add the eliminated rows'
  // columns and rows of the full unregularised matrix.
  for (int k = 0; k < nb_; ++k) {
    if (bnd_px_[k] >= 0) r[bnd_px_[k]] += bnd_g_[k] * zb[k];
  }
  const double e = SubtractNorm(q.b.data(), r, dim_);
  return nb_ > 0 ? std::max(e, EliminatedRowsResidual(q.bb.data(), x, zb, rb))
                 : e;
}

void KktSystem::SolveInPlace(double* v) {
  if (use_eigen_) {
    eigen_work_ = Eigen::Map<const Eigen::VectorXd>(v, dim_);
    eigen_work_ = eigen_->solve(eigen_work_);
    std::copy(eigen_work_.data(), eigen_work_.data() + dim_, v);
  } else {
    ldl_.Solve(v);
  }
}

void KktSystem::SolveRefine(int count, const double* rel_floor) {
  const bool fused = count == 2 && !use_eigen_;
  for (int c = 0; c < count; ++c) {
    Rhs& r = rhs_[c];
    // Load() set x = b and the norm of b; bound rows enter the norm here.
    if (nb_ > 0) {
      r.rhs_norm = std::max(r.rhs_norm, InfNorm(r.bb.data(), nb_));
      ReduceRhs(r.bb.data(), r.x.data());
    }
    // The caller's bound is capped far below the 1e-3 relative residual at
    // which the solver treats a solve as failed.
    r.tol = std::max(
        options_.refinement_abs_tol + options_.refinement_rel_tol * r.rhs_norm,
        std::min(acceptable_, 1e-6 * std::max(1.0, r.rhs_norm)));
    if (rel_floor) {
      r.tol = std::max(r.tol, rel_floor[c] * std::max(1.0, r.rhs_norm));
    }
    r.steps = 0;
  }
  // A pair's residual is one row-wise pass (RowResidual2, the eliminated
  // rows' columns included) plus the eliminated rows themselves; a single
  // one the column pass (RowResidual, or Residual with eliminated rows).
  const bool rowwise = nb_ == 0;
  auto pair_residual = [this](Rhs& a, const double* xa, const double* za,
                              Rhs& b, const double* xb, const double* zb,
                              double* ea, double* eb) {
    RowResidual2(a.b.data(), xa, za, a.r.data(), ea, b.b.data(), xb, zb,
                 b.r.data(), eb);
    if (nb_ > 0) {
      *ea = std::max(*ea,
                     EliminatedRowsResidual(a.bb.data(), xa, za, a.rb.data()));
      *eb = std::max(*eb,
                     EliminatedRowsResidual(b.bb.data(), xb, zb, b.rb.data()));
    }
  };
  double elim_err[2] = {0.0, 0.0};
  if (fused) {
    ldl_.Solve2(rhs_[0].x.data(), rhs_[1].x.data());
    for (int c = 0; c < count; ++c) {
      Rhs& r = rhs_[c];
      elim_err[c] = RecoverBoundsResidual(r.x.data(), r.bb.data(), r.zb.data(),
                                          r.rb.data());
    }
    RowResidual2(rhs_[0].b.data(), rhs_[0].x.data(), rhs_[0].zb.data(),
                 rhs_[0].r.data(), &rhs_[0].err, rhs_[1].b.data(),
                 rhs_[1].x.data(), rhs_[1].zb.data(), rhs_[1].r.data(),
                 &rhs_[1].err);
    if (nb_ > 0) {
      for (int c = 0; c < count; ++c) {
        rhs_[c].err = std::max(rhs_[c].err, elim_err[c]);
      }
    }
  } else {
    for (int c = 0; c < count; ++c) {
      Rhs& r = rhs_[c];
      SolveInPlace(r.x.data());
      if (rowwise) {
        r.err = RowResidual(r.b.data(), r.x.data(), r.r.data());
      } else {
        elim_err[c] = RecoverBoundsResidual(r.x.data(), r.bb.data(),
                                            r.zb.data(), r.rb.data());
        MulUnshifted(r.x.data(), r.r.data());
      }
    }
  }
  for (int c = 0; c < count; ++c) {
    Rhs& r = rhs_[c];
    if (!rowwise && !fused) {
      r.err = ReducedResidual(r, r.zb.data(), r.r.data(), elim_err[c]);
    }
    r.active = r.err > r.tol && options_.refinement_steps > 0;
  }
  // Refinement against the unregularised matrix: stop at the tolerance,
  // after the step limit, or when a step gains less than 5x.
  for (;;) {
    Rhs* act[2];
    int na = 0;
    for (int c = 0; c < count; ++c) {
      if (rhs_[c].active) act[na++] = &rhs_[c];
    }
    if (na == 0) break;
    for (int a = 0; a < na; ++a) {
      // r is rewritten in full by the residual below before it is read.
      std::swap(act[a]->dx, act[a]->r);
      ReduceRhs(act[a]->rb.data(), act[a]->dx.data());
    }
    if (na == 2 && !use_eigen_) {
      ldl_.Solve2(act[0]->dx.data(), act[1]->dx.data());
    } else {
      for (int a = 0; a < na; ++a) SolveInPlace(act[a]->dx.data());
    }
    for (int a = 0; a < na; ++a) {
      Rhs& r = *act[a];
      RecoverBounds(r.dx.data(), r.rb.data(), r.dzb.data());
      for (int i = 0; i < dim_; ++i) r.dx[i] += r.x[i];
      for (int k = 0; k < nb_; ++k) r.dzb[k] += r.zb[k];
    }
    // r is free once dx holds the candidate; reuse it for its residual.
    double err_rw[2] = {0.0, 0.0};
    const bool direct = rowwise || na == 2;  // err_rw holds the residuals
    if (na == 2) {
      pair_residual(*act[0], act[0]->dx.data(), act[0]->dzb.data(), *act[1],
                    act[1]->dx.data(), act[1]->dzb.data(), &err_rw[0],
                    &err_rw[1]);
    } else if (rowwise) {
      err_rw[0] =
          RowResidual(act[0]->b.data(), act[0]->dx.data(), act[0]->r.data());
    } else {
      MulUnshifted(act[0]->dx.data(), act[0]->r.data());
    }
    for (int a = 0; a < na; ++a) {
      Rhs& r = *act[a];
      const double err_new = direct ? err_rw[a]
                                    : Residual(r, r.dx.data(), r.dzb.data(),
                                               r.r.data(), r.rb.data());
      ++r.steps;
      if (!(err_new < r.err)) {
        // Not better: keep x.
        r.active = false;
        continue;
      }
      std::swap(r.x, r.dx);
      std::swap(r.zb, r.dzb);
      const double ratio = r.err / err_new;
      r.err = err_new;
      r.active =
          r.err > r.tol && ratio >= 5.0 && r.steps < options_.refinement_steps;
    }
  }
  last_refinements_ = rhs_[0].steps;
  for (int c = 1; c < count; ++c) {
    last_refinements_ = std::max<double>(last_refinements_, rhs_[c].steps);
  }
  last_rhs_norm_ = rhs_[count - 1].rhs_norm;
}

double KktSystem::Solve(const double* rx, const double* rz, double* x,
                        double* z) {
  Load(rx, rz, &rhs_[0]);
  SolveRefine(1);
  Store(rhs_[0], x, z);
  return rhs_[0].err;
}

void KktSystem::Solve2(const double* rx1, const double* rz1, double* x1,
                       double* z1, const double* rx2, const double* rz2,
                       double* x2, double* z2, double* err, double* rhs_norm,
                       const double* rel_floor) {
  Load(rx1, rz1, &rhs_[0]);
  Load(rx2, rz2, &rhs_[1]);
  SolveRefine(2, rel_floor);
  Store(rhs_[0], x1, z1);
  Store(rhs_[1], x2, z2);
  for (int c = 0; c < 2; ++c) {
    err[c] = rhs_[c].err;
    rhs_norm[c] = rhs_[c].rhs_norm;
  }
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
