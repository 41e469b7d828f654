#include "sticky/io/trajectory.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <unistd.h>

namespace sticky::io {
namespace {

// a number as %g writes it (1e+05)
std::string Number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> Split(std::string_view line) {
  std::vector<std::string_view> cells;
  size_t start = 0;
  for (;;) {
    const size_t comma = line.find(',', start);
    cells.push_back(Trim(line.substr(start, comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return cells;
}

}  // namespace

Trajectory ParseTrajectoryCsv(const std::string& text, const std::string& name) {
  auto fail = [&](size_t line, const std::string& why) {
    throw InputError(name + ":" + std::to_string(line) + ": " + why);
  };
  std::istringstream in(text);
  std::string line;
  size_t lineno = 0;
  // header: the first non-empty line
  std::vector<std::string_view> header;
  std::string header_line;
  while (std::getline(in, line)) {
    ++lineno;
    if (!Trim(line).empty()) {
      header_line = line;
      header = Split(header_line);
      break;
    }
  }
  if (header.empty()) fail(lineno == 0 ? 1 : lineno, "empty file, expected a header t,x,y,z");
  const size_t header_lineno = lineno;
  int col[4] = {-1, -1, -1, -1};
  const char* names[4] = {"t", "x", "y", "z"};
  for (size_t c = 0; c < header.size(); ++c)
    for (int k = 0; k < 4; ++k)
      if (header[c] == names[k]) {
        if (col[k] >= 0) fail(header_lineno, std::string("column ") + names[k] + " appears twice");
        col[k] = static_cast<int>(c);
      }
  for (int k = 0; k < 4; ++k)
    if (col[k] < 0)
      fail(header_lineno,
           std::string("missing column ") + names[k] + " (the header must contain t,x,y,z)");
  Trajectory tr;
  while (std::getline(in, line)) {
    ++lineno;
    if (Trim(line).empty()) continue;
    const auto cells = Split(line);
    double v[4];
    for (int k = 0; k < 4; ++k) {
      if (static_cast<size_t>(col[k]) >= cells.size())
        fail(lineno, std::string("row has no value for column ") + names[k]);
      const std::string_view cell = cells[static_cast<size_t>(col[k])];
      const char* b = cell.data();
      const char* e = cell.data() + cell.size();
      if (b != e && *b == '+' && b + 1 != e && b[1] != '-') ++b;
      auto [ptr, ec] = std::from_chars(b, e, v[k]);
      if (cell.empty() || ec != std::errc() || ptr != e)
        fail(lineno,
             std::string("column ") + names[k] + ": '" + Excerpt(cell) + "' is not a number");
      if (!std::isfinite(v[k]))
        fail(lineno, std::string("column ") + names[k] + ": value is not finite");
      if (k > 0 && std::abs(v[k]) > kMaxCsvCoordinate)
        fail(lineno, std::string("column ") + names[k] + ": " + Excerpt(cell) +
                         " m is beyond the workspace bound of " + Number(kMaxCsvCoordinate) + " m");
    }
    if (!tr.t.empty() && !(v[0] > tr.t.back()))
      fail(lineno, "time " + Excerpt(cells[static_cast<size_t>(col[0])]) + " does not increase");
    tr.t.push_back(v[0]);
    tr.p.emplace_back(v[1], v[2], v[3]);
  }
  if (tr.t.empty()) fail(lineno, "no data rows after the header");
  return tr;
}

Trajectory ReadTrajectoryCsv(const std::string& path) {
  return ParseTrajectoryCsv(ReadInputFile(path, kMaxCsvBytes, "trajectory CSV"), path);
}

Trajectory Resample(const Trajectory& in, double rate, const std::string& name) {
  if (in.size() < 2 || !(rate > 0)) return in;
  const double dt = 1.0 / rate;
  // the length is checked before anything is allocated: rows far apart would make billions
  const double samples = (in.t.back() - in.t.front()) * rate + 1.0;
  if (!(samples <= static_cast<double>(kMaxSamples))) {
    std::ostringstream os;
    os << name << ": " << in.t.back() - in.t.front() << " s resampled at " << rate << " Hz make "
       << samples << " samples, over the cap of " << kMaxSamples;
    throw InputError(os.str());
  }
  bool uniform = true;
  for (size_t i = 1; i < in.size() && uniform; ++i)
    uniform = std::abs((in.t[i] - in.t[i - 1]) - dt) < 1e-6;
  if (uniform) return in;
  Trajectory out;
  const double t0 = in.t.front(), t1 = in.t.back();
  size_t j = 0;
  for (size_t k = 0;; ++k) {
    const double t = t0 + static_cast<double>(k) * dt;
    if (t > t1 + 1e-9) break;
    while (j + 2 < in.size() && in.t[j + 1] < t) ++j;
    const double span = in.t[j + 1] - in.t[j];
    const double f = std::clamp((t - in.t[j]) / span, 0.0, 1.0);
    out.t.push_back(t);
    out.p.push_back((1.0 - f) * in.p[j] + f * in.p[j + 1]);
  }
  return out;
}

}  // namespace sticky::io
