// End-to-end tests of `learn --save-memory` and `--load-memory`: a saved memory continues a
// run exactly, and a damaged or missing memory file is refused with nothing written.
#include "cli_support.h"

namespace {

using namespace sticky::testing;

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

}  // namespace
