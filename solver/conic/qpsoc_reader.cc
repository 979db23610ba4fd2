#include "solver/conic/qpsoc_reader.h"

#include "solver/conic/gzip_reader.h"

#include <fstream>
#include <sstream>
#include <vector>

namespace vertiplan::conic {

namespace {

// Token stream that skips '#' comment lines.
class Tokens {
 public:
  explicit Tokens(std::istream& in) : in_(in) {}
  bool Next(std::string* tok) {
    while (true) {
      if (line_ >> *tok) return true;
      std::string l;
      if (!std::getline(in_, l)) return false;
      const auto first = l.find_first_not_of(" \t\r");
      if (first != std::string::npos && l[first] == '#') l.clear();
      line_.clear();
      line_.str(l);
    }
  }
  template <typename T>
  bool Get(T* v) {
    std::string t;
    if (!Next(&t)) return false;
    std::istringstream is(t);
    is >> *v;
    return !is.fail();
  }

 private:
  std::istream& in_;
  std::istringstream line_;
};

bool ReadVector(Tokens& tk, int expected, Eigen::VectorXd* v) {
  int count = 0;
  if (!tk.Get(&count) || count != expected) return false;
  v->resize(count);
  for (int i = 0; i < count; ++i) {
    if (!tk.Get(&(*v)[i])) return false;
  }
  return true;
}

bool ReadMatrix(Tokens& tk, int rows, int cols, SparseMatrix* m) {
  long nnz = 0;
  if (!tk.Get(&nnz) || nnz < 0) return false;
  std::vector<Eigen::Triplet<double, int>> t;
  t.reserve(nnz);
  for (long k = 0; k < nnz; ++k) {
    int i = 0, j = 0;
    double v = 0;
    if (!tk.Get(&i) || !tk.Get(&j) || !tk.Get(&v)) return false;
    if (i < 0 || i >= rows || j < 0 || j >= cols) return false;
    t.emplace_back(i, j, v);
  }
  m->resize(rows, cols);
  m->setFromTriplets(t.begin(), t.end());  // sums duplicates
  m->makeCompressed();
  return true;
}

}  // namespace

std::string ReadQpsoc(std::istream& in, ProblemFile* out) {
  Tokens tk(in);
  std::string key;
  if (!tk.Next(&key) || key != "QPSOC") return "QPSOC: missing magic";
  int version = 0;
  if (!tk.Get(&version) || version != 1) return "QPSOC: unsupported version";
  int n = -1, p = 0, m = 0, l = 0, nsoc = 0;
  Problem& pr = out->problem;
  pr = Problem();
  out->expected_status.clear();
  out->reference_objective.reset();
  while (tk.Next(&key)) {
    if (key == "END") break;
    if (key == "NAME") {
      if (!tk.Next(&out->name)) return "QPSOC: NAME";
    } else if (key == "DIMS") {
      if (!tk.Get(&n) || !tk.Get(&p) || !tk.Get(&m) || !tk.Get(&l) ||
          !tk.Get(&nsoc) || n < 0 || p < 0 || m < 0 || l < 0 || nsoc < 0) {
        return "QPSOC: DIMS";
      }
      pr.cones.nonnegative = l;
      pr.P.resize(n, n);
      pr.A.resize(p, n);
      pr.G.resize(m, n);
      pr.q.setZero(n);
      pr.b.setZero(p);
      pr.h.setZero(m);
    } else if (n < 0) {
      return "QPSOC: DIMS must come before " + key;
    } else if (key == "SOC") {
      pr.cones.soc.resize(nsoc);
      for (int i = 0; i < nsoc; ++i) {
        if (!tk.Get(&pr.cones.soc[i])) return "QPSOC: SOC";
      }
    } else if (key == "OBJCONST") {
      if (!tk.Get(&pr.objective_constant)) return "QPSOC: OBJCONST";
    } else if (key == "C") {
      if (!ReadVector(tk, n, &pr.q)) return "QPSOC: C";
    } else if (key == "B") {
      if (!ReadVector(tk, p, &pr.b)) return "QPSOC: B";
    } else if (key == "H") {
      if (!ReadVector(tk, m, &pr.h)) return "QPSOC: H";
    } else if (key == "P") {
      if (!ReadMatrix(tk, n, n, &pr.P)) return "QPSOC: P";
    } else if (key == "A") {
      if (!ReadMatrix(tk, p, n, &pr.A)) return "QPSOC: A";
    } else if (key == "G") {
      if (!ReadMatrix(tk, m, n, &pr.G)) return "QPSOC: G";
    } else if (key == "STATUS") {
      if (!tk.Next(&out->expected_status)) return "QPSOC: STATUS";
    } else if (key == "REFOBJ") {
      double v = 0;
      if (!tk.Get(&v)) return "QPSOC: REFOBJ";
      out->reference_objective = v;
    } else {
      return "QPSOC: unknown section " + key;
    }
  }
  if (n < 0) return "QPSOC: no DIMS section";
  if (static_cast<int>(pr.cones.soc.size()) != nsoc) return "QPSOC: SOC count";
  if (pr.cones.rows() != m) return "QPSOC: cone sizes do not add up to m";
  return "";
}

std::string ReadQpsocFile(const std::string& path, ProblemFile* out) {
  std::string text;
  if (std::string err = ReadMaybeGzippedFile(path, &text); !err.empty()) {
    return err;
  }
  std::istringstream f(text);
  return ReadQpsoc(f, out);
}

}  // namespace vertiplan::conic
