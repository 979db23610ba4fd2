#include "solver/conic/cbf_reader.h"

#include <cmath>
#include <sstream>
#include <utility>
#include <vector>

#include "solver/conic/gzip_reader.h"

namespace vertiplan::conic {

namespace {

enum class Kind { kFree, kPos, kNeg, kZero, kSoc, kRsoc };

bool ParseKind(const std::string& s, Kind* k) {
  if (s == "F") *k = Kind::kFree;
  else if (s == "L+") *k = Kind::kPos;
  else if (s == "L-") *k = Kind::kNeg;
  else if (s == "L=") *k = Kind::kZero;
  else if (s == "Q") *k = Kind::kSoc;
  else if (s == "QR") *k = Kind::kRsoc;
  else return false;
  return true;
}

struct Block {
  Kind kind;
  int dim;
};

// A destination row: sum of weight * source row, where sources 0..m-1 are
// the CON rows (a_i x + b_i) and m + j is the variable x_j.
using Combo = std::vector<std::pair<int, double>>;

class Lines {
 public:
  explicit Lines(const std::string& text) : in_(text) {}
  // Next non-empty, non-comment line.
  bool Next(std::string* line) {
    while (std::getline(in_, *line)) {
      const auto f = line->find_first_not_of(" \t\r");
      if (f == std::string::npos || (*line)[f] == '#') continue;
      const auto l = line->find_last_not_of(" \t\r");
      *line = line->substr(f, l - f + 1);
      return true;
    }
    return false;
  }

 private:
  std::istringstream in_;
};

}  // namespace

std::string ReadCbf(const std::string& text, CbfFile* out) {
  Lines lines(text);
  std::string line;
  int n = -1, m = 0;
  std::vector<Block> var_blocks, con_blocks;
  std::vector<std::pair<int, double>> obj;
  double obj_const = 0.0;
  std::vector<std::vector<std::pair<int, double>>> rows;  // CON rows
  std::vector<double> bcon;
  out->maximize = false;
  out->name.clear();
  auto read_blocks = [&lines, &line](int total, int count,
                                     std::vector<Block>* blocks,
                                     const char* what) -> std::string {
    int sum = 0;
    for (int b = 0; b < count; ++b) {
      if (!lines.Next(&line)) return std::string("CBF: truncated ") + what;
      std::istringstream is(line);
      std::string name;
      int dim = 0;
      is >> name >> dim;
      Kind k;
      if (is.fail() || !ParseKind(name, &k) || dim < 1) {
        return std::string("CBF: unsupported cone '") + line + "' in " + what;
      }
      if (k == Kind::kRsoc && dim < 2) return "CBF: QR cone needs dim >= 2";
      blocks->push_back({k, dim});
      sum += dim;
    }
    if (sum != total) return std::string("CBF: cone sizes do not add up in ") + what;
    return "";
  };
  while (lines.Next(&line)) {
    std::istringstream key_is(line);
    std::string key;
    key_is >> key;
    if (key == "VER") {
      int v = 0;
      if (!lines.Next(&line)) return "CBF: VER";
      v = std::stoi(line);
      if (v < 1 || v > 3) return "CBF: unsupported version " + line;
    } else if (key == "OBJSENSE") {
      if (!lines.Next(&line)) return "CBF: OBJSENSE";
      if (line == "MAX") out->maximize = true;
      else if (line != "MIN") return "CBF: OBJSENSE must be MIN or MAX";
    } else if (key == "VAR") {
      int k = 0;
      if (!lines.Next(&line)) return "CBF: VAR";
      std::istringstream is(line);
      is >> n >> k;
      if (is.fail() || n < 1 || k < 0) return "CBF: VAR header";
      const std::string e = read_blocks(n, k, &var_blocks, "VAR");
      if (!e.empty()) return e;
    } else if (key == "CON") {
      int k = 0;
      if (!lines.Next(&line)) return "CBF: CON";
      std::istringstream is(line);
      is >> m >> k;
      if (is.fail() || m < 0 || k < 0) return "CBF: CON header";
      const std::string e = read_blocks(m, k, &con_blocks, "CON");
      if (!e.empty()) return e;
      rows.assign(m, {});
      bcon.assign(m, 0.0);
    } else if (key == "INT") {
      int cnt = 0;
      if (!lines.Next(&line)) return "CBF: INT";
      cnt = std::stoi(line);
      if (cnt > 0) return "CBF: integer variables are not supported";
    } else if (key == "OBJACOORD") {
      if (!lines.Next(&line)) return "CBF: OBJACOORD";
      const long cnt = std::stol(line);
      for (long t = 0; t < cnt; ++t) {
        if (!lines.Next(&line)) return "CBF: truncated OBJACOORD";
        std::istringstream is(line);
        int j = 0;
        double a = 0;
        is >> j >> a;
        if (is.fail() || j < 0 || j >= n) return "CBF: bad OBJACOORD entry";
        obj.emplace_back(j, a);
      }
    } else if (key == "OBJBCOORD") {
      if (!lines.Next(&line)) return "CBF: OBJBCOORD";
      obj_const = std::stod(line);
    } else if (key == "ACOORD") {
      if (!lines.Next(&line)) return "CBF: ACOORD";
      const long cnt = std::stol(line);
      for (long t = 0; t < cnt; ++t) {
        if (!lines.Next(&line)) return "CBF: truncated ACOORD";
        std::istringstream is(line);
        int i = 0, j = 0;
        double a = 0;
        is >> i >> j >> a;
        if (is.fail() || i < 0 || i >= m || j < 0 || j >= n) {
          return "CBF: bad ACOORD entry '" + line + "'";
        }
        rows[i].emplace_back(j, a);
      }
    } else if (key == "BCOORD") {
      if (!lines.Next(&line)) return "CBF: BCOORD";
      const long cnt = std::stol(line);
      for (long t = 0; t < cnt; ++t) {
        if (!lines.Next(&line)) return "CBF: truncated BCOORD";
        std::istringstream is(line);
        int i = 0;
        double b = 0;
        is >> i >> b;
        if (is.fail() || i < 0 || i >= m) return "CBF: bad BCOORD entry";
        bcon[i] += b;
      }
    } else {
      return "CBF: unsupported section " + key;
    }
  }
  if (n < 1) return "CBF: no VAR section";

  // Destinations: equalities (value = 0), orthant rows and SOC blocks (value
  // in the cone).
  std::vector<Combo> eq, orth;
  std::vector<std::vector<Combo>> socs;
  const double r2 = 1.0 / std::sqrt(2.0);
  auto place = [&](const Block& blk, int first_source) {
    const int s0 = first_source;
    switch (blk.kind) {
      case Kind::kFree:
        break;
      case Kind::kZero:
        for (int t = 0; t < blk.dim; ++t) eq.push_back({{s0 + t, 1.0}});
        break;
      case Kind::kPos:
        for (int t = 0; t < blk.dim; ++t) orth.push_back({{s0 + t, 1.0}});
        break;
      case Kind::kNeg:
        for (int t = 0; t < blk.dim; ++t) orth.push_back({{s0 + t, -1.0}});
        break;
      case Kind::kSoc: {
        std::vector<Combo> c;
        for (int t = 0; t < blk.dim; ++t) c.push_back({{s0 + t, 1.0}});
        socs.push_back(std::move(c));
        break;
      }
      case Kind::kRsoc: {
        std::vector<Combo> c;
        c.push_back({{s0, r2}, {s0 + 1, r2}});
        c.push_back({{s0, r2}, {s0 + 1, -r2}});
        for (int t = 2; t < blk.dim; ++t) c.push_back({{s0 + t, 1.0}});
        socs.push_back(std::move(c));
        break;
      }
    }
  };
  int src = 0;
  for (const Block& b : con_blocks) {
    place(b, src);
    src += b.dim;
  }
  src = m;
  for (const Block& b : var_blocks) {
    place(b, src);
    src += b.dim;
  }
  // Affine value of a combination: a x + b.
  std::vector<std::pair<int, double>> acc;
  auto expand = [&](const Combo& c, double* b) {
    acc.clear();
    *b = 0.0;
    for (const auto& [s, w] : c) {
      if (s < m) {
        for (const auto& [j, a] : rows[s]) acc.emplace_back(j, w * a);
        *b += w * bcon[s];
      } else {
        acc.emplace_back(s - m, w);
      }
    }
  };
  Problem& pr = out->problem;
  pr = Problem();
  int mg = static_cast<int>(orth.size());
  for (const auto& c : socs) mg += static_cast<int>(c.size());
  const int p = static_cast<int>(eq.size());
  std::vector<Eigen::Triplet<double, int>> ta, tg;
  pr.b.setZero(p);
  pr.h.setZero(mg);
  for (int r = 0; r < p; ++r) {
    double b = 0;
    expand(eq[r], &b);
    for (const auto& [j, a] : acc) ta.emplace_back(r, j, a);
    pr.b[r] = -b;
  }
  int gr = 0;
  auto add_cone_row = [&](const Combo& c) {
    double b = 0;
    expand(c, &b);
    for (const auto& [j, a] : acc) tg.emplace_back(gr, j, -a);
    pr.h[gr] = b;
    ++gr;
  };
  for (const auto& c : orth) add_cone_row(c);
  for (const auto& blk : socs) {
    for (const auto& c : blk) add_cone_row(c);
    pr.cones.soc.push_back(static_cast<int>(blk.size()));
  }
  pr.cones.nonnegative = static_cast<int>(orth.size());
  pr.A.resize(p, n);
  pr.A.setFromTriplets(ta.begin(), ta.end());
  pr.G.resize(mg, n);
  pr.G.setFromTriplets(tg.begin(), tg.end());
  pr.P.resize(n, n);
  pr.q.setZero(n);
  for (const auto& [j, a] : obj) pr.q[j] += a;
  pr.objective_constant = obj_const;
  if (out->maximize) {
    pr.q = -pr.q;
    pr.objective_constant = -obj_const;
  }
  return "";
}

std::string ReadCbfFile(const std::string& path, CbfFile* out) {
  std::string text;
  const std::string err = ReadMaybeGzippedFile(path, &text);
  if (!err.empty()) return err;
  std::string e = ReadCbf(text, out);
  if (e.empty()) {
    const auto slash = path.find_last_of('/');
    out->name = path.substr(slash == std::string::npos ? 0 : slash + 1);
  }
  return e;
}

}  // namespace vertiplan::conic
