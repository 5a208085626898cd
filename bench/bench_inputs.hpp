#pragma once
// The benchmarks' input files (bench/README.md): the mode-set CSV that bench/make_bench_modes.py
// writes (tblad.bridge.write_modes), the rail-profile CSV, and the command-line helpers, shared by
// bench_coupled and bench_solve. Bad input ends the program with a message naming the file, the
// line and the field (fail()).
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "tblad/coupled.hpp"
#include "tblad/errors.hpp"
#include "tblad/modal_bridge.hpp"
#include "tblad/track.hpp"

namespace tblad::bench {

/// Prints "PROGRAM: msg" on stderr and exits with status 2 (a bench's bad argument or input file).
[[noreturn]] inline void fail(const std::string& msg) {
  std::fprintf(stderr, "%s: %s\n", program_invocation_short_name, msg.c_str());
  std::exit(2);
}

inline std::string trim(const std::string& s) {
  size_t a = 0, b = s.size();
  while (a < b && (s[a] == ' ' || s[a] == '\t' || s[a] == '\r' || s[a] == '\n')) ++a;
  while (b > a && (s[b - 1] == ' ' || s[b - 1] == '\t' || s[b - 1] == '\r' || s[b - 1] == '\n')) --b;
  std::string t = s.substr(a, b - a);
  if (t.size() >= 2 && t.front() == '"' && t.back() == '"') t = t.substr(1, t.size() - 2);
  return t;
}

inline std::vector<std::string> split(const std::string& line, char sep = ',') {
  std::vector<std::string> out;
  std::string cur;
  bool quoted = false;
  for (char c : line) {
    if (c == '"') quoted = !quoted;
    if (c == sep && !quoted) {
      out.push_back(trim(cur));
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(trim(cur));
  return out;
}

inline double to_double(const std::string& s, const std::string& where) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size() || !std::isfinite(v))
    fail(where + ": expected a finite number, got '" + s + "'");
  return v;
}

inline std::vector<double> parse_list(const std::string& s, const std::string& opt) {
  std::vector<double> out;
  for (const auto& tok : split(s)) out.push_back(to_double(tok, opt));
  if (out.empty()) fail(opt + ": empty list");
  return out;
}

/// A CSV file: '#' lines and blank lines skipped, the first other line is the header.
struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::vector<int> line_of_row;
  std::map<std::string, int> col;
};

inline CsvTable read_csv(const std::string& path, const std::string& what) {
  std::ifstream in(path);
  if (!in) fail(what + " file not found or unreadable: " + path);
  CsvTable t;
  std::string line;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    const std::string s = trim(line);
    if (s.empty() || s[0] == '#') continue;
    auto cells = split(line);
    if (t.header.empty()) {
      t.header = cells;
      for (size_t i = 0; i < cells.size(); ++i) t.col[cells[i]] = static_cast<int>(i);
      continue;
    }
    if (cells.size() != t.header.size()) {
      std::ostringstream m;
      m << path << ": line " << lineno << " has " << cells.size() << " columns, the header "
        << t.header.size();
      fail(m.str());
    }
    t.rows.push_back(std::move(cells));
    t.line_of_row.push_back(lineno);
  }
  if (t.header.empty()) fail(path + ": no header line");
  if (t.rows.empty()) fail(path + ": no data rows");
  return t;
}

/// Reads the mode-set CSV of python/tblad/bridge.py (write_modes / read_modes):
/// mode,frequency_hz,damping_ratio,kind,x_m,w,v,theta[,w_slope,v_slope][,modal_mass].
inline ModalBridge read_modes_csv(const std::string& path) {
  const CsvTable t = read_csv(path, "mode-set");
  const std::vector<std::string> need = {"mode", "frequency_hz", "damping_ratio", "kind",
                                         "x_m",  "w",            "v",             "theta"};
  for (size_t i = 0; i < need.size(); ++i)
    if (i >= t.header.size() || t.header[i] != need[i])
      fail(path + ": header must start with mode,frequency_hz,damping_ratio,kind,x_m,w,v,theta");
  std::vector<std::string> extra(t.header.begin() + 8, t.header.end());
  const bool slopes = t.col.count("w_slope") && t.col.count("v_slope");
  const bool has_mass = t.col.count("modal_mass") > 0;
  if (extra.size() != (slopes ? 2u : 0u) + (has_mass ? 1u : 0u))
    fail(path + ": optional columns are w_slope,v_slope and modal_mass");

  std::map<int, std::vector<size_t>> by_mode;  // mode number → row indices, in file order
  for (size_t r = 0; r < t.rows.size(); ++r) {
    const std::string& m = t.rows[r][0];
    char* end = nullptr;
    const long n = std::strtol(m.c_str(), &end, 10);
    if (m.empty() || end != m.c_str() + m.size())
      fail(path + ": line " + std::to_string(t.line_of_row[r]) + ": mode must be an integer");
    by_mode[static_cast<int>(n)].push_back(r);
  }
  const int nm = static_cast<int>(by_mode.size());
  if (by_mode.begin()->first != 1 || by_mode.rbegin()->first != nm)
    fail(path + ": modes must be numbered 1..N");
  const size_t ns = by_mode[1].size();
  ModalBridge mb;
  mb.frequencies_hz.resize(nm);
  mb.damping_ratios.resize(nm);
  mb.kinds.resize(nm);
  mb.x.resize(static_cast<Eigen::Index>(ns));
  mb.w.setZero(ns, nm);
  mb.v.setZero(ns, nm);
  mb.theta.setZero(ns, nm);
  mb.w_slope.setZero(ns, nm);
  mb.v_slope.setZero(ns, nm);
  auto num = [&](size_t r, const char* name) {
    return to_double(t.rows[r][t.col.at(name)],
                     path + ": line " + std::to_string(t.line_of_row[r]) + ": " + name);
  };
  for (int n = 1; n <= nm; ++n) {
    const auto& rs = by_mode[n];
    const std::string mode = "mode " + std::to_string(n);
    if (rs.size() != ns) fail(path + ": " + mode + ": x_m must list the same stations as mode 1");
    for (const char* name : {"frequency_hz", "damping_ratio", "kind", "modal_mass"}) {
      if (!t.col.count(name)) continue;
      for (size_t r : rs)
        if (t.rows[r][t.col.at(name)] != t.rows[rs[0]][t.col.at(name)])
          fail(path + ": " + mode + ": " + name + " must be the same on every row");
    }
    const int j = n - 1;
    mb.frequencies_hz[j] = num(rs[0], "frequency_hz");
    if (t.rows[rs[0]][t.col.at("damping_ratio")].empty())
      fail(path + ": " + mode + " has no damping_ratio (the bench takes no damping object: write "
           "the mode set with write_modes from a bridge with damping)");
    mb.damping_ratios[j] = num(rs[0], "damping_ratio");
    mb.kinds[j] = t.rows[rs[0]][t.col.at("kind")];
    const double scale = has_mass ? 1.0 / std::sqrt(num(rs[0], "modal_mass")) : 1.0;
    if (!(scale > 0) || !std::isfinite(scale)) fail(path + ": " + mode + ": modal_mass must be > 0");
    for (size_t i = 0; i < ns; ++i) {
      const size_t r = rs[i];
      const double x = num(r, "x_m");
      if (n == 1) {
        mb.x[static_cast<Eigen::Index>(i)] = x;
      } else if (std::abs(x - mb.x[static_cast<Eigen::Index>(i)]) >
                 1e-9 * std::max(1.0, mb.x.cwiseAbs().maxCoeff())) {
        fail(path + ": " + mode + ": x_m must list the same stations as mode 1");
      }
      mb.w(i, j) = num(r, "w") * scale;
      mb.v(i, j) = num(r, "v") * scale;
      mb.theta(i, j) = num(r, "theta") * scale;
      if (slopes) {
        mb.w_slope(i, j) = num(r, "w_slope") * scale;
        mb.v_slope(i, j) = num(r, "v_slope") * scale;
      }
    }
    if (j > 0 && mb.frequencies_hz[j] < mb.frequencies_hz[j - 1])
      fail(path + ": modes must be in ascending frequency");
  }
  try {
    mb.validate();
  } catch (const InputError& e) {
    fail(path + ": " + e.what());
  }
  return mb;
}

/// Rail profiles CSV: x_m,z_left,z_right,y_left,y_right (m), uniform x.
inline RailIrregularity read_irregularity_csv(const std::string& path) {
  const CsvTable t = read_csv(path, "irregularity");
  const std::vector<std::string> need = {"x_m", "z_left", "z_right", "y_left", "y_right"};
  if (t.header != need) fail(path + ": header must be x_m,z_left,z_right,y_left,y_right");
  const Eigen::Index n = static_cast<Eigen::Index>(t.rows.size());
  if (n < 2) fail(path + ": needs at least 2 samples");
  RailIrregularity irr;
  irr.z_left.resize(n);
  irr.z_right.resize(n);
  irr.y_left.resize(n);
  irr.y_right.resize(n);
  Vec x(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto& r = t.rows[static_cast<size_t>(i)];
    const std::string where = path + ": line " + std::to_string(t.line_of_row[static_cast<size_t>(i)]);
    x[i] = to_double(r[0], where + ": x_m");
    irr.z_left[i] = to_double(r[1], where + ": z_left");
    irr.z_right[i] = to_double(r[2], where + ": z_right");
    irr.y_left[i] = to_double(r[3], where + ": y_left");
    irr.y_right[i] = to_double(r[4], where + ": y_right");
  }
  irr.x0 = x[0];
  irr.dx = (x[n - 1] - x[0]) / static_cast<double>(n - 1);
  for (Eigen::Index i = 1; i < n; ++i)
    if (std::abs(x[i] - x[i - 1] - irr.dx) > 1e-6 * irr.dx + 1e-12 * std::abs(x[i]))
      fail(path + ": x_m must be uniformly spaced");
  try {
    irr.validate();
  } catch (const InputError& e) {
    fail(path + ": " + e.what());
  }
  return irr;
}

}  // namespace tblad::bench
