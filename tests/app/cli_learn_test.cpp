// End-to-end tests of `sticky-hands learn`: its JSON summary, its predictions file, --generate
// and byte-identical reruns. Each test runs the program in a folder of its own
// (tests/app/cli_support.h).
#include "cli_support.h"

namespace {

using namespace sticky::testing;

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

}  // namespace
