// End-to-end tests of the sticky-hands program: each test writes its input files into a
// temporary folder of its own, runs STICKY_BIN_DIR/sticky-hands with stdout and stderr
// redirected to files, and checks the exit code, the JSON summary and the files written.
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

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using Vec = std::array<double, 3>;

// ---------------------------------------------------------------------------------------
// running the program

using sticky_test::Describe;
using sticky_test::ReadFile;
using sticky_test::RunProgram;
using sticky_test::RunResult;
using sticky_test::WriteFile;
const fs::path kProgram = sticky_test::Program();

/// stdout must be exactly one JSON object on one line.
json SummaryOf(const RunResult& r) {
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

size_t Lines(const std::string& s) {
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

Vec LoopAt(double t) {
  const double w = 2 * kPi / kPeriod;
  return {kCx + kRadius * std::cos(w * t), kCy + kRadius * std::sin(w * t),
          kCz + kHeight * std::sin(2 * w * t + 0.5)};
}

double Dist(const Vec& a, const Vec& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                   (a[2] - b[2]) * (a[2] - b[2]));
}

/// Distance from p to the loop (dense sampling).
double DistanceToLoop(const Vec& p) {
  double best = 1e9;
  for (int k = 0; k < 3000; ++k) best = std::min(best, Dist(p, LoopAt(kPeriod * k / 3000.0)));
  return best;
}

/// rows samples of the loop at t = t0 + k / rate with Gaussian noise (m per axis).
Traj NoisyLoop(size_t rows, double rate, double noise, uint32_t seed, double t0 = 0.0) {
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

std::string CsvText(const Traj& tr) {
  std::string s = "t,x,y,z\n";
  char buf[128];
  for (size_t k = 0; k < tr.size(); ++k) {
    std::snprintf(buf, sizeof buf, "%.6f,%.9f,%.9f,%.9f\n", tr.t[k], tr.p[k][0], tr.p[k][1],
                  tr.p[k][2]);
    s += buf;
  }
  return s;
}

std::vector<std::string> SplitLines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) lines.push_back(line);
  return lines;
}

std::vector<std::string> SplitCells(const std::string& line) {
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

double Num(const std::string& s) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  EXPECT_TRUE(!s.empty() && end == s.c_str() + s.size()) << "'" << s << "' is not a number";
  return v;
}

/// A t,x,y,z file (header first) as numbers.
Traj ParseTxyz(const std::string& text) {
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
Traj WriteTraj(const fs::path& path, const Traj& tr) {
  const std::string text = CsvText(tr);
  WriteFile(path, text);
  return ParseTxyz(text);
}

bool UniformAt(const Traj& in, double rate) {
  for (size_t i = 1; i < in.size(); ++i)
    if (std::abs((in.t[i] - in.t[i - 1]) - 1.0 / rate) >= 1e-6) return false;
  return true;
}

/// The resampling rule: a file at the learner rate is taken as it is; any other is sampled
/// at t0, t0 + 1/rate, ... up to its last time.
size_t ExpectedSamples(const Traj& in, double rate) {
  if (in.size() < 2 || UniformAt(in, rate)) return in.size();
  size_t n = 0;
  while (in.t.front() + static_cast<double>(n) / rate <= in.t.back() + 1e-9) ++n;
  return n;
}

/// The learner's samples: the input linearly interpolated at the learner rate.
std::vector<Vec> ResampledTruth(const Traj& in, double rate) {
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
double ConstantVelocityError(const std::vector<Vec>& s, size_t h) {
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

const char* const kPredHeader = "step,t,h,x,y,z,matched";

std::vector<PredRow> ReadPredictions(const fs::path& path) {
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
double MeanErrorFromPredictions(const std::vector<PredRow>& rows, const std::vector<Vec>& truth,
                                int h) {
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

std::set<std::string> Keys(const json& obj) {
  std::set<std::string> k;
  if (!obj.is_object()) return k;
  for (auto it = obj.begin(); it != obj.end(); ++it) k.insert(it.key());
  return k;
}

// ---------------------------------------------------------------------------------------
// the fixture: a fresh folder per test

class Cli : public sticky_test::ProgramTest {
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

using sticky_test::ExpectOneLineError;

/// text contains the number n as a whole token after position from.
bool MentionsNumber(const std::string& text, size_t from, long n) {
  const std::regex re("(^|[^0-9.])" + std::to_string(n) + "([^0-9.]|$)");
  return from <= text.size() && std::regex_search(text.substr(from), re);
}

bool ContainsAnyCaseless(std::string text, const std::vector<std::string>& words) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  for (auto w : words) {
    std::transform(w.begin(), w.end(), w.begin(), [](unsigned char c) { return std::tolower(c); });
    if (text.find(w) != std::string::npos) return true;
  }
  return false;
}

// =======================================================================================
// the JSON summary

TEST_F(Cli, SummaryIsOneJsonObjectWithTheDocumentedKeysAndTypes) {
  WriteTraj(P("loop.csv"), NoisyLoop(600, 10.0, 0.002, 1));
  const RunResult r = Sticky({"learn", "--input", P("loop.csv")});
  ASSERT_EQ(r.rc, 0) << Describe(r);
  const json j = SummaryOf(r);
  for (const char* key :
       {"samples", "prototypes", "matched_fraction", "us_per_sample", "memory_bytes", "error_m"})
    EXPECT_TRUE(j.contains(key)) << "missing key " << key << " in " << j.dump();
  ASSERT_TRUE(j["samples"].is_number_integer()) << j.dump();
  EXPECT_EQ(j["samples"].get<long>(), 600);
  ASSERT_TRUE(j["prototypes"].is_number_integer()) << j.dump();
  EXPECT_GT(j["prototypes"].get<long>(), 0);
  EXPECT_LE(j["prototypes"].get<long>(), 600);
  ASSERT_TRUE(j["matched_fraction"].is_number()) << j.dump();
  EXPECT_GE(j["matched_fraction"].get<double>(), 0.0);
  EXPECT_LE(j["matched_fraction"].get<double>(), 1.0);
  ASSERT_TRUE(j["us_per_sample"].is_object()) << j.dump();
  EXPECT_EQ(Keys(j["us_per_sample"]), (std::set<std::string>{"median", "p99"}));
  ASSERT_TRUE(j["us_per_sample"]["median"].is_number());
  ASSERT_TRUE(j["us_per_sample"]["p99"].is_number());
  EXPECT_GE(j["us_per_sample"]["median"].get<double>(), 0.0);
  EXPECT_LE(j["us_per_sample"]["median"].get<double>(), j["us_per_sample"]["p99"].get<double>());
  ASSERT_TRUE(j["memory_bytes"].is_number_integer()) << j.dump();
  EXPECT_GT(j["memory_bytes"].get<long>(), 0);
  ASSERT_TRUE(j["error_m"].is_object()) << j.dump();
  EXPECT_EQ(Keys(j["error_m"]), (std::set<std::string>{"1", "5", "10"}));
  for (const auto& [k, v] : j["error_m"].items()) {
    ASSERT_TRUE(v.is_number()) << k;
    EXPECT_GT(v.get<double>(), 0.0) << k;
    EXPECT_LT(v.get<double>(), 1.0) << k;  // metres, on a 10 cm loop
  }
  // the errors grow with the horizon
  EXPECT_LT(j["error_m"]["1"].get<double>(), j["error_m"]["10"].get<double>());
  // the human-readable messages stay on stderr
  EXPECT_EQ(r.err.find("\"samples\""), std::string::npos) << r.err;
}

TEST_F(Cli, SamplesCountTheRowsResampledFrom100HzTo10Hz) {
  // 3000 rows at 100 Hz: t = 0 .. 29.99, so samples at 0, 0.1, .., 29.9
  const Traj a = WriteTraj(P("a.csv"), NoisyLoop(3000, 100.0, 0.001, 2));
  ASSERT_EQ(ExpectedSamples(a, 10.0), 300u);
  EXPECT_EQ(Learn(P("a.csv"))["samples"], 300);
  // 3001 rows: t = 0 .. 30.00, the last sample at 30.0 too
  const Traj b = WriteTraj(P("b.csv"), NoisyLoop(3001, 100.0, 0.001, 2));
  ASSERT_EQ(ExpectedSamples(b, 10.0), 301u);
  const json jb = Learn(P("b.csv"), {"--horizon", "1", "--predictions", P("pb.csv")});
  EXPECT_EQ(jb["samples"], 301);
  // the prediction after step k is for the sample at t = (k + 1) / 10
  const auto rows = ReadPredictions(P("pb.csv"));
  ASSERT_EQ(rows.size(), 301u);
  for (size_t k = 0; k < rows.size(); ++k) {
    EXPECT_EQ(rows[k].step, static_cast<long>(k));
    EXPECT_NEAR(rows[k].t, static_cast<double>(k + 1) / 10.0, 1e-6) << "row " << k;
  }
}

TEST_F(Cli, SamplesFollowTheResamplingRuleForOtherRates) {
  struct Case {
    const char* what;
    Traj in;
    double rate;
    size_t expected;
  };
  std::vector<Case> cases;
  cases.push_back({"30 Hz input, 10 s", NoisyLoop(301, 30.0, 0.001, 3), 10.0, 101});
  cases.push_back({"10 Hz input at --rate 20", NoisyLoop(300, 10.0, 0.001, 4), 20.0, 599});
  cases.push_back(
      {"10 Hz input starting at t = 5 s", NoisyLoop(300, 10.0, 0.001, 5, 5.0), 10.0, 300});
  Traj gap = NoisyLoop(100, 10.0, 0.001, 6);
  gap.t.erase(gap.t.begin() + 37);
  gap.p.erase(gap.p.begin() + 37);
  cases.push_back({"10 Hz input with one row missing", gap, 10.0, 100});
  cases.push_back({"a single row", NoisyLoop(1, 10.0, 0.0, 7), 10.0, 1});
  int n = 0;
  for (const auto& c : cases) {
    SCOPED_TRACE(c.what);
    const std::string path = P("in" + std::to_string(++n) + ".csv");
    const Traj written = WriteTraj(path, c.in);
    ASSERT_EQ(ExpectedSamples(written, c.rate), c.expected);
    char rate[32];
    std::snprintf(rate, sizeof rate, "%g", c.rate);
    EXPECT_EQ(Learn(path, {"--rate", rate})["samples"], c.expected);
  }
}

TEST_F(Cli, ErrorIsTheMeanDistanceOfThePredictionsToTheResampledInput) {
  // 100 Hz input at 10 Hz, and an input with jittered times at 20 Hz: both interpolated
  Traj jitter = NoisyLoop(400, 10.0, 0.002, 9);
  std::mt19937 rng(10);
  std::uniform_real_distribution<double> u(-0.03, 0.03);
  for (size_t k = 1; k < jitter.size(); ++k) jitter.t[k] += u(rng);
  struct Case {
    const char* what;
    Traj in;
    const char* rate;
  } cases[] = {{"100 Hz input", NoisyLoop(2000, 100.0, 0.002, 8), "10"},
               {"jittered 10 Hz input at 20 Hz", jitter, "20"}};
  int n = 0;
  for (const auto& c : cases) {
    SCOPED_TRACE(c.what);
    const std::string in = P("in" + std::to_string(++n) + ".csv");
    const std::string pred = P("pred" + std::to_string(n) + ".csv");
    const Traj written = WriteTraj(in, c.in);
    const json j = Learn(in, {"--rate", c.rate, "--predictions", pred});
    const auto truth = ResampledTruth(written, std::atof(c.rate));
    ASSERT_EQ(j["samples"], truth.size());
    const auto rows = ReadPredictions(pred);
    ASSERT_EQ(rows.size(), truth.size() * 10);
    for (int h : {1, 5, 10}) {
      SCOPED_TRACE("h = " + std::to_string(h));
      const double expected = MeanErrorFromPredictions(rows, truth, h);
      ASSERT_TRUE(j["error_m"].contains(std::to_string(h))) << j.dump();
      EXPECT_NEAR(j["error_m"][std::to_string(h)].get<double>(), expected, 1e-6 + 1e-6 * expected);
    }
  }
}

TEST_F(Cli, ErrorKeysOnlyForHorizonsUpToH) {
  WriteTraj(P("loop.csv"), NoisyLoop(200, 10.0, 0.002, 11));
  for (int h : {1, 3, 5, 9, 10, 25}) {
    SCOPED_TRACE("--horizon " + std::to_string(h));
    std::set<std::string> expected;
    for (int k : {1, 5, 10})
      if (k <= h) expected.insert(std::to_string(k));
    const json j = Learn(P("loop.csv"), {"--horizon", std::to_string(h)});
    EXPECT_EQ(Keys(j["error_m"]), expected) << j.dump();
  }
}

TEST_F(Cli, ErrorKeysOnlyWhereTheTruthIsKnown) {
  // 8 samples: truth 5 samples ahead exists after steps 0..2, 10 ahead never
  WriteTraj(P("short.csv"), NoisyLoop(8, 10.0, 0.002, 12));
  json j = Learn(P("short.csv"));
  EXPECT_EQ(j["samples"], 8);
  EXPECT_EQ(Keys(j["error_m"]), (std::set<std::string>{"1", "5"})) << j.dump();
  WriteTraj(P("one.csv"), NoisyLoop(1, 10.0, 0.002, 12));
  j = Learn(P("one.csv"));
  EXPECT_EQ(j["samples"], 1);
  EXPECT_TRUE(j["error_m"].is_object() && j["error_m"].empty()) << j.dump();
}

// =======================================================================================
// the predictions file

TEST_F(Cli, PredictionsHaveOneRowPerStepAndHorizon) {
  const double t0 = 2.5;
  WriteTraj(P("loop.csv"), NoisyLoop(250, 10.0, 0.002, 13, t0));
  const json j = Learn(P("loop.csv"), {"--horizon", "7", "--predictions", P("pred.csv")});
  ASSERT_EQ(j["samples"], 250);
  const std::string text = ReadFile(P("pred.csv"));
  ASSERT_EQ(text.substr(0, text.find('\n')), kPredHeader);
  const auto rows = ReadPredictions(P("pred.csv"));
  ASSERT_EQ(rows.size(), 250u * 7u);
  EXPECT_EQ(Lines(text), 250u * 7u + 1u);
  for (size_t i = 0; i < rows.size(); ++i) {
    const auto& r = rows[i];
    ASSERT_EQ(r.step, static_cast<long>(i / 7)) << "row " << i;
    ASSERT_EQ(r.h, static_cast<int>(i % 7) + 1) << "row " << i;
    EXPECT_NEAR(r.t, t0 + static_cast<double>(r.step + r.h) / 10.0, 1e-6) << "row " << i;
    EXPECT_TRUE(r.matched == 0 || r.matched == 1);
    for (double c : r.p) EXPECT_TRUE(std::isfinite(c)) << "row " << i;
  }
  EXPECT_EQ(Leftovers(), std::vector<std::string>{});
}

/// Steps before which no prototype can be in memory: a prototype needs 3 samples, the
/// smoothing buffer `smoothing` prototypes, and the delay buffer holds `delay` more.
long FirstPossibleMatch(int delay, int smoothing) {
  return delay + smoothing;
}

TEST_F(Cli, PredictionsMatchOnlyOnceTheDelayBufferPassesPrototypesOn) {
  WriteTraj(P("loop.csv"), NoisyLoop(600, 10.0, 0.002, 14));
  const json j = Learn(P("loop.csv"), {"--predictions", P("pred.csv")});
  const auto rows = ReadPredictions(P("pred.csv"));
  ASSERT_EQ(rows.size(), 6000u);
  const sticky::learning::LearnerParams defaults;
  const long first = FirstPossibleMatch(defaults.delay, defaults.smoothing);
  size_t early = 0, early_matched = 0, late = 0, late_matched = 0, h1_matched = 0;
  for (const auto& r : rows) {
    if (r.step < first) {
      ++early;
      early_matched += static_cast<size_t>(r.matched);
    }
    if (r.step >= 120) {  // two laps learned and passed on
      ++late;
      late_matched += static_cast<size_t>(r.matched);
    }
    if (r.h == 1) h1_matched += static_cast<size_t>(r.matched);
  }
  EXPECT_GT(early, 0u);
  EXPECT_EQ(early_matched, 0u) << "rows before step " << first << " used a prototype";
  ASSERT_GT(late, 0u);
  EXPECT_GE(static_cast<double>(late_matched) / static_cast<double>(late), 0.9)
      << late_matched << " of " << late << " rows after step 120 matched";
  // matched_fraction counts the one-step predictions that matched
  EXPECT_NEAR(j["matched_fraction"].get<double>(), static_cast<double>(h1_matched) / 600.0, 1e-12);
}

TEST_F(Cli, PredictionsMatchEarlierWithAShorterDelay) {
  WriteTraj(P("loop.csv"), NoisyLoop(300, 10.0, 0.002, 15));
  Learn(P("loop.csv"), {"--set", "delay=10", "--predictions", P("pred.csv")});
  const auto rows = ReadPredictions(P("pred.csv"));
  ASSERT_EQ(rows.size(), 3000u);
  const long first = FirstPossibleMatch(10, sticky::learning::LearnerParams{}.smoothing);
  long first_matched = -1;
  for (const auto& r : rows)
    if (r.matched == 1) {
      first_matched = r.step;
      break;
    }
  EXPECT_GE(first_matched, first);
  // with the default delay of 50 nothing could match before step 55
  EXPECT_LT(first_matched, 50) << "the delay parameter did not take effect";
  EXPECT_NE(first_matched, -1);
}

TEST_F(Cli, LearnedNoisyLoopPredictsWellBelowConstantVelocity) {
  const Traj in = WriteTraj(P("loop.csv"), NoisyLoop(600, 10.0, 0.002, 16));
  const json j = Learn(P("loop.csv"));
  const double cv10 = ConstantVelocityError(in.p, 10);
  ASSERT_GT(cv10, 0.05);  // a 10 cm loop: constant velocity is far off one second ahead
  const double e10 = j["error_m"]["10"].get<double>();
  EXPECT_LT(e10, 0.5 * cv10) << "error 1 s ahead " << e10 << " m, constant velocity " << cv10;
  EXPECT_LT(j["error_m"]["5"].get<double>(), ConstantVelocityError(in.p, 5));
}

// =======================================================================================
// --generate

TEST_F(Cli, GenerateWritesSecondsTimesRateRowsAfterTheInput) {
  const Traj in = WriteTraj(P("loop.csv"), NoisyLoop(600, 10.0, 0.002, 17));
  Learn(P("loop.csv"), {"--generate", "10", "--generated", P("gen.csv")});
  const std::string text = ReadFile(P("gen.csv"));
  ASSERT_EQ(text.substr(0, text.find('\n')), "t,x,y,z");
  const Traj gen = ParseTxyz(text);
  ASSERT_EQ(gen.size(), 100u);
  EXPECT_NEAR(gen.t.front(), in.t.back() + 0.1, 1e-6);
  for (size_t k = 1; k < gen.size(); ++k) {
    EXPECT_GT(gen.t[k], gen.t[k - 1]) << "row " << k;
    EXPECT_NEAR(gen.t[k] - gen.t[k - 1], 0.1, 1e-5) << "row " << k;
  }
  // fed its own predictions, the learner keeps to the loop it learned
  double worst = 0;
  for (size_t k = gen.size() / 2; k < gen.size(); ++k)
    worst = std::max(worst, DistanceToLoop(gen.p[k]));
  EXPECT_LT(worst, 0.03) << "generated samples wander " << worst << " m from the loop";
  EXPECT_EQ(Leftovers(), std::vector<std::string>{});
}

TEST_F(Cli, GenerateCountsAtTheLearnerRate) {
  WriteTraj(P("loop.csv"), NoisyLoop(400, 10.0, 0.002, 18));
  Learn(P("loop.csv"), {"--rate", "20", "--generate", "2.5", "--generated", P("gen.csv")});
  const Traj gen = ParseTxyz(ReadFile(P("gen.csv")));
  ASSERT_EQ(gen.size(), 50u);
  for (size_t k = 1; k < gen.size(); ++k) EXPECT_NEAR(gen.t[k] - gen.t[k - 1], 0.05, 1e-5);
  Learn(P("loop.csv"), {"--generate", "0", "--generated", P("gen0.csv")});
  EXPECT_EQ(ReadFile(P("gen0.csv")), "t,x,y,z\n");
}

// =======================================================================================
// determinism

TEST_F(Cli, SameInputGivesByteIdenticalFiles) {
  WriteTraj(P("loop.csv"), NoisyLoop(2500, 100.0, 0.003, 19));
  json j[2];
  for (int k = 0; k < 2; ++k) {
    const std::string s = std::to_string(k);
    j[k] = Learn(P("loop.csv"), {"--predictions", P("pred" + s + ".csv"), "--generate", "8",
                                 "--generated", P("gen" + s + ".csv")});
  }
  const std::string p0 = ReadFile(P("pred0.csv")), g0 = ReadFile(P("gen0.csv"));
  ASSERT_GT(p0.size(), 1000u);
  ASSERT_EQ(Lines(g0), 81u);
  EXPECT_TRUE(p0 == ReadFile(P("pred1.csv"))) << "predictions differ between two runs";
  EXPECT_TRUE(g0 == ReadFile(P("gen1.csv"))) << "generated files differ between two runs";
  // the summaries too, but for the timings
  j[0].erase("us_per_sample");
  j[1].erase("us_per_sample");
  EXPECT_EQ(j[0], j[1]);
}

// =======================================================================================
// memory

TEST_F(Cli, SavedMemoryLetsASecondFileMatchFromItsFirstSamples) {
  WriteTraj(P("first.csv"), NoisyLoop(300, 10.0, 0.002, 20));
  WriteTraj(P("second.csv"), NoisyLoop(300, 10.0, 0.002, 21, 30.0));
  const json ja = Learn(P("first.csv"), {"--save-memory", P("mem.bin")});
  ASSERT_TRUE(fs::exists(P("mem.bin")));
  EXPECT_GT(fs::file_size(P("mem.bin")), 0u);
  EXPECT_EQ(Leftovers(), std::vector<std::string>{});
  const json loaded =
      Learn(P("second.csv"), {"--load-memory", P("mem.bin"), "--predictions", P("loaded.csv")});
  const json fresh = Learn(P("second.csv"), {"--predictions", P("fresh.csv")});
  EXPECT_GT(loaded["prototypes"].get<long>(), 0);
  EXPECT_GE(loaded["prototypes"].get<long>(), ja["prototypes"].get<long>() / 2);
  const auto lrows = ReadPredictions(P("loaded.csv"));
  const auto frows = ReadPredictions(P("fresh.csv"));
  ASSERT_EQ(lrows.size(), 3000u);
  ASSERT_EQ(frows.size(), 3000u);
  // loaded: the one-step predictions of the first 5 steps use stored prototypes
  for (const auto& r : lrows)
    if (r.step < 5 && r.h == 1) {
      EXPECT_EQ(r.matched, 1) << "step " << r.step;
    }
  // fresh: nothing before the delay buffer passes prototypes on
  for (const auto& r : frows)
    if (r.step < 50) {
      EXPECT_EQ(r.matched, 0) << "step " << r.step;
    }
  EXPECT_GT(loaded["matched_fraction"].get<double>(),
            fresh["matched_fraction"].get<double>() + 0.1);
  EXPECT_LT(loaded["error_m"]["10"].get<double>(), fresh["error_m"]["10"].get<double>());
}

TEST_F(Cli, LoadedRunContinuesExactlyLikeAnUninterruptedOne) {
  const Traj all = NoisyLoop(600, 10.0, 0.002, 22);
  Traj a, b;
  a.t.assign(all.t.begin(), all.t.begin() + 300);
  a.p.assign(all.p.begin(), all.p.begin() + 300);
  b.t.assign(all.t.begin() + 300, all.t.end());
  b.p.assign(all.p.begin() + 300, all.p.end());
  WriteTraj(P("all.csv"), all);
  WriteTraj(P("a.csv"), a);
  WriteTraj(P("b.csv"), b);
  const json jall = Learn(P("all.csv"), {"--predictions", P("pall.csv")});
  Learn(P("a.csv"), {"--save-memory", P("mem.bin")});
  const json jb = Learn(P("b.csv"), {"--load-memory", P("mem.bin"), "--predictions", P("pb.csv")});
  EXPECT_EQ(jb["samples"], 300);
  EXPECT_EQ(jb["prototypes"], jall["prototypes"]);
  // the rows after step 300 of the whole run are the rows of the continued run (t, h, x, y,
  // z, matched: all but the step number)
  const auto whole = SplitLines(ReadFile(P("pall.csv")));
  const auto cont = SplitLines(ReadFile(P("pb.csv")));
  ASSERT_EQ(whole.size(), 6001u);
  ASSERT_EQ(cont.size(), 3001u);
  auto tail = [](const std::string& line) { return line.substr(line.find(',')); };
  size_t differ = 0;
  for (size_t i = 1; i < cont.size(); ++i)
    if (tail(cont[i]) != tail(whole[3000 + i]) && ++differ <= 5)
      ADD_FAILURE() << "continued: " << cont[i] << "\nwhole:     " << whole[3000 + i];
  EXPECT_EQ(differ, 0u);
}

TEST_F(Cli, LoadedMemoryAcceptsNonStructuralParameters) {
  WriteTraj(P("loop.csv"), NoisyLoop(200, 10.0, 0.002, 23));
  Learn(P("loop.csv"), {"--save-memory", P("mem.bin")});
  const json j = Learn(
      P("loop.csv"), {"--load-memory", P("mem.bin"), "--set", "gp=0.01", "--set", "variant=paper"});
  EXPECT_EQ(j["samples"], 200);
  EXPECT_GT(j["prototypes"].get<long>(), 0);
}

TEST_F(Cli, StructuralParameterChangeOnLoadedMemoryIsRefused) {
  WriteTraj(P("loop.csv"), NoisyLoop(200, 10.0, 0.002, 24));
  Learn(P("loop.csv"), {"--save-memory", P("mem.bin")});
  const std::string mem = ReadFile(P("mem.bin"));
  WriteFile(P("old_pred.csv"), "earlier predictions\n");
  for (const char* set : {"grid=40", "voxel=0.05", "delay=10", "smoothing=3"}) {
    SCOPED_TRACE(set);
    const std::string name = std::string(set).substr(0, std::string(set).find('='));
    const RunResult r = Sticky({"learn", "--input", P("loop.csv"), "--load-memory", P("mem.bin"),
                                "--set", set, "--predictions", P("old_pred.csv"), "--generate", "1",
                                "--generated", P("gen.csv"), "--save-memory", P("mem2.bin")});
    ExpectOneLineError(r, {name});
    EXPECT_EQ(ReadFile(P("old_pred.csv")), "earlier predictions\n");
    EXPECT_FALSE(fs::exists(P("gen.csv")));
    EXPECT_FALSE(fs::exists(P("mem2.bin")));
    EXPECT_EQ(ReadFile(P("mem.bin")), mem);
    EXPECT_EQ(Leftovers(), std::vector<std::string>{});
  }
}

struct MemoryDamage {
  const char* name;
  std::function<std::string(const std::string&, const std::string&)> damage;  // (memory, csv)
};

void PrintTo(const MemoryDamage& d, std::ostream* os) {
  *os << d.name;
}

class CorruptMemory : public Cli, public ::testing::WithParamInterface<MemoryDamage> {};

TEST_P(CorruptMemory, IsRefusedAndNothingIsWritten) {
  WriteTraj(P("loop.csv"), NoisyLoop(200, 10.0, 0.002, 25));
  Learn(P("loop.csv"), {"--save-memory", P("good.bin")});
  const std::string good = ReadFile(P("good.bin"));
  ASSERT_GT(good.size(), 100u);
  const std::string bad = GetParam().damage(good, ReadFile(P("loop.csv")));
  ASSERT_NE(bad, good);
  WriteFile(P("bad.bin"), bad);
  WriteFile(P("old_pred.csv"), "earlier predictions\n");
  // saving over the damaged file itself, too: it must stay as it was
  for (const std::string& save : {P("new.bin"), P("bad.bin")}) {
    SCOPED_TRACE("--save-memory " + save);
    const RunResult r = Sticky({"learn", "--input", P("loop.csv"), "--load-memory", P("bad.bin"),
                                "--predictions", P("old_pred.csv"), "--generate", "1",
                                "--generated", P("gen.csv"), "--save-memory", save});
    ExpectOneLineError(r, {P("bad.bin")});
    EXPECT_EQ(ReadFile(P("old_pred.csv")), "earlier predictions\n");
    EXPECT_FALSE(fs::exists(P("gen.csv")));
    EXPECT_FALSE(fs::exists(P("new.bin")));
    EXPECT_TRUE(ReadFile(P("bad.bin")) == bad);
    EXPECT_EQ(Leftovers(), std::vector<std::string>{});
  }
}

std::string Flip(std::string s, size_t pos, unsigned char mask = 0x01) {
  s[pos] = static_cast<char>(static_cast<unsigned char>(s[pos]) ^ mask);
  return s;
}

INSTANTIATE_TEST_SUITE_P(
    Damage, CorruptMemory,
    ::testing::Values(
        MemoryDamage{
            "FlippedByteInTheMiddle",
            [](const std::string& m, const std::string&) { return Flip(m, m.size() / 2); }},
        MemoryDamage{"FlippedFirstByte",
                     [](const std::string& m, const std::string&) { return Flip(m, 0); }},
        MemoryDamage{"FlippedByteNearTheStart",
                     [](const std::string& m, const std::string&) { return Flip(m, 9, 0x80); }},
        MemoryDamage{"FlippedLastByte", [](const std::string& m,
                                           const std::string&) { return Flip(m, m.size() - 1); }},
        MemoryDamage{
            "TruncatedByTenBytes",
            [](const std::string& m, const std::string&) { return m.substr(0, m.size() - 10); }},
        MemoryDamage{
            "TruncatedToHalf",
            [](const std::string& m, const std::string&) { return m.substr(0, m.size() / 2); }},
        MemoryDamage{"TruncatedToTenBytes",
                     [](const std::string& m, const std::string&) { return m.substr(0, 10); }},
        MemoryDamage{"Empty", [](const std::string&, const std::string&) { return std::string(); }},
        MemoryDamage{"TrailingByte",
                     [](const std::string& m, const std::string&) { return m + "x"; }},
        MemoryDamage{"ForeignFileACsv",
                     [](const std::string&, const std::string& csv) { return csv; }},
        MemoryDamage{
            "ForeignFileZeros",
            [](const std::string& m, const std::string&) { return std::string(m.size(), '\0'); }}),
    [](const ::testing::TestParamInfo<MemoryDamage>& i) { return std::string(i.param.name); });

TEST_F(Cli, MissingMemoryFileIsRefused) {
  WriteTraj(P("loop.csv"), NoisyLoop(100, 10.0, 0.002, 26));
  const RunResult r = Sticky({"learn", "--input", P("loop.csv"), "--load-memory", P("none.bin"),
                              "--predictions", P("pred.csv")});
  ExpectOneLineError(r, {P("none.bin")});
  EXPECT_FALSE(fs::exists(P("pred.csv")));
}

// =======================================================================================
// parameters

TEST_F(Cli, PaperVariantRunsAndDiffersFromTheDefault) {
  WriteTraj(P("loop.csv"), NoisyLoop(300, 10.0, 0.002, 27));
  const json paper =
      Learn(P("loop.csv"), {"--set", "variant=paper", "--predictions", P("paper.csv")});
  EXPECT_EQ(paper["samples"], 300);
  EXPECT_GT(paper["prototypes"].get<long>(), 0);
  if (paper.contains("variant")) {
    EXPECT_EQ(paper["variant"], "paper");
  }
  Learn(P("loop.csv"), {"--predictions", P("improved.csv")});
  EXPECT_NE(ReadFile(P("paper.csv")), ReadFile(P("improved.csv")));
  // the same through a TOML params file
  WriteFile(P("paper.toml"), "# the paper as written\nvariant = \"paper\"\n");
  Learn(P("loop.csv"), {"--params", P("paper.toml"), "--predictions", P("paper_toml.csv")});
  EXPECT_TRUE(ReadFile(P("paper_toml.csv")) == ReadFile(P("paper.csv")));
}

TEST_F(Cli, VariantPresetAppliesFirstWhateverTheOrder) {
  WriteTraj(P("loop.csv"), NoisyLoop(300, 10.0, 0.002, 28));
  Learn(P("loop.csv"), {"--set", "gd=0.05", "--set", "variant=paper", "--predictions", P("a.csv")});
  Learn(P("loop.csv"), {"--set", "variant=paper", "--set", "gd=0.05", "--predictions", P("b.csv")});
  Learn(P("loop.csv"), {"--set", "variant=paper", "--predictions", P("c.csv")});
  EXPECT_TRUE(ReadFile(P("a.csv")) == ReadFile(P("b.csv")));
  EXPECT_FALSE(ReadFile(P("a.csv")) == ReadFile(P("c.csv"))) << "gd=0.05 had no effect";
}

TEST_F(Cli, BadOptionsAreUsageErrorsWithCodeTwo) {
  WriteTraj(P("loop.csv"), NoisyLoop(100, 10.0, 0.002, 29));
  for (const std::vector<std::string>& extra : {std::vector<std::string>{"--horizon", "0"},
                                                {"--rate", "0"},
                                                {"--generate", "5"},
                                                {"--generated", P("gen.csv")},
                                                {"--no-such-option"}}) {
    std::vector<std::string> args = {"learn", "--input", P("loop.csv"), "--predictions",
                                     P("pred.csv")};
    args.insert(args.end(), extra.begin(), extra.end());
    SCOPED_TRACE(extra.front());
    const RunResult r = Sticky(args);
    EXPECT_EQ(r.rc, 2) << Describe(r);
    EXPECT_TRUE(r.out.empty()) << Describe(r);
    EXPECT_FALSE(r.err.empty());
    EXPECT_FALSE(fs::exists(P("pred.csv")));
    EXPECT_FALSE(fs::exists(P("gen.csv")));
  }
  const RunResult r = Sticky({"learn"});
  EXPECT_EQ(r.rc, 2) << Describe(r);
}

// =======================================================================================
// bad input files

// line numbers count the header as line 1: data row k (lines[k]) is on line k + 1
struct BadInput {
  const char* name;
  // the file's text from the valid lines (header first); nullopt: no file at all
  std::function<std::optional<std::string>(std::vector<std::string>)> make;
  long line;                        // the line to name, 0: none
  std::vector<std::string> any_of;  // the problem, one of these words
};

std::string Join(const std::vector<std::string>& lines) {
  std::string s;
  for (const auto& l : lines) s += l + "\n";
  return s;
}

/// Replaces cell `col` (0 t, 1 x, 2 y, 3 z) of data row `row` (1-based, line row + 1).
std::vector<std::string> SetCell(std::vector<std::string> lines, size_t row, size_t col,
                                 const std::string& value) {
  auto c = SplitCells(lines[row]);
  c[col] = value;
  std::string s;
  for (size_t i = 0; i < c.size(); ++i) s += (i ? "," : "") + c[i];
  lines[row] = s;
  return lines;
}

void PrintTo(const BadInput& b, std::ostream* os) {
  *os << b.name;
}

class BadInputFile : public Cli, public ::testing::WithParamInterface<BadInput> {};

TEST_P(BadInputFile, ExitsWithCodeTwoNamingFileAndLineAndWritesNothing) {
  const auto lines = SplitLines(CsvText(NoisyLoop(100, 10.0, 0.002, 30)));
  const std::optional<std::string> text = GetParam().make(lines);
  const std::string input = P("bad input.csv");
  if (text) WriteFile(input, *text);
  // a predictions file from an earlier run stays as it was; the other outputs do not appear
  WriteFile(P("pred.csv"), "step,t,h,x,y,z,matched\nearlier run\n");
  const RunResult r =
      Sticky({"learn", "--input", input, "--predictions", P("pred.csv"), "--generate", "2",
              "--generated", P("gen.csv"), "--save-memory", P("mem.bin")});
  ExpectOneLineError(r, {input});
  const size_t after = r.err.find(input);
  if (GetParam().line > 0 && after != std::string::npos) {
    EXPECT_TRUE(MentionsNumber(r.err, after + input.size(), GetParam().line))
        << "stderr does not name line " << GetParam().line << ": " << r.err;
  }
  EXPECT_TRUE(ContainsAnyCaseless(r.err, GetParam().any_of)) << r.err;
  // a short excerpt of the input at most, and no control byte but the newline that ends it
  EXPECT_LT(r.err.size(), 400u + input.size()) << r.err.substr(0, 400);
  EXPECT_EQ(std::count_if(r.err.begin(), r.err.end(),
                          [](char c) { return static_cast<unsigned char>(c) < 32 && c != '\n'; }),
            0);
  EXPECT_EQ(ReadFile(P("pred.csv")), "step,t,h,x,y,z,matched\nearlier run\n");
  EXPECT_FALSE(fs::exists(P("gen.csv")));
  EXPECT_FALSE(fs::exists(P("mem.bin")));
  EXPECT_EQ(Leftovers(), std::vector<std::string>{});
}

using TextLines = std::vector<std::string>;

INSTANTIATE_TEST_SUITE_P(Cases, BadInputFile,
                         ::testing::Values(BadInput{"MissingFile",
                                                    [](TextLines) -> std::optional<std::string> {
                                                      return std::nullopt;
                                                    },
                                                    0,
                                                    {"open", "exist", "no such", "not found",
                                                     "missing"}},
                                           BadInput{"MissingColumnZ",
                                                    [](TextLines l) -> std::optional<std::string> {
                                                      l[0] = "t,x,y,w";
                                                      return Join(l);
                                                    },
                                                    1,
                                                    {"z"}},
                                           BadInput{"MissingColumnT",
                                                    [](TextLines l) -> std::optional<std::string> {
                                                      l[0] = "time,x,y,z";
                                                      return Join(l);
                                                    },
                                                    1,
                                                    {"column t", "t,x,y,z"}},
                                           BadInput{"NoHeaderAtAll",
                                                    [](TextLines l) -> std::optional<std::string> {
                                                      l.erase(l.begin());
                                                      return Join(l);
                                                    },
                                                    1,
                                                    {"column", "header"}},
                                           BadInput{"NonNumericValue",
                                                    [](TextLines l) -> std::optional<std::string> {
                                                      return Join(SetCell(l, 40, 2, "abc"));
                                                    },
                                                    41,
                                                    {"number", "numeric"}},
                                           BadInput{"EmptyCell",
                                                    [](TextLines l) -> std::optional<std::string> {
                                                      return Join(SetCell(l, 41, 1, ""));
                                                    },
                                                    42,
                                                    {"number", "numeric", "empty", "missing"}},
                                           BadInput{"NumberWithTrailingText",
                                                    [](TextLines l) -> std::optional<std::string> {
                                                      return Join(SetCell(l, 42, 3, "0.3m"));
                                                    },
                                                    43,
                                                    {"number", "numeric"}},
                                           BadInput{"NonNumericTime",
                                                    [](TextLines l) -> std::optional<std::string> {
                                                      return Join(SetCell(l, 7, 0, "noon"));
                                                    },
                                                    8,
                                                    {"number", "numeric"}},
                                           BadInput{"NaN",
                                                    [](TextLines l) -> std::optional<std::string> {
                                                      return Join(SetCell(l, 50, 3, "nan"));
                                                    },
                                                    51,
                                                    {"finite", "nan", "number"}},
                                           BadInput{"NaNTime",
                                                    [](TextLines l) -> std::optional<std::string> {
                                                      return Join(SetCell(l, 50, 0, "NaN"));
                                                    },
                                                    51,
                                                    {"finite", "nan", "number"}},
                                           BadInput{"Inf",
                                                    [](TextLines l) -> std::optional<std::string> {
                                                      return Join(SetCell(l, 60, 1, "inf"));
                                                    },
                                                    61,
                                                    {"finite", "inf", "number"}},
                                           BadInput{"MinusInf",
                                                    [](TextLines l) -> std::optional<std::string> {
                                                      return Join(SetCell(l, 61, 2, "-inf"));
                                                    },
                                                    62,
                                                    {"finite", "inf", "number"}},
                                           BadInput{"Overflow",
                                                    [](TextLines l) -> std::optional<std::string> {
                                                      return Join(SetCell(l, 62, 2, "1e999"));
                                                    },
                                                    63,
                                                    {"finite", "range", "number"}},
                                           BadInput{"TimeRepeated",
                                                    [](TextLines l) -> std::optional<std::string> {
                                                      return Join(
                                                          SetCell(l, 30, 0, SplitCells(l[29])[0]));
                                                    },
                                                    31,
                                                    {"increas"}},
                                           BadInput{"TimeGoesBack",
                                                    [](TextLines l) -> std::optional<std::string> {
                                                      return Join(SetCell(l, 70, 0, "1.0"));
                                                    },
                                                    71,
                                                    {"increas"}},
                                           BadInput{"ShortRow",
                                                    [](TextLines l) -> std::optional<std::string> {
                                                      l[20] = "1.9,0.1";
                                                      return Join(l);
                                                    },
                                                    21,
                                                    {"column", "value", "short", "missing"}},
                                           BadInput{"LineCountIncludesBlankLinesAndCrlf",
                                                    [](TextLines l) -> std::optional<std::string> {
                                                      l = SetCell(l, 10, 1, "x");
                                                      std::string s =
                                                          "\r\n";  // line 1 blank, header on line 2
                                                      for (const auto& line : l) s += line + "\r\n";
                                                      return s;
                                                    },
                                                    12,
                                                    {"number", "numeric"}},
                                           BadInput{"CoordinateBeyondTheWorkspace",
                                                    [](TextLines l) -> std::optional<std::string> {
                                                      return Join(SetCell(l, 63, 1, "1e155"));
                                                    },
                                                    64,
                                                    {"workspace"}},
                                           BadInput{"AHugeCellOfControlBytesIsQuotedShort",
                                                    [](TextLines l) -> std::optional<std::string> {
                                                      std::string cell;
                                                      for (int i = 0; i < 100000; ++i)
                                                        cell += "x\r\x01\x1b[2J";
                                                      return Join(SetCell(l, 64, 2, cell));
                                                    },
                                                    65,
                                                    {"number", "\\r\\x01\\x1b"}},
                                           BadInput{"HeaderOnly",
                                                    [](TextLines l) -> std::optional<std::string> {
                                                      return l[0] + "\n";
                                                    },
                                                    0,
                                                    {"row", "data", "empty", "sample"}},
                                           BadInput{"EmptyFile",
                                                    [](TextLines) -> std::optional<std::string> {
                                                      return std::string();
                                                    },
                                                    0,
                                                    {"empty", "header"}}),
                         [](const ::testing::TestParamInfo<BadInput>& i) {
                           return std::string(i.param.name);
                         });

// =======================================================================================
// bad --set values and params files

struct BadSet {
  const char* name;
  std::string set;
  std::string mention;
};

void PrintTo(const BadSet& b, std::ostream* os) {
  *os << "--set " << b.set;
}

class BadSetValue : public Cli, public ::testing::WithParamInterface<BadSet> {};

TEST_P(BadSetValue, ExitsWithCodeTwoNamingTheParameterAndWritesNothing) {
  WriteTraj(P("loop.csv"), NoisyLoop(100, 10.0, 0.002, 31));
  WriteFile(P("pred.csv"), "earlier run\n");
  const RunResult r = Sticky({"learn", "--input", P("loop.csv"), "--set", GetParam().set,
                              "--predictions", P("pred.csv"), "--generate", "1", "--generated",
                              P("gen.csv"), "--save-memory", P("mem.bin")});
  ExpectOneLineError(r, {GetParam().mention});
  EXPECT_EQ(ReadFile(P("pred.csv")), "earlier run\n");
  EXPECT_FALSE(fs::exists(P("gen.csv")));
  EXPECT_FALSE(fs::exists(P("mem.bin")));
  EXPECT_EQ(Leftovers(), std::vector<std::string>{});
}

INSTANTIATE_TEST_SUITE_P(
    Cases, BadSetValue,
    ::testing::Values(BadSet{"UnknownName", "no_such_param=1", "no_such_param"},
                      BadSet{"AboveRange", "gp=2", "gp"}, BadSet{"BelowRange", "gv=-0.5", "gv"},
                      BadSet{"OpenLowerBound", "mp=0", "mp"}, BadSet{"NotANumber", "ma=wide", "ma"},
                      BadSet{"NaN", "gd=nan", "gd"},
                      BadSet{"IntegerGivenAFraction", "grid=2.5", "grid"},
                      BadSet{"IntegerOutOfRange", "grid=0", "grid"},
                      BadSet{"BoolNotZeroOrOne", "tracker=2", "tracker"},
                      BadSet{"UnknownVariant", "variant=best", "variant"},
                      BadSet{"NoEqualsSign", "gp", "gp"}, BadSet{"EmptyName", "=3", "=3"},
                      BadSet{"MergeBoundTooWide", "mp_merge=2", "mp_merge"}),
    [](const ::testing::TestParamInfo<BadSet>& i) { return std::string(i.param.name); });

TEST_F(Cli, BadParamsFileNamesTheFileAndLine) {
  WriteTraj(P("loop.csv"), NoisyLoop(100, 10.0, 0.002, 32));
  struct Case {
    const char* text;
    long line;
    const char* mention;
  } cases[] = {
      {"gp = 0.01\n\ngv = 5.0\n", 3, "gv"},
      {"# comment\nno_such = 1\n", 2, "no_such"},
      {"gp = 0.01\nmp = = 1\n", 2, ""},
      // toml++ recurses on dotted keys and nested arrays: refused before it parses
      {"gp = 0.01\na.a.a.a.a.a.a.a.a.a.a.a.a.a.a.a.a.a.a.a.a.a.a.a.a.a.a.a.a.a.a.a.a = 1\n", 2,
       "dotted parts"},
      {"gp = [[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]\n", 1,
       "nested more than 32 deep"}};
  int n = 0;
  for (const auto& c : cases) {
    SCOPED_TRACE(c.text);
    const std::string file = P("params" + std::to_string(++n) + ".toml");
    WriteFile(file, c.text);
    const RunResult r = Sticky(
        {"learn", "--input", P("loop.csv"), "--params", file, "--predictions", P("pred.csv")});
    ExpectOneLineError(r, {file, c.mention});
    const size_t at = r.err.find(file);
    if (at != std::string::npos) {
      EXPECT_TRUE(MentionsNumber(r.err, at + file.size(), c.line)) << r.err;
    }
    EXPECT_FALSE(fs::exists(P("pred.csv")));
  }
}

// =======================================================================================
// input files the reader accepts

TEST_F(Cli, OtherColumnsAnyOrderCrlfAndBlankLinesAreAccepted) {
  const Traj in = WriteTraj(P("plain.csv"), NoisyLoop(200, 10.0, 0.002, 33));
  std::string quirky = "id, z ,label,x,t,y,extra\r\n\r\n";
  char buf[200];
  for (size_t k = 0; k < in.size(); ++k) {
    std::snprintf(buf, sizeof buf, "%zu,%.9f,hand,+%.9f, %.6f ,%.9f,\r\n", k, in.p[k][2],
                  in.p[k][0], in.t[k], in.p[k][1]);
    quirky += buf;
    if (k == 100) quirky += "\r\n";
  }
  WriteFile(P("quirky.csv"), quirky);
  const json a = Learn(P("plain.csv"), {"--predictions", P("a.csv")});
  const json b = Learn(P("quirky.csv"), {"--predictions", P("b.csv")});
  EXPECT_EQ(b["samples"], 200);
  EXPECT_TRUE(ReadFile(P("a.csv")) == ReadFile(P("b.csv")));
}

TEST_F(Cli, TimeScaleStretchesTheInputBeforeResampling) {
  // 300 rows at 10 Hz (0 .. 29.9 s) played twice as slowly: 0 .. 59.8 s, 599 samples at 10 Hz
  WriteTraj(P("loop.csv"), NoisyLoop(300, 10.0, 0.002, 34));
  EXPECT_EQ(Learn(P("loop.csv"))["samples"], 300);
  const json j =
      Learn(P("loop.csv"), {"--time-scale", "2", "--horizon", "1", "--predictions", P("pred.csv")});
  EXPECT_EQ(j["samples"], 599);
  const auto rows = ReadPredictions(P("pred.csv"));
  ASSERT_EQ(rows.size(), 599u);
  EXPECT_NEAR(rows.back().t, 59.9, 1e-6);
}

TEST_F(Cli, RecenterMovesARecordingIntoTheCube) {
  // the loop 3 m away from the robot: outside the learner's cube, nothing is learned
  Traj far = NoisyLoop(300, 10.0, 0.002, 35);
  for (auto& p : far.p)
    for (double& c : p) c += 3.0;
  WriteTraj(P("far.csv"), far);
  const json outside = Learn(P("far.csv"));
  EXPECT_EQ(outside["prototypes"], 0);
  EXPECT_EQ(outside["matched_fraction"], 0.0);
  const json inside = Learn(P("far.csv"), {"--recenter", "0.18", "0.28", "0.30", "--horizon", "1",
                                           "--predictions", P("pred.csv")});
  EXPECT_GT(inside["prototypes"].get<long>(), 0);
  EXPECT_GT(inside["matched_fraction"].get<double>(), 0.5);
  // the predictions lie about the new centre
  Vec mean{0, 0, 0};
  const auto rows = ReadPredictions(P("pred.csv"));
  ASSERT_EQ(rows.size(), 300u);
  for (const auto& r : rows)
    for (int a = 0; a < 3; ++a) mean[a] += r.p[a] / static_cast<double>(rows.size());
  EXPECT_LT(Dist(mean, {kCx, kCy, kCz}), 0.02);
  const RunResult r = Sticky({"learn", "--input", P("far.csv"), "--recenter", "1", "2"});
  EXPECT_EQ(r.rc, 2) << Describe(r);
  EXPECT_TRUE(r.out.empty());
}

TEST_F(Cli, TrajectoryCommandWritesAFileThatLearnReads) {
  const RunResult r = Sticky({"trajectory", "--name", "circle", "--seconds", "20", "--rate", "10",
                              "--noise", "0.001", "--out", P("circle.csv")});
  ASSERT_EQ(r.rc, 0) << Describe(r);
  const Traj tr = ParseTxyz(ReadFile(P("circle.csv")));
  EXPECT_EQ(tr.size(), 200u);
  const json j = Learn(P("circle.csv"));
  EXPECT_EQ(j["samples"], 200);
  EXPECT_GT(j["prototypes"].get<long>(), 0);
  EXPECT_EQ(Sticky({"trajectory", "--name", "no-such-path"}).rc, 2);
}

// =======================================================================================
// help, params, demo

/// Parameter names listed as the first word of an indented line.
std::set<std::string> ListedNames(const std::string& text) {
  std::set<std::string> names;
  const std::regex re(R"(^\s+([a-z_]+)\s)");
  for (const auto& line : SplitLines(text)) {
    std::smatch m;
    if (std::regex_search(line, m, re)) names.insert(m[1]);
  }
  return names;
}

TEST_F(Cli, LearnHelpListsTheParameterNames) {
  const RunResult r = Sticky({"learn", "--help"});
  ASSERT_EQ(r.rc, 0) << Describe(r);
  const auto names = ListedNames(r.out);
  for (const char* n : {"variant", "gp", "gv", "gd", "mp", "ma", "mp_merge", "ma_merge", "am", "ag",
                        "dm", "dg", "dp", "voxel", "grid", "smoothing", "delay", "max_prototypes"})
    EXPECT_TRUE(names.count(n)) << n << " is not listed in\n" << r.out;
  for (const auto& p : sticky::learning::ParamTable())
    EXPECT_TRUE(names.count(p.name)) << p.name << " is not listed";
  for (const char* opt : {"--input", "--horizon", "--predictions", "--set", "--params", "--rate",
                          "--load-memory", "--save-memory", "--generate", "--generated"})
    EXPECT_NE(r.out.find(opt), std::string::npos) << opt;
}

// the learner's and the controller's parameters, each with its own default
template <class Params>
void ExpectListedWithDefaults(const std::string& out, const std::set<std::string>& names,
                              const std::vector<sticky::learning::ParamInfo>& table) {
  const Params defaults;
  for (const auto& p : table) {
    EXPECT_TRUE(names.count(p.name)) << p.name << " is not listed in\n" << out;
    for (const auto& line : SplitLines(out))
      if (std::regex_search(line, std::regex("^\\s+" + p.name + "\\s"))) {
        EXPECT_NE(line.find("default " + defaults.Get(p.name)), std::string::npos) << line;
      }
  }
}

TEST_F(Cli, ParamsListsEveryParameterWithItsDefault) {
  const RunResult r = Sticky({"params"});
  ASSERT_EQ(r.rc, 0) << Describe(r);
  const auto names = ListedNames(r.out);
  ExpectListedWithDefaults<sticky::learning::LearnerParams>(r.out, names,
                                                            sticky::learning::ParamTable());
  ExpectListedWithDefaults<sticky::control::ControlParams>(r.out, names,
                                                           sticky::control::ControlParamTable());
  EXPECT_GE(names.size(), 25u + 30u);
}

TEST_F(Cli, TopLevelHelpListsTheSubcommands) {
  const RunResult r = Sticky({"--help"});
  ASSERT_EQ(r.rc, 0) << Describe(r);
  for (const char* sub : {"learn", "demo", "params", "play", "gui"})
    EXPECT_NE(r.out.find(sub), std::string::npos) << sub;
  // no subcommand runs gui: with no display, refused in one line (gui_test has the rest)
  const RunResult none = RunProgram(io_, {}, {"DISPLAY="});
  EXPECT_EQ(none.rc, 2) << "no subcommand, no display\n" << Describe(none);
}

TEST_F(Cli, DemoRunsBothVariants) {
  const RunResult r = Sticky({"demo", "--seconds", "30", "--generate", "10"});
  ASSERT_EQ(r.rc, 0) << Describe(r);
  EXPECT_NE(r.out.find("paper"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("improved"), std::string::npos) << r.out;
  const RunResult bad = Sticky({"demo", "--seconds", "5"});
  EXPECT_EQ(bad.rc, 2) << Describe(bad);
}

}  // namespace

// a failed write of one output (here the memory file) leaves none of the others behind
TEST_F(Cli, FailedSaveMemoryLeavesNoOutputsBehind) {
  WriteTraj(P("loop.csv"), NoisyLoop(100, 10.0, 0.002, 40));
  WriteFile(P("pred.csv"), "earlier run\n");
  const std::string mem = P("no/such/dir/mem.bin");
  const RunResult r =
      Sticky({"learn", "--input", P("loop.csv"), "--predictions", P("pred.csv"), "--generate", "1",
              "--generated", P("gen.csv"), "--save-memory", mem});
  EXPECT_EQ(r.rc, 2) << Describe(r);
  EXPECT_TRUE(r.out.empty()) << Describe(r);
  EXPECT_NE(r.err.find(mem), std::string::npos) << Describe(r);
  EXPECT_EQ(ReadFile(P("pred.csv")), "earlier run\n");
  EXPECT_FALSE(fs::exists(P("gen.csv")));
  EXPECT_EQ(Leftovers(), std::vector<std::string>{});
}

// inputs a careless or hostile user gives: each refused in one line with exit code 2, before
// any output is made, and none read without end
TEST_F(Cli, HostileInputsAreRefusedInOneLineBeforeAnyOutput) {
  const std::string fifo = P("fifo.csv");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  WriteFile(P("far.csv"), "t,x,y,z\n0,0,0.4,0.6\n1e9,0,0.4,0.6\n2e9,0,0.4,0.6\n");
  std::string key = "a";
  for (int i = 0; i < 31000; ++i) key += ".a";
  WriteFile(P("dotted.toml"), "seconds = 10\n" + key + " = 1\n");
  std::string deep = "<robot name=\"r\">\n";
  for (int i = 0; i < 37500; ++i) deep += "<a>";
  for (int i = 0; i < 37500; ++i) deep += "</a>";
  WriteFile(P("deep.urdf"), deep + "</robot>\n");
  const std::string humanoid =
      ReadFile(std::string(STICKY_SOURCE_DIR) + "/assets/robots/humanoid.urdf");
  std::string axis = humanoid;
  const size_t a = axis.find("<axis xyz=\"");
  axis.replace(a, axis.find('"', a + 11) - a, "<axis xyz=\"1e308 1e308 1e308");
  WriteFile(P("axis.urdf"), axis);
  std::string palm = humanoid;
  for (size_t at = palm.find("\"l_palm\""); at != std::string::npos; at = palm.find("\"l_palm\""))
    palm.replace(at, 8, "\"l_palmx\"");
  WriteFile(P("palm.urdf"), palm);
  const std::string out = P("out");
  struct Case {
    std::vector<std::string> args;
    std::vector<std::string> mention;
  } cases[] = {
      {{"learn", "--input", "/dev/zero"}, {"/dev/zero", "not a regular file"}},
      {{"learn", "--input", fifo}, {fifo, "not a regular file"}},
      {{"learn", "--input", P("far.csv"), "--params", "/dev/zero"}, {"/dev/zero", "params file"}},
      {{"learn", "--input", P("far.csv")}, {P("far.csv"), "over the cap of 10000000"}},
      {{"play", "--scenario", P("dotted.toml"), "--out", out},
       {P("dotted.toml") + ":2:", "dotted"}},
      {{"play", "--scenario", "circle", "--urdf", P("deep.urdf"), "--out", out},
       {P("deep.urdf") + ":2:", "nested more than 64 deep"}},
      {{"play", "--scenario", "circle", "--urdf", P("axis.urdf"), "--out", out},
       {P("axis.urdf") + ":", "1e308 is outside"}},
      {{"play", "--scenario", "circle", "--urdf", P("palm.urdf"), "--out", out},
       {P("palm.urdf") + ":", "no link 'l_palm'"}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.args[0] + " " + c.args[2] + (c.args.size() > 4 ? " " + c.args[4] : ""));
    const auto t0 = std::chrono::steady_clock::now();
    const RunResult r = Sticky(c.args);
    EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(30));
    ExpectOneLineError(r, c.mention);
    EXPECT_FALSE(fs::exists(out)) << "the --out folder was made before the input was checked";
  }
}

// an input that is a folder says so
TEST_F(Cli, InputFolderIsNamedAsSuch) {
  const RunResult r = Sticky({"learn", "--input", dir_.string()});
  EXPECT_EQ(r.rc, 2) << Describe(r);
  EXPECT_NE(r.err.find("is a folder"), std::string::npos) << Describe(r);
}
