#include "solver/conic/cbf_writer.h"

#include <Eigen/Dense>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <fstream>
#include <utility>
#include <vector>

namespace vertiplan::conic {

namespace {

struct Entry {
  int row;
  int col;
  double value;
};

void Append(std::string* out, const char* fmt, ...)
    __attribute__((format(printf, 2, 3)));

void Append(std::string* out, const char* fmt, ...) {
  char buf[128];
  va_list ap;
  va_start(ap, fmt);
  const int len = std::vsnprintf(buf, sizeof(buf), fmt, ap);
  va_end(ap);
  if (len > 0) out->append(buf, static_cast<size_t>(len));
}

// Rows of F with F'F = P (P given by its upper triangle or both halves).
std::string FactorP(const SparseMatrix& P, int n,
                    std::vector<std::vector<std::pair<int, double>>>* rows) {
  rows->clear();
  bool diagonal = true;
  std::vector<int> support;
  std::vector<char> in_support(n, 0);
  for (int j = 0; j < P.outerSize(); ++j) {
    for (SparseMatrix::InnerIterator it(P, j); it; ++it) {
      if (it.value() == 0.0 || it.row() > j) continue;  // upper triangle
      if (it.row() != j) diagonal = false;
      for (int v : {static_cast<int>(it.row()), j}) {
        if (!in_support[v]) {
          in_support[v] = 1;
          support.push_back(v);
        }
      }
    }
  }
  if (diagonal) {
    for (int j = 0; j < P.outerSize(); ++j) {
      for (SparseMatrix::InnerIterator it(P, j); it; ++it) {
        if (it.row() != j) continue;
        if (it.value() < 0.0) return "CBF writer: P has a negative diagonal";
        if (it.value() > 0.0) {
          rows->push_back({{j, std::sqrt(it.value())}});
        }
      }
    }
    return "";
  }
  const int k = static_cast<int>(support.size());
  if (k > 2000) {
    return "CBF writer: non-diagonal P couples more than 2000 variables";
  }
  std::vector<int> local(n, -1);
  for (int i = 0; i < k; ++i) local[support[i]] = i;
  Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(k, k);
  for (int j = 0; j < P.outerSize(); ++j) {
    for (SparseMatrix::InnerIterator it(P, j); it; ++it) {
      const int r = static_cast<int>(it.row());
      if (r > j || it.value() == 0.0) continue;  // upper triangle is read
      dense(local[r], local[j]) = it.value();
      dense(local[j], local[r]) = it.value();
    }
  }
  // P = Pi' L D L' Pi, so F = sqrt(D) L' Pi.
  // Pivoted, so a singular P is fine (its info() flags only the sign
  // pattern; definiteness is checked on D below).
  Eigen::LDLT<Eigen::MatrixXd> ldlt(dense);
  const Eigen::VectorXd d = ldlt.vectorD();
  const double dmax = d.cwiseAbs().maxCoeff();
  for (int i = 0; i < k; ++i) {
    if (d[i] < -1e-12 * std::max(1.0, dmax)) {
      return "CBF writer: P is not positive semidefinite";
    }
  }
  const Eigen::MatrixXd perm =
      ldlt.transpositionsP() * Eigen::MatrixXd::Identity(k, k);
  const Eigen::MatrixXd f = Eigen::MatrixXd(ldlt.matrixU()) * perm;
  // Guard against a wrong factor: v'Pv = ||sqrt(D) F v||^2 on probe vectors.
  for (int probe = 1; probe <= 3; ++probe) {
    Eigen::VectorXd v(k);
    for (int i = 0; i < k; ++i) v[i] = std::sin(probe * (i + 1.0));
    const double lhs = v.dot(dense * v);
    const Eigen::VectorXd fv = f * v;
    const double rhs = fv.dot(d.cwiseMax(0.0).cwiseProduct(fv));
    if (std::abs(lhs - rhs) > 1e-8 * std::max(1.0, std::abs(lhs))) {
      return "CBF writer: inaccurate factor of P";
    }
  }
  for (int i = 0; i < k; ++i) {
    if (d[i] <= 0.0) continue;
    const double sd = std::sqrt(d[i]);
    std::vector<std::pair<int, double>> row;
    for (int c = 0; c < k; ++c) {
      if (f(i, c) != 0.0) row.emplace_back(support[c], sd * f(i, c));
    }
    rows->push_back(std::move(row));
  }
  return "";
}

}  // namespace

std::string WriteCbf(const Problem& pr, std::string* text) {
  const std::string err = pr.Validate();
  if (!err.empty()) return "CBF writer: " + err;
  const int n = pr.num_variables();
  const int p = static_cast<int>(pr.A.rows());
  const int l = pr.cones.nonnegative;
  std::vector<std::vector<std::pair<int, double>>> frows;
  if (pr.P.nonZeros() > 0) {
    const std::string e = FactorP(pr.P, n, &frows);
    if (!e.empty()) return e;
  }
  const bool epigraph = !frows.empty();
  const int nvar = n + (epigraph ? 1 : 0);
  const int mg = static_cast<int>(pr.G.rows());
  const int nf = static_cast<int>(frows.size());
  const int ncon = p + mg + (epigraph ? 2 + nf : 0);
  int nblocks = (p > 0 ? 1 : 0) + (l > 0 ? 1 : 0) +
                static_cast<int>(pr.cones.soc.size()) + (epigraph ? 1 : 0);
  std::vector<Entry> a;
  std::vector<std::pair<int, double>> b;
  a.reserve(static_cast<size_t>(pr.A.nonZeros() + pr.G.nonZeros()));
  for (int j = 0; j < pr.A.outerSize(); ++j) {
    for (SparseMatrix::InnerIterator it(pr.A, j); it; ++it) {
      if (it.value() != 0.0)
        a.push_back({static_cast<int>(it.row()), j, it.value()});
    }
  }
  for (int i = 0; i < p; ++i) {
    if (pr.b[i] != 0.0) b.emplace_back(i, -pr.b[i]);
  }
  for (int j = 0; j < pr.G.outerSize(); ++j) {
    for (SparseMatrix::InnerIterator it(pr.G, j); it; ++it) {
      if (it.value() != 0.0) {
        a.push_back({p + static_cast<int>(it.row()), j, -it.value()});
      }
    }
  }
  for (int i = 0; i < mg; ++i) {
    if (pr.h[i] != 0.0) b.emplace_back(p + i, pr.h[i]);
  }
  if (epigraph) {
    const int r0 = p + mg;
    a.push_back({r0, n, 1.0});
    b.emplace_back(r0 + 1, 1.0);
    for (int r = 0; r < nf; ++r) {
      for (const auto& [j, v] : frows[r]) a.push_back({r0 + 2 + r, j, v});
    }
  }
  std::string& out = *text;
  out.clear();
  out += "# written by vertiplan::conic::WriteCbf\nVER\n3\n\nOBJSENSE\nMIN\n\n";
  Append(&out, "VAR\n%d 1\nF %d\n\n", nvar, nvar);
  Append(&out, "CON\n%d %d\n", ncon, nblocks);
  if (p > 0) Append(&out, "L= %d\n", p);
  if (l > 0) Append(&out, "L+ %d\n", l);
  for (int k : pr.cones.soc) Append(&out, "Q %d\n", k);
  if (epigraph) Append(&out, "QR %d\n", 2 + nf);
  out += "\n";
  int nobj = epigraph ? 1 : 0;
  for (int j = 0; j < n; ++j) nobj += pr.q[j] != 0.0 ? 1 : 0;
  Append(&out, "OBJACOORD\n%d\n", nobj);
  for (int j = 0; j < n; ++j) {
    if (pr.q[j] != 0.0) Append(&out, "%d %.17g\n", j, pr.q[j]);
  }
  if (epigraph) Append(&out, "%d 1\n", n);
  out += "\n";
  if (pr.objective_constant != 0.0) {
    Append(&out, "OBJBCOORD\n%.17g\n\n", pr.objective_constant);
  }
  Append(&out, "ACOORD\n%zu\n", a.size());
  for (const Entry& e : a) Append(&out, "%d %d %.17g\n", e.row, e.col, e.value);
  Append(&out, "\nBCOORD\n%zu\n", b.size());
  for (const auto& [i, v] : b) Append(&out, "%d %.17g\n", i, v);
  return "";
}

std::string WriteCbfFile(const Problem& problem, const std::string& path) {
  std::string text;
  const std::string err = WriteCbf(problem, &text);
  if (!err.empty()) return err;
  std::ofstream f(path, std::ios::binary);
  if (!f) return "CBF writer: cannot open " + path;
  f << text;
  if (!f) return "CBF writer: write failed for " + path;
  return "";
}

}  // namespace vertiplan::conic
