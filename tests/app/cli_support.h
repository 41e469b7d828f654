// What the end-to-end tests of the sticky-hands program share: running it, the trajectories
// they write (a noisy 3D loop), the predictions file they read back, and the fixture that
// gives each test a fresh folder (tests/app/cli_*_test.cpp).
#pragma once

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <optional>
#include <random>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "run_program.h"
#include "sticky/control/params.h"
#include "sticky/learning/params.h"

namespace sticky::testing {

namespace fs = std::filesystem;
using nlohmann::json;
using Vec = std::array<double, 3>;

// ---------------------------------------------------------------------------------------
// running the program

inline const fs::path kProgram = Program();

/// stdout must be exactly one JSON object on one line.
inline json SummaryOf(const RunResult& r) {
  std::string text = r.out;
  EXPECT_FALSE(text.empty()) << Describe(r);
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1) << "stdout is not one line\n"
                                                           << Describe(r);
  json j;
  try {
    j = json::parse(text);
  } catch (const std::exception& e) {
    ADD_FAILURE() << "stdout is not one JSON document: " << e.what() << "\n" << Describe(r);
    return json::object();
  }
  EXPECT_TRUE(j.is_object()) << Describe(r);
  return j;
}

inline size_t Lines(const std::string& s) {
  return static_cast<size_t>(std::count(s.begin(), s.end(), '\n'));
}

// ---------------------------------------------------------------------------------------
// trajectories

struct Traj {
  std::vector<double> t;
  std::vector<Vec> p;
  size_t size() const { return t.size(); }
};

// a 3D loop with torsion, 10 cm radius, 4 cm z amplitude, 6 s a lap, about (0.18, 0.28, 0.30):
// inside the learner's default cube (centre (0, 0.4, 0.6), side 2 m)
constexpr double kPi = 3.14159265358979323846;
constexpr double kCx = 0.18, kCy = 0.28, kCz = 0.30, kRadius = 0.10, kHeight = 0.04;
constexpr double kPeriod = 6.0;

inline Vec LoopAt(double t) {
  const double w = 2 * kPi / kPeriod;
  return {kCx + kRadius * std::cos(w * t), kCy + kRadius * std::sin(w * t),
          kCz + kHeight * std::sin(2 * w * t + 0.5)};
}

inline double Dist(const Vec& a, const Vec& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                   (a[2] - b[2]) * (a[2] - b[2]));
}

/// Distance from p to the loop (dense sampling).
inline double DistanceToLoop(const Vec& p) {
  double best = 1e9;
  for (int k = 0; k < 3000; ++k) best = std::min(best, Dist(p, LoopAt(kPeriod * k / 3000.0)));
  return best;
}

/// rows samples of the loop at t = t0 + k / rate with Gaussian noise (m per axis).
inline Traj NoisyLoop(size_t rows, double rate, double noise, uint32_t seed, double t0 = 0.0) {
  Traj tr;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  for (size_t k = 0; k < rows; ++k) {
    const double t = t0 + static_cast<double>(k) / rate;
    Vec p = LoopAt(t);
    for (double& c : p) c += noise * n(rng);
    tr.t.push_back(t);
    tr.p.push_back(p);
  }
  return tr;
}

inline std::string CsvText(const Traj& tr) {
  std::string s = "t,x,y,z\n";
  char buf[128];
  for (size_t k = 0; k < tr.size(); ++k) {
    std::snprintf(buf, sizeof buf, "%.6f,%.9f,%.9f,%.9f\n", tr.t[k], tr.p[k][0], tr.p[k][1],
                  tr.p[k][2]);
    s += buf;
  }
  return s;
}

inline std::vector<std::string> SplitLines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) lines.push_back(line);
  return lines;
}

inline std::vector<std::string> SplitCells(const std::string& line) {
  std::vector<std::string> cells;
  size_t start = 0;
  for (;;) {
    const size_t comma = line.find(',', start);
    cells.push_back(
        line.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return cells;
}

inline double Num(const std::string& s) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  EXPECT_TRUE(!s.empty() && end == s.c_str() + s.size()) << "'" << s << "' is not a number";
  return v;
}

/// A t,x,y,z file (header first) as numbers.
inline Traj ParseTxyz(const std::string& text) {
  Traj tr;
  const auto lines = SplitLines(text);
  EXPECT_FALSE(lines.empty());
  if (lines.empty()) return tr;
  EXPECT_EQ(lines[0], "t,x,y,z");
  for (size_t i = 1; i < lines.size(); ++i) {
    const auto c = SplitCells(lines[i]);
    EXPECT_EQ(c.size(), 4u) << "line " << i + 1 << ": " << lines[i];
    if (c.size() != 4) continue;
    tr.t.push_back(Num(c[0]));
    tr.p.push_back({Num(c[1]), Num(c[2]), Num(c[3])});
  }
  return tr;
}

/// Writes the trajectory and returns it as written (rounded as in the file).
inline Traj WriteTraj(const fs::path& path, const Traj& tr) {
  const std::string text = CsvText(tr);
  WriteFile(path, text);
  return ParseTxyz(text);
}

inline bool UniformAt(const Traj& in, double rate) {
  for (size_t i = 1; i < in.size(); ++i)
    if (std::abs((in.t[i] - in.t[i - 1]) - 1.0 / rate) >= 1e-6) return false;
  return true;
}

/// The resampling rule: a file at the learner rate is taken as it is; any other is sampled
/// at t0, t0 + 1/rate, ... up to its last time.
inline size_t ExpectedSamples(const Traj& in, double rate) {
  if (in.size() < 2 || UniformAt(in, rate)) return in.size();
  size_t n = 0;
  while (in.t.front() + static_cast<double>(n) / rate <= in.t.back() + 1e-9) ++n;
  return n;
}

/// The learner's samples: the input linearly interpolated at the learner rate.
inline std::vector<Vec> ResampledTruth(const Traj& in, double rate) {
  if (in.size() < 2 || UniformAt(in, rate)) return in.p;
  std::vector<Vec> out;
  const size_t n = ExpectedSamples(in, rate);
  for (size_t k = 0; k < n; ++k) {
    const double t = in.t.front() + static_cast<double>(k) / rate;
    size_t i = static_cast<size_t>(std::upper_bound(in.t.begin(), in.t.end(), t) - in.t.begin());
    i = std::clamp<size_t>(i == 0 ? 0 : i - 1, 0, in.size() - 2);
    const double f = std::clamp((t - in.t[i]) / (in.t[i + 1] - in.t[i]), 0.0, 1.0);
    Vec p;
    for (int a = 0; a < 3; ++a) p[a] = (1 - f) * in.p[i][a] + f * in.p[i + 1][a];
    out.push_back(p);
  }
  return out;
}

/// Mean error of p_j + h (p_j - p_{j-1}) against p_{j+h}.
inline double ConstantVelocityError(const std::vector<Vec>& s, size_t h) {
  double sum = 0;
  size_t n = 0;
  for (size_t j = 1; j + h < s.size(); ++j) {
    Vec pred;
    for (int a = 0; a < 3; ++a)
      pred[a] = s[j][a] + static_cast<double>(h) * (s[j][a] - s[j - 1][a]);
    sum += Dist(pred, s[j + h]);
    ++n;
  }
  return n ? sum / static_cast<double>(n) : 0.0;
}

// ---------------------------------------------------------------------------------------
// the predictions file

struct PredRow {
  long step = 0;
  double t = 0;
  int h = 0;
  Vec p{};
  int matched = -1;
};

inline constexpr const char* kPredHeader = "step,t,h,x,y,z,matched";

inline std::vector<PredRow> ReadPredictions(const fs::path& path) {
  std::vector<PredRow> rows;
  const auto lines = SplitLines(ReadFile(path));
  EXPECT_FALSE(lines.empty()) << path << " is empty";
  if (lines.empty()) return rows;
  EXPECT_EQ(lines[0], kPredHeader);
  for (size_t i = 1; i < lines.size(); ++i) {
    const auto c = SplitCells(lines[i]);
    EXPECT_EQ(c.size(), 7u) << path << ":" << i + 1 << ": " << lines[i];
    if (c.size() != 7) continue;
    PredRow r;
    r.step = std::lround(Num(c[0]));
    r.t = Num(c[1]);
    r.h = static_cast<int>(std::lround(Num(c[2])));
    r.p = {Num(c[3]), Num(c[4]), Num(c[5])};
    EXPECT_TRUE(c[6] == "0" || c[6] == "1") << path << ":" << i + 1 << ": matched is " << c[6];
    r.matched = c[6] == "1" ? 1 : 0;
    rows.push_back(r);
  }
  return rows;
}

/// Mean |prediction - truth| at horizon h over the steps whose truth is known.
inline double MeanErrorFromPredictions(const std::vector<PredRow>& rows,
                                       const std::vector<Vec>& truth, int h) {
  double sum = 0;
  size_t n = 0;
  for (const auto& r : rows) {
    const size_t target = static_cast<size_t>(r.step) + static_cast<size_t>(r.h);
    if (r.h != h || target >= truth.size()) continue;
    sum += Dist(r.p, truth[target]);
    ++n;
  }
  return n ? sum / static_cast<double>(n) : -1.0;
}

inline std::set<std::string> Keys(const json& obj) {
  std::set<std::string> k;
  if (!obj.is_object()) return k;
  for (auto it = obj.begin(); it != obj.end(); ++it) k.insert(it.key());
  return k;
}

// ---------------------------------------------------------------------------------------
// the fixture: a fresh folder per test

class Cli : public ProgramTest {
 protected:
  Cli() : ProgramTest("sticky_cli_") {}
  RunResult Sticky(const std::vector<std::string>& args) const { return RunProgram(io_, args); }

  /// Runs learn on input with extra args; asserts exit 0 and returns the summary.
  json Learn(const std::string& input, std::vector<std::string> extra = {}) const {
    std::vector<std::string> args = {"learn", "--input", input};
    args.insert(args.end(), extra.begin(), extra.end());
    const RunResult r = Sticky(args);
    EXPECT_EQ(r.rc, 0) << Describe(r);
    if (r.rc != 0) return json::object();
    return SummaryOf(r);
  }

  /// Names of files in the test folder that look like temporary files.
  std::vector<std::string> Leftovers() const {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(dir_)) {
      const std::string n = e.path().filename().string();
      if (n.find(".tmp") != std::string::npos || n.find("~") != std::string::npos) out.push_back(n);
    }
    return out;
  }
};

/// text contains the number n as a whole token after position from.
inline bool MentionsNumber(const std::string& text, size_t from, long n) {
  const std::regex re("(^|[^0-9.])" + std::to_string(n) + "([^0-9.]|$)");
  return from <= text.size() && std::regex_search(text.substr(from), re);
}

inline bool ContainsAnyCaseless(std::string text, const std::vector<std::string>& words) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  for (auto w : words) {
    std::transform(w.begin(), w.end(), w.begin(), [](unsigned char c) { return std::tolower(c); });
    if (text.find(w) != std::string::npos) return true;
  }
  return false;
}

}  // namespace sticky::testing
