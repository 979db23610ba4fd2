#include "solver/conic/qpsoc_writer.h"

#include <cstdio>
#include <fstream>

namespace vertiplan::conic {
namespace {

void Append(std::string* out, const char* fmt, auto... args) {
  char buf[96];
  const int len = std::snprintf(buf, sizeof(buf), fmt, args...);
  out->append(buf, static_cast<size_t>(len));
}

void AppendVector(std::string* out, const char* tag, const Eigen::VectorXd& v) {
  Append(out, "%s %d\n", tag, static_cast<int>(v.size()));
  for (Eigen::Index i = 0; i < v.size(); ++i) Append(out, "%.17g\n", v[i]);
}

// upper_only: P, whose lower triangle the solver never reads.
void AppendMatrix(std::string* out, const char* tag, const SparseMatrix& m,
                  bool upper_only) {
  long nnz = 0;
  for (int j = 0; j < m.outerSize(); ++j) {
    for (SparseMatrix::InnerIterator it(m, j); it; ++it) {
      if (!upper_only || it.row() <= j) ++nnz;
    }
  }
  Append(out, "%s %ld\n", tag, nnz);
  for (int j = 0; j < m.outerSize(); ++j) {
    for (SparseMatrix::InnerIterator it(m, j); it; ++it) {
      if (upper_only && it.row() > j) continue;
      Append(out, "%d %d %.17g\n", static_cast<int>(it.row()), j, it.value());
    }
  }
}

}  // namespace

std::string WriteQpsoc(const ProblemFile& file, std::string* text) {
  const Problem& pr = file.problem;
  const std::string err = pr.Validate();
  if (!err.empty()) return err;
  std::string& out = *text;
  out.clear();
  out += "QPSOC 1\n";
  out +=
      "NAME " + (file.name.empty() ? std::string("unnamed") : file.name) + "\n";
  const int n = pr.num_variables();
  Append(&out, "DIMS %d %d %d %d %d\n", n, static_cast<int>(pr.b.size()),
         static_cast<int>(pr.h.size()), pr.cones.nonnegative,
         static_cast<int>(pr.cones.soc.size()));
  out += "SOC";
  for (int q : pr.cones.soc) Append(&out, " %d", q);
  out += "\n";
  Append(&out, "OBJCONST %.17g\n", pr.objective_constant);
  AppendVector(&out, "C", pr.q);
  AppendVector(&out, "B", pr.b);
  AppendVector(&out, "H", pr.h);
  AppendMatrix(&out, "P", pr.P, true);
  AppendMatrix(&out, "A", pr.A, false);
  AppendMatrix(&out, "G", pr.G, false);
  if (!file.expected_status.empty()) {
    out += "STATUS " + file.expected_status + "\n";
  }
  if (file.reference_objective) {
    Append(&out, "REFOBJ %.17g\n", *file.reference_objective);
  }
  out += "END\n";
  return "";
}

std::string WriteQpsocFile(const ProblemFile& file, const std::string& path) {
  std::string text;
  const std::string err = WriteQpsoc(file, &text);
  if (!err.empty()) return err;
  std::ofstream f(path, std::ios::binary);
  if (!f) return "cannot open " + path + " for writing";
  f << text;
  if (!f.flush()) return "write to " + path + " failed";
  return "";
}

}  // namespace vertiplan::conic
