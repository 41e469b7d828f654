// End-to-end tests of what `learn` and `trajectory` accept and refuse: the variants and
// parameters, bad input files, bad --set values and params files (one line, exit 2, nothing
// written), and the input files the reader takes.
#include "cli_support.h"

namespace {

using namespace sticky::testing;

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

}  // namespace
