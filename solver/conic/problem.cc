#include "solver/conic/problem.h"

#include <cmath>
#include <sstream>

namespace vertiplan::conic {

int Cones::rows() const {
  int r = nonnegative;
  for (int k : soc) r += k;
  return r;
}

namespace {

bool AllFinite(const Eigen::VectorXd& v) { return v.allFinite(); }

bool AllFinite(const SparseMatrix& m) {
  for (int k = 0; k < m.nonZeros(); ++k) {
    if (!std::isfinite(m.valuePtr()[k])) return false;
  }
  return true;
}

std::string Shape(const SparseMatrix& m) {
  std::ostringstream os;
  os << m.rows() << "x" << m.cols();
  return os.str();
}

}  // namespace

std::string Problem::Validate() const {
  const int n = num_variables();
  std::ostringstream os;
  if (n <= 0) return "Problem.q: must have at least one entry (n >= 1)";
  if (!AllFinite(q)) return "Problem.q: entries must be finite";
  if (!std::isfinite(objective_constant)) {
    return "Problem.objective_constant: must be finite";
  }
  if (P.nonZeros() > 0 || P.rows() != 0 || P.cols() != 0) {
    if (P.rows() != n || P.cols() != n) {
      os << "Problem.P: shape " << Shape(P) << " must be " << n << "x" << n
         << " (or empty)";
      return os.str();
    }
    if (!AllFinite(P)) return "Problem.P: entries must be finite";
  }
  if (A.cols() != n && !(A.rows() == 0 && A.cols() == 0)) {
    os << "Problem.A: shape " << Shape(A) << " must have " << n << " columns";
    return os.str();
  }
  if (b.size() != A.rows()) {
    os << "Problem.b: size " << b.size()
       << " must equal A.rows() = " << A.rows();
    return os.str();
  }
  if (!AllFinite(A)) return "Problem.A: entries must be finite";
  if (!AllFinite(b)) return "Problem.b: entries must be finite";
  if (G.cols() != n && !(G.rows() == 0 && G.cols() == 0)) {
    os << "Problem.G: shape " << Shape(G) << " must have " << n << " columns";
    return os.str();
  }
  if (h.size() != G.rows()) {
    os << "Problem.h: size " << h.size()
       << " must equal G.rows() = " << G.rows();
    return os.str();
  }
  if (!AllFinite(G)) return "Problem.G: entries must be finite";
  if (!AllFinite(h)) return "Problem.h: entries must be finite";
  if (cones.nonnegative < 0) {
    return "Problem.cones.nonnegative: must be >= 0";
  }
  for (size_t i = 0; i < cones.soc.size(); ++i) {
    if (cones.soc[i] < 1) {
      os << "Problem.cones.soc[" << i << "] = " << cones.soc[i]
         << ": cone dimension must be >= 1";
      return os.str();
    }
  }
  if (cones.rows() != G.rows()) {
    os << "Problem.cones: rows() = " << cones.rows()
       << " must equal G.rows() = " << G.rows();
    return os.str();
  }
  return "";
}

}  // namespace vertiplan::conic
