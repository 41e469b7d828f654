// Learner parameters: Table 1 defaults, eqs 13-14, setting by name and parameter files.
#include "sticky/learning/params.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include <gtest/gtest.h>
#include <unistd.h>

#include "sticky/io/files.h"

namespace sticky::learning {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(Params, DefaultsAreTable1) {
  const LearnerParams p;
  EXPECT_EQ(p.gp, 0.0025);
  EXPECT_EQ(p.gv, 0.0025);
  EXPECT_EQ(p.mp, 0.15);
  EXPECT_DOUBLE_EQ(p.ma, kPi / 4);
  EXPECT_EQ(p.mp_merge, 0.02);
  EXPECT_DOUBLE_EQ(p.ma_merge, kPi / 8);
  EXPECT_EQ(p.am, 10.0);
  EXPECT_EQ(p.ag, 0.1);
  EXPECT_EQ(p.dm, 20000.0);
  EXPECT_EQ(p.dg, 0.05);
  EXPECT_EQ(p.dp, 2.0);
  EXPECT_EQ(p.voxel, 0.04);
  EXPECT_EQ(p.grid, 50);
  EXPECT_NEAR(p.voxel * p.grid, 2.0, 1e-12);  // a 2 m cube
  EXPECT_EQ(p.smoothing, 5);
  EXPECT_EQ(p.delay, 50);
  EXPECT_EQ(p.max_prototypes, 20000);
  EXPECT_EQ(p.search_budget, 0);  // unlimited
  EXPECT_EQ(p.variant, Variant::kImproved);
  EXPECT_NO_THROW(p.Validate());
}

TEST(Params, BlendDenominatorEq13) {
  const LearnerParams p;
  // D(n) = 1 + A_M - A_M / (1 + n A_G): D(0) = 1, D(1) = 1 + 10 - 10 / 1.1 = 1.9091
  EXPECT_DOUBLE_EQ(BlendDenominator(p, 0), 1.0);
  EXPECT_NEAR(BlendDenominator(p, 1), 1.9090909090909, 1e-12);
  EXPECT_NEAR(BlendDenominator(p, 1), 1.91, 0.001);
  double prev = BlendDenominator(p, 0);
  for (double n = 1; n <= 2000; n += 1) {
    const double d = BlendDenominator(p, n);
    ASSERT_GT(d, prev) << n;
    ASSERT_LT(d, 11.0) << n;  // never passes 1 + A_M
    prev = d;
  }
  EXPECT_NEAR(BlendDenominator(p, 1e6), 11.0, 1e-3);
  // about 30 blends leave the old value a weight of (D - 1) / D above 0.85 (10/11 at most)
  const double d30 = BlendDenominator(p, 30);
  EXPECT_GT((d30 - 1) / d30, 0.85);
  EXPECT_LT((d30 - 1) / d30, 10.0 / 11.0);
}

TEST(Params, RetentionPeriodEq14) {
  const LearnerParams p;
  // R(n) = D_M - D_M / (1 + D_G n^D_P), values of EQUATIONS.md section 6
  EXPECT_EQ(RetentionPeriod(p, 0), 0.0);
  EXPECT_NEAR(RetentionPeriod(p, 1), 952.38, 0.01);
  EXPECT_EQ(std::llround(RetentionPeriod(p, 1)), 952);
  EXPECT_NEAR(RetentionPeriod(p, 2), 3333.33, 0.01);
  EXPECT_NEAR(RetentionPeriod(p, 3), 6206.90, 0.01);
  EXPECT_NEAR(RetentionPeriod(p, 10), 16666.67, 0.01);
  double prev = 0;
  for (int n = 1; n <= 1000; ++n) {
    const double r = RetentionPeriod(p, n);
    ASSERT_GT(r, prev);
    ASSERT_LT(r, 20000.0);
    prev = r;
  }
  EXPECT_NEAR(RetentionPeriod(p, 1e5), 20000.0, 1e-3);
  // the parameters enter as named: doubling D_M doubles R
  LearnerParams q = p;
  q.dm = 40000;
  EXPECT_NEAR(RetentionPeriod(q, 3), 2 * RetentionPeriod(p, 3), 1e-9);
}

// the range of a table row: "[lo, hi]" or "(lo, hi]"
struct Range {
  double lo, hi;
  bool lo_open;
};
Range ParseRange(const std::string& text) {
  Range r{};
  r.lo_open = text.front() == '(';
  const size_t comma = text.find(',');
  r.lo = std::stod(text.substr(1, comma - 1));
  r.hi = std::stod(text.substr(comma + 1, text.size() - comma - 2));
  return r;
}

// a value inside the range, other than the default, as text
std::string InsideValue(const ParamInfo& info, const LearnerParams& def) {
  if (info.kind == "bool") return def.Get(info.name) == "1" ? "0" : "1";
  if (info.kind == "enum") return "paper";
  const Range r = ParseRange(info.range);
  if (info.kind == "int") {
    const long v = std::lround(r.lo + 0.37 * (r.hi - r.lo));
    return std::to_string(std::to_string(v) == def.Get(info.name) ? v + 1 : v);
  }
  // a value with many digits, to check that Get prints enough of them
  const double v = r.lo + (r.hi - r.lo) * 0.318309886183790671;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

TEST(Params, TableListsEveryParameterOnce) {
  const auto& table = ParamTable();
  ASSERT_GE(table.size(), 29u);
  EXPECT_EQ(table.front().name, "variant");
  for (size_t i = 0; i < table.size(); ++i) {
    for (size_t j = 0; j < i; ++j) EXPECT_NE(table[i].name, table[j].name);
    EXPECT_TRUE(table[i].kind == "real" || table[i].kind == "int" || table[i].kind == "bool" ||
                table[i].kind == "enum")
        << table[i].name;
    EXPECT_FALSE(table[i].doc.empty()) << table[i].name;
    EXPECT_NO_THROW(LearnerParams().Get(table[i].name)) << table[i].name;
  }
  // Table 1 and the improvements are all there
  for (const char* name : {"gp",
                           "gv",
                           "gd",
                           "mp",
                           "ma",
                           "mp_merge",
                           "ma_merge",
                           "am",
                           "ag",
                           "dm",
                           "dg",
                           "dp",
                           "voxel",
                           "grid",
                           "smoothing",
                           "delay",
                           "max_prototypes",
                           "search_budget",
                           "vector_average",
                           "tracker",
                           "literal_match"}) {
    bool found = false;
    for (const auto& info : table) found = found || info.name == name;
    EXPECT_TRUE(found) << name;
  }
}

TEST(Params, SetGetRoundTripsEveryParameter) {
  const LearnerParams def;
  for (const auto& info : ParamTable()) {
    SCOPED_TRACE(info.name);
    LearnerParams p;
    const std::string value = InsideValue(info, def);
    ASSERT_NO_THROW(p.Set(info.name, value)) << value;
    const std::string text = p.Get(info.name);
    EXPECT_NE(text, def.Get(info.name)) << "setting " << value << " changed nothing";
    if (info.kind == "real") {
      EXPECT_EQ(std::stod(text), std::stod(value));  // no digits lost
    } else {
      EXPECT_EQ(text, value);
    }
    // the text Get gives sets the same parameters again
    LearnerParams q;
    q.Set(info.name, text);
    EXPECT_EQ(q, p);
    EXPECT_EQ(q.Get(info.name), text);
    // and only this parameter changed (the variant changes its preset's options)
    if (info.kind != "enum") {
      LearnerParams r = p;
      r.Set(info.name, def.Get(info.name));
      EXPECT_EQ(r, def);
    }
  }
}

TEST(Params, SetAcceptsTheRangeEnds) {
  for (const auto& info : ParamTable()) {
    if (info.kind != "real" && info.kind != "int") continue;
    SCOPED_TRACE(info.name);
    const Range r = ParseRange(info.range);
    LearnerParams p;
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.17g", r.hi);
    // the printed range may round the bound (pi as 3.14159): stay inside it
    if (std::string(buf).find('.') == std::string::npos || info.kind == "int") {
      EXPECT_NO_THROW(p.Set(info.name, buf));
    }
    std::snprintf(buf, sizeof buf, "%.17g", r.lo);
    if (r.lo_open) {
      EXPECT_THROW(p.Set(info.name, buf), ParamError);
    } else {
      EXPECT_NO_THROW(p.Set(info.name, buf));
    }
  }
}

TEST(Params, OutOfRangeNamesParameterAndRange) {
  for (const auto& info : ParamTable()) {
    if (info.kind != "real" && info.kind != "int") continue;
    SCOPED_TRACE(info.name);
    const Range r = ParseRange(info.range);
    for (double bad : {r.hi * 1.5 + 1.0, r.lo - 1.0}) {
      LearnerParams p;
      const LearnerParams before = p;
      try {
        p.Set(info.name, std::to_string(static_cast<long long>(std::floor(bad))));
        ADD_FAILURE() << bad << " was accepted";
      } catch (const ParamError& e) {
        const std::string msg = e.what();
        EXPECT_NE(msg.find(info.name), std::string::npos) << msg;
        EXPECT_NE(msg.find(info.range), std::string::npos) << msg;
      }
      EXPECT_EQ(p, before);  // a refused value changes nothing
    }
  }
  // the same check catches values set directly on the struct
  LearnerParams p;
  p.gp = 2.0;
  try {
    p.Validate();
    ADD_FAILURE() << "gp = 2 validated";
  } catch (const ParamError& e) {
    EXPECT_NE(std::string(e.what()).find("gp"), std::string::npos);
  }
  p = LearnerParams();
  p.grid = 0;
  EXPECT_THROW(p.Validate(), ParamError);
  p = LearnerParams();
  p.ma = 0.0;  // open at 0
  EXPECT_THROW(p.Validate(), ParamError);
  p = LearnerParams();
  p.gv = std::nan("");
  EXPECT_THROW(p.Validate(), ParamError);
  // a neighbourhood too large for the offset list
  p = LearnerParams();
  p.voxel = 0.005;
  p.mp = 1.0;
  EXPECT_THROW(p.Validate(), ParamError);
}

TEST(Params, RejectsUnknownNamesAndBadText) {
  LearnerParams p;
  const LearnerParams before = p;
  try {
    p.Set("gravity", "0.1");
    ADD_FAILURE();
  } catch (const ParamError& e) {
    EXPECT_NE(std::string(e.what()).find("gravity"), std::string::npos);
  }
  EXPECT_THROW(p.Get("gravity"), ParamError);
  EXPECT_THROW(p.Set("", "1"), ParamError);
  // not numbers
  for (const char* bad : {"", "abc", "0.1x", "1,5", "0x10", "--1", "1e", " "}) {
    try {
      p.Set("gp", bad);
      ADD_FAILURE() << "'" << bad << "' accepted";
    } catch (const ParamError& e) {
      EXPECT_NE(std::string(e.what()).find("gp"), std::string::npos) << e.what();
    }
  }
  // not finite
  for (const char* bad : {"nan", "inf", "-inf", "1e999"})
    EXPECT_THROW(p.Set("gp", bad), ParamError) << bad;
  // not integers for integer parameters
  for (const char* name : {"grid", "smoothing", "delay", "max_prototypes", "search_budget"})
    for (const char* bad : {"5.5", "10.01", "1e-3"}) {
      try {
        p.Set(name, bad);
        ADD_FAILURE() << name << " = " << bad << " accepted";
      } catch (const ParamError& e) {
        EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
      }
    }
  // booleans and the variant
  for (const char* bad : {"2", "yes", "", "-1"}) EXPECT_THROW(p.Set("tracker", bad), ParamError);
  EXPECT_THROW(p.Set("variant", "fast"), ParamError);
  EXPECT_EQ(p, before);
  // spellings that are accepted
  p.Set("gp", " 0.005 ");
  EXPECT_EQ(p.gp, 0.005);
  p.Set("gp", "+0.004");
  EXPECT_EQ(p.gp, 0.004);
  p.Set("gp", "1e-3");
  EXPECT_EQ(p.gp, 0.001);
  p.Set("grid", "40.0");
  EXPECT_EQ(p.grid, 40);
  for (const char* on : {"1", "true", "on"}) {
    p.tracker = false;
    p.Set("tracker", on);
    EXPECT_TRUE(p.tracker) << on;
  }
  for (const char* off : {"0", "false", "off"}) {
    p.tracker = true;
    p.Set("tracker", off);
    EXPECT_FALSE(p.tracker) << off;
  }
}

TEST(Params, PaperVariantTurnsImprovementsOff) {
  LearnerParams p;
  p.Set("variant", "paper");
  EXPECT_EQ(p.variant, Variant::kPaper);
  EXPECT_EQ(p.Get("variant"), "paper");
  EXPECT_FALSE(p.vector_average);
  EXPECT_FALSE(p.const_extrapolation);
  EXPECT_FALSE(p.tracker);
  EXPECT_FALSE(p.bend_scale);
  EXPECT_FALSE(p.sg_smoothing);
  EXPECT_FALSE(p.literal_match);  // the literal query is an option of its own
  EXPECT_EQ(p.gd, 0.0);
  EXPECT_EQ(p.gs, 0.0);
  // every switch is off: the paper has none of the improvements
  for (const auto& info : ParamTable()) {
    if (info.kind == "bool") {
      EXPECT_EQ(p.Get(info.name), "0") << info.name;
    }
  }
  // Table 1 itself is untouched
  EXPECT_EQ(p.gp, 0.0025);
  EXPECT_EQ(p.mp, 0.15);
  EXPECT_EQ(p.delay, 50);
  EXPECT_NO_THROW(p.Validate());
  // options set after the preset stick; the improved preset is the default
  p.Set("tracker", "1");
  EXPECT_TRUE(p.tracker);
  p.Set("variant", "improved");
  EXPECT_EQ(p, LearnerParams());
  LearnerParams q;
  q.ApplyVariant(Variant::kPaper);
  LearnerParams r;
  r.Set("variant", "paper");
  EXPECT_EQ(q, r);
}

// a file in a fresh temporary folder, removed at the end
class ParamsFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("sticky_params_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string Write(const std::string& content) {
    const std::string path = (dir_ / "params.toml").string();
    std::ofstream(path) << content;
    return path;
  }
  // the message of the ParamError LoadParamsFile throws for content
  std::string Error(const std::string& content) {
    const std::string path = Write(content);
    try {
      LoadParamsFile(path);
    } catch (const ParamError& e) {
      return e.what();
    }
    ADD_FAILURE() << "no error for:\n" << content;
    return "";
  }
  std::filesystem::path dir_;
};

TEST_F(ParamsFile, LoadsAGoodFile) {
  const std::string path = Write(
      "# a comment\n"
      "gp = 0.005\n"
      "grid = 40\n"
      "tracker = true\n"
      "mp = 0.12\n"
      "variant = \"paper\"\n"
      "search_budget = 27\n");
  const LearnerParams p = LoadParamsFile(path);
  LearnerParams expect;
  expect.ApplyVariant(Variant::kPaper);  // the preset first, wherever it stands
  expect.gp = 0.005;
  expect.grid = 40;
  expect.tracker = true;
  expect.mp = 0.12;
  expect.search_budget = 27;
  EXPECT_EQ(p, expect);
  // values not in the file come from the base
  LearnerParams base;
  base.delay = 30;
  EXPECT_EQ(LoadParamsFile(path, base).delay, 30);
  // an empty file gives the base
  EXPECT_EQ(LoadParamsFile(Write("")), LearnerParams());
}

TEST_F(ParamsFile, BadValueReportsFileAndLine) {
  const std::string path = (dir_ / "params.toml").string();
  std::string msg = Error("gp = 0.005\n\ngv = 5.0\n");
  EXPECT_NE(msg.find(path + ":3:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("gv"), std::string::npos) << msg;
  EXPECT_NE(msg.find("[0, 1]"), std::string::npos) << msg;
  msg = Error("grid = 2.5\n");
  EXPECT_NE(msg.find(path + ":1:"), std::string::npos) << msg;
  msg = Error("gp = 0.001\ngravity = 0.1\n");
  EXPECT_NE(msg.find(path + ":2:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("gravity"), std::string::npos) << msg;
  msg = Error("\n\n\n\ngp = \"small\"\n");
  EXPECT_NE(msg.find(path + ":5:"), std::string::npos) << msg;
  msg = Error("variant = \"fast\"\n");
  EXPECT_NE(msg.find(path + ":1:"), std::string::npos) << msg;
  msg = Error("tracker = 2\n");
  EXPECT_NE(msg.find(path + ":1:"), std::string::npos) << msg;
}

TEST_F(ParamsFile, SyntaxErrorReportsLine) {
  const std::string path = (dir_ / "params.toml").string();
  std::string msg = Error("gp = 0.005\ngv = = 0.1\n");
  EXPECT_NE(msg.find(path + ":2:"), std::string::npos) << msg;
  msg = Error("gp = 0.005\ngv = 0.001\ngp = 0.002\n");  // a key twice
  EXPECT_NE(msg.find(path + ":3:"), std::string::npos) << msg;
}

TEST_F(ParamsFile, MissingFileThrowsAnInputErrorNamingIt) {
  const std::string path = (dir_ / "absent.toml").string();
  try {
    LoadParamsFile(path);
    ADD_FAILURE() << "an absent file loaded";
  } catch (const io::InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(path + ": ", 0), 0u) << e.what();
  }
}

}  // namespace
}  // namespace sticky::learning

// a sign after the optional '+' is no number
TEST(ParamsRegression, PlusMinusIsNotANumber) {
  sticky::learning::LearnerParams p;
  EXPECT_THROW(p.Set("center_x", "+-1"), sticky::core::ParamError);
  p.Set("center_x", "+1");
  EXPECT_EQ(p.center_x, 1.0);
}
