// Trajectory CSV files, resampling and atomic file writes.
#include "sticky/io/trajectory.h"
#include "sticky/io/outputs.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include "eigen_matchers.h"

namespace sticky::io {
namespace {

using sticky::testing::IsNear;

namespace fs = std::filesystem;

// the message of the InputError that parsing text throws
std::string ParseError(const std::string& text, const std::string& name = "in.csv") {
  try {
    ParseTrajectoryCsv(text, name);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return "";
}

bool Has(const std::string& msg, const std::string& part) {
  return msg.find(part) != std::string::npos;
}

TEST(ParseTrajectoryCsv, ReadsTheFourColumns) {
  const Trajectory tr = ParseTrajectoryCsv("t,x,y,z\n0,0.1,0.2,0.3\n0.1,-0.4,5e-1,+0.6\n", "a");
  ASSERT_EQ(tr.size(), 2u);
  ASSERT_EQ(tr.p.size(), 2u);
  EXPECT_EQ(tr.t[0], 0.0);
  EXPECT_EQ(tr.t[1], 0.1);
  EXPECT_EQ(tr.p[0], Eigen::Vector3d(0.1, 0.2, 0.3));
  EXPECT_EQ(tr.p[1], Eigen::Vector3d(-0.4, 0.5, 0.6));
}

TEST(ParseTrajectoryCsv, ColumnsInAnyOrderWithExtras) {
  const std::string text =
      "\n"
      "frame, z ,label,x,t,y,quality\r\n"
      "1, 3.0,a,1.0,0.00,2.0,0.9\r\n"
      "\n"
      "2, 3.5,b,1.5,0.01,2.5,0.8\r\n"
      "3,4.0,c,2.0,0.02,3.0,0.7";  // no final newline
  const Trajectory tr = ParseTrajectoryCsv(text, "b");
  ASSERT_EQ(tr.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_DOUBLE_EQ(tr.t[i], 0.01 * static_cast<double>(i));
    EXPECT_EQ(tr.p[i], Eigen::Vector3d(1.0 + 0.5 * i, 2.0 + 0.5 * i, 3.0 + 0.5 * i));
  }
}

TEST(ParseTrajectoryCsv, MissingColumnIsNamed) {
  for (const char* missing : {"t", "x", "y", "z"}) {
    std::string header;
    for (const char* c : {"t", "x", "y", "z"})
      if (std::string(c) != missing) header += std::string(header.empty() ? "" : ",") + c;
    const std::string msg = ParseError("\n" + header + ",w\n0,1,2,3\n", "rec.csv");
    EXPECT_TRUE(Has(msg, "rec.csv:2:")) << msg;  // the header's line
    EXPECT_TRUE(Has(msg, std::string("missing column ") + missing)) << msg;
  }
  // a column twice
  EXPECT_TRUE(Has(ParseError("t,x,y,z,x\n0,1,2,3,4\n"), "in.csv:1:"));
}

TEST(ParseTrajectoryCsv, BadValuesNameTheLine) {
  const std::string head = "t,x,y,z\n0,0,0,0\n";
  struct Case {
    std::string row, part;
  };
  for (const Case& c :
       {Case{"0.1,abc,0,0", "not a number"}, Case{"0.1,0,,0", "not a number"},
        Case{"0.1,0,0,1.5m", "not a number"}, Case{"0.1,0,0x1,0", "not a number"},
        Case{"0.1,nan,0,0", "not finite"}, Case{"0.1,0,NaN,0", "not finite"},
        Case{"0.1,0,0,inf", "not finite"}, Case{"0.1,-inf,0,0", "not finite"},
        Case{"0.1,1e999,0,0", "not a number"}, Case{"nan,0,0,0", "not finite"},
        Case{"0.1,0,0", "no value for column z"}, Case{"0.1", "no value"},
        Case{"0,1,1,1", "does not increase"}, Case{"-0.1,1,1,1", "does not increase"}}) {
    const std::string msg = ParseError(head + "\n" + c.row + "\n0.5,0,0,0\n", "rec.csv");
    EXPECT_TRUE(Has(msg, "rec.csv:4:")) << c.row << " -> " << msg;
    EXPECT_TRUE(Has(msg, c.part)) << c.row << " -> " << msg;
  }
  // the column is named
  EXPECT_TRUE(Has(ParseError(head + "0.1,0,bad,0\n"), "column y"));
}

TEST(ParseTrajectoryCsv, EmptyInput) {
  EXPECT_TRUE(Has(ParseError("", "e.csv"), "e.csv:1: empty file"));
  EXPECT_TRUE(Has(ParseError("\n \n\t\n", "e.csv"), "empty file"));
  const std::string msg = ParseError("t,x,y,z\n\n", "e.csv");
  EXPECT_TRUE(Has(msg, "e.csv:")) << msg;
  EXPECT_TRUE(Has(msg, "no data rows")) << msg;
}

class Files : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("sticky_io_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  static void Write(const std::string& path, const std::string& text) {
    std::ofstream(path) << text;
  }
  static std::string Read(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }
  std::set<std::string> Listing() const {
    std::set<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_)) names.insert(e.path().filename().string());
    return names;
  }
  fs::path dir_;
};

TEST_F(Files, ReadTrajectoryCsv) {
  const std::string path = Path("rec.csv");
  Write(path, "t,x,y,z\n0,1,2,3\n0.1,1,2,4\n");
  const Trajectory tr = ReadTrajectoryCsv(path);
  ASSERT_EQ(tr.size(), 2u);
  EXPECT_EQ(tr.p[1], Eigen::Vector3d(1, 2, 4));
  // errors name the file
  Write(path, "t,x,y,z\n0,1,2,3\n0.1,1,oops,4\n");
  try {
    ReadTrajectoryCsv(path);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_TRUE(Has(e.what(), path + ":3:")) << e.what();
  }
  // a missing file
  const std::string absent = Path("absent.csv");
  try {
    ReadTrajectoryCsv(absent);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_TRUE(Has(e.what(), absent)) << e.what();
    EXPECT_TRUE(Has(e.what(), "cannot open")) << e.what();
  }
}

// a smooth, non-linear path
Eigen::Vector3d Path3(double t) {
  return {std::sin(t), t * t, std::exp(-t)};
}

Trajectory SampleAt(double rate, double seconds, double t0 = 0.0) {
  Trajectory tr;
  const int n = static_cast<int>(std::lround(seconds * rate));
  for (int k = 0; k <= n; ++k) {
    const double t = t0 + k / rate;
    tr.t.push_back(t);
    tr.p.push_back(Path3(t));
  }
  return tr;
}

TEST(Resample, HundredHertzToTen) {
  const Trajectory in = SampleAt(100.0, 3.0);  // 301 samples, 0 to 3 s
  const Trajectory out = Resample(in, 10.0);
  ASSERT_EQ(out.size(), 31u);  // 0, 0.1, ..., 3.0
  ASSERT_EQ(out.p.size(), 31u);
  for (size_t k = 0; k < out.size(); ++k) {
    EXPECT_NEAR(out.t[k], 0.1 * static_cast<double>(k), 1e-12);
    // every tenth input sample
    EXPECT_THAT(out.p[k], IsNear(in.p[10 * k], 1e-9)) << k;
  }
}

TEST(Resample, RowsFarApartAreRefusedBeforeAnythingIsAllocated) {
  // three rows 1e9 s apart would make 2e10 samples at 10 Hz
  Trajectory far;
  for (int k = 0; k < 3; ++k) {
    far.t.push_back(1e9 * k);
    far.p.push_back(Path3(k));
  }
  try {
    Resample(far, 10.0, "far.csv");
    ADD_FAILURE() << "resampled 2e10 samples";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "far.csv: 2e+09 s resampled at 10 Hz make 2e+10 samples, over the cap of 10000000");
  }
  // the cap itself passes: 1e6 s at 10 Hz is 1e7 samples
  Trajectory at_cap;
  at_cap.t = {0.0, 999999.9};
  at_cap.p = {Path3(0), Path3(1)};
  EXPECT_EQ(Resample(at_cap, 10.0).size(), kMaxSamples);
}

TEST(Resample, InterpolatesLinearlyBetweenSamples) {
  // 30 Hz and irregularly timed input: the output is the linear interpolation between the
  // two input samples around each output time
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> jitter(0.2, 1.0);
  Trajectory irregular;
  double t = 0.25;
  while (t < 4.0) {
    irregular.t.push_back(t);
    irregular.p.push_back(Path3(t));
    t += 0.05 * jitter(rng);
  }
  for (const Trajectory& in : {SampleAt(30.0, 2.0, 0.5), irregular}) {
    const Trajectory out = Resample(in, 10.0);
    const double span = in.t.back() - in.t.front();
    ASSERT_EQ(out.size(), static_cast<size_t>(std::floor(span * 10.0 + 1e-9)) + 1);
    for (size_t k = 0; k < out.size(); ++k) {
      const double tk = in.t.front() + 0.1 * static_cast<double>(k);
      ASSERT_NEAR(out.t[k], tk, 1e-12);
      size_t j = 0;
      while (j + 2 < in.size() && in.t[j + 1] < tk) ++j;
      const double f = (tk - in.t[j]) / (in.t[j + 1] - in.t[j]);
      ASSERT_GE(f, -1e-9);
      ASSERT_LE(f, 1.0 + 1e-9);
      const Eigen::Vector3d expect = (1 - f) * in.p[j] + f * in.p[j + 1];
      ASSERT_THAT(out.p[k], IsNear(expect, 1e-12)) << k;
      // and close to the path itself (the steps are short)
      ASSERT_THAT(out.p[k], IsNear(Path3(tk), 0.01)) << k;
    }
  }
  // a linear path comes through exactly
  Trajectory line;
  for (double s = 0.0; s <= 2.0; s += 0.033) {
    line.t.push_back(s);
    line.p.emplace_back(1 + 2 * s, -s, 0.5 * s);
  }
  const Trajectory out = Resample(line, 10.0);
  for (size_t k = 0; k < out.size(); ++k) {
    const double s = out.t[k];
    EXPECT_THAT(out.p[k], IsNear(Eigen::Vector3d(1 + 2 * s, -s, 0.5 * s), 1e-12));
  }
}

TEST(Resample, TenHertzPassesUnchanged) {
  const Trajectory in = SampleAt(10.0, 5.0, 1.7);
  const Trajectory out = Resample(in, 10.0);
  EXPECT_EQ(out.t, in.t);
  EXPECT_EQ(out.p, in.p);
  // too short to resample, or no rate
  Trajectory one;
  one.t = {0.0};
  one.p = {Eigen::Vector3d(1, 2, 3)};
  EXPECT_EQ(Resample(one, 10.0).p, one.p);
  EXPECT_EQ(Resample(SampleAt(100.0, 1.0), 0.0).size(), 101u);
}

TEST_F(Files, AtomicFileWithoutCommitLeavesTheTarget) {
  const std::string path = Path("out.txt");
  Write(path, "before");
  {
    AtomicFile f(path);
    f.Write("after, but never committed");
    EXPECT_EQ(Read(path), "before");
  }
  EXPECT_EQ(Read(path), "before");
  EXPECT_EQ(Listing(), std::set<std::string>{"out.txt"});
  // a target that did not exist stays absent
  {
    AtomicFile f(Path("new.txt"));
    f.Write("x");
  }
  EXPECT_EQ(Listing(), std::set<std::string>{"out.txt"});
  // an exception on the way: the same
  try {
    AtomicFile f(path);
    f.Write("half");
    throw std::runtime_error("failed while writing");
  } catch (const std::runtime_error&) {
  }
  EXPECT_EQ(Read(path), "before");
  EXPECT_EQ(Listing(), std::set<std::string>{"out.txt"});
}

TEST_F(Files, AtomicFileCommitReplacesTheTarget) {
  const std::string path = Path("out.txt");
  Write(path, "before");
  {
    AtomicFile f(path);
    f.Write("line 1\n");
    f.Write("");
    f.Write(std::string("with a \0 byte\n", 14));
    f.Commit();
    EXPECT_THROW(f.Commit(), sticky::io::OutputError);  // once only
  }
  EXPECT_EQ(Read(path), std::string("line 1\nwith a \0 byte\n", 21));
  EXPECT_EQ(Listing(), std::set<std::string>{"out.txt"});
  // WriteFileAtomic: the same in one call
  WriteFileAtomic(Path("other.txt"), "content");
  EXPECT_EQ(Read(Path("other.txt")), "content");
  EXPECT_EQ(Listing(), (std::set<std::string>{"out.txt", "other.txt"}));
  // a folder that does not exist
  EXPECT_THROW(AtomicFile{Path("no/such/file")}, sticky::io::OutputError);
  EXPECT_THROW(WriteFileAtomic(Path("no/such/file"), "x"), sticky::io::OutputError);
  // a target that is a folder cannot be replaced: Commit throws and cleans up
  fs::create_directories(dir_ / "sub" / "keep");
  {
    AtomicFile f(Path("sub"));
    f.Write("x");
    EXPECT_THROW(f.Commit(), sticky::io::OutputError);
  }
  EXPECT_TRUE(fs::is_directory(dir_ / "sub" / "keep"));
  EXPECT_EQ(Listing(), (std::set<std::string>{"out.txt", "other.txt", "sub"}));
}

}  // namespace
}  // namespace sticky::io

// a sign after the optional '+' is no number
TEST(TrajectoryCsvRegression, PlusMinusIsNotANumber) {
  EXPECT_THROW(sticky::io::ParseTrajectoryCsv("t,x,y,z\n0,+-1,0,0\n", "a"), sticky::io::InputError);
  EXPECT_NO_THROW(sticky::io::ParseTrajectoryCsv("t,x,y,z\n0,+1,-1,0\n", "a"));
}
