// Saving and loading the whole learner state: exact round trip, atomic writes, and refusal of
// truncated, corrupted, foreign and inconsistent files without touching the learner.
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <unistd.h>

#include "sticky/core/error.h"
#include "sticky/io/outputs.h"
#include "sticky/learning/learner.h"
#include "sticky/scenarios/paths.h"

namespace sticky::learning {
namespace {

namespace fs = std::filesystem;

// a learner mid-stream: full buffers, a memory at its bound with blends and deletions, lost
// samples behind it
Learner MidStream(const LearnerParams& base = {}) {
  LearnerParams params = base;
  params.max_prototypes = 60;
  Learner L(params);
  const auto wander = scenarios::Sample(scenarios::Wander{}, 40.0, 10.0, 0.002, 5).p;
  const auto loop = scenarios::Sample(scenarios::TorsionLoop{}, 30.0, 10.0, 0.002, 6).p;
  for (size_t k = 0; k < wander.size(); ++k) {
    L.Observe(wander[k]);
    if (k % 97 == 5) L.Observe(Vec3(std::nan(""), 0, 0));
  }
  for (const Vec3& x : loop) L.Observe(x);
  return L;
}

std::vector<Vec3> Continuation() {
  return scenarios::Sample(scenarios::TorsionLoop{}, 20.0, 10.0, 0.002, 7, 3.0).p;
}

class LearnerIo : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("sticky_learner_io_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  static void WriteBytes(const std::string& path, const std::string& bytes) {
    std::ofstream(path, std::ios::binary)
        .write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  }
  static std::string ReadBytes(const std::string& path) {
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
  // loads bytes through a file into a copy of L: must throw, naming the file, and leave the
  // copy equal to L; returns the message
  std::string LoadFails(const Learner& L, const std::string& bytes) {
    const std::string path = Path("bad.mem");
    WriteBytes(path, bytes);
    Learner copy = L;
    std::string msg;
    try {
      copy.Load(path);
      ADD_FAILURE() << "a bad file of " << bytes.size() << " bytes loaded";
    } catch (const sticky::core::Error& e) {
      msg = e.what();
      EXPECT_NE(msg.find(path), std::string::npos) << msg;
    }
    EXPECT_TRUE(copy == L) << "a failed load changed the learner";
    return msg;
  }
  fs::path dir_;
};

TEST_F(LearnerIo, MidStreamStateIsRealistic) {
  const Learner L = MidStream();
  EXPECT_EQ(L.Memory().Size(), 60u);
  EXPECT_GT(L.Memory().Deletions(), 50u);
  EXPECT_GT(L.Stats().blended, 100u);
  EXPECT_GT(L.Stats().rejected, 0u);
  EXPECT_TRUE(L.Memory().CheckInvariants());
}

TEST_F(LearnerIo, RoundTripIsExact) {
  for (const bool paper : {false, true}) {
    SCOPED_TRACE(paper ? "paper" : "improved");
    LearnerParams base;
    if (paper) base.ApplyVariant(Variant::kPaper);
    Learner L = MidStream(base);
    const std::string bytes = L.Serialize();
    Learner M = Learner::Deserialize(bytes);
    EXPECT_TRUE(M == L);
    EXPECT_EQ(M.Serialize(), bytes);  // byte for byte
    // through a file, into a learner with other parameters: all of them are replaced
    const std::string path = Path("memory.bin");
    L.Save(path);
    Learner N{LearnerParams()};
    N.Load(path);
    EXPECT_TRUE(N == L);
    EXPECT_EQ(N.Params(), L.Params());
    EXPECT_EQ(N.Params().max_prototypes, 60);
    // continuing all three gives identical predictions and states
    for (const Vec3& x : Continuation()) {
      L.Observe(x);
      M.Observe(x);
      N.Observe(x);
      const auto pl = L.Predict(10), pm = M.Predict(10), pn = N.Predict(10);
      ASSERT_EQ(pl.size(), 10u);
      for (size_t h = 0; h < pl.size(); ++h) {
        ASSERT_EQ(pl[h].p, pm[h].p) << h;
        ASSERT_EQ(pl[h].p, pn[h].p) << h;
        ASSERT_EQ(pl[h].slot, pn[h].slot) << h;
        ASSERT_EQ(pl[h].matched, pn[h].matched) << h;
      }
    }
    EXPECT_TRUE(L.Memory() == N.Memory());
    EXPECT_TRUE(M == L);
    EXPECT_TRUE(N == L);
  }
}

TEST_F(LearnerIo, RoundTripOfAFreshAndAnEmptyLearner) {
  const Learner fresh{LearnerParams()};
  EXPECT_TRUE(Learner::Deserialize(fresh.Serialize()) == fresh);
  Learner few{LearnerParams()};
  for (int k = 0; k < 4; ++k) few.Observe(Vec3(0.1 + 0.01 * k, 0.3, 0.3));
  Learner back = Learner::Deserialize(few.Serialize());
  EXPECT_TRUE(back == few);
  EXPECT_FALSE(back == fresh);
}

TEST_F(LearnerIo, SavedWithACachedPredictionContinuesAlike) {
  // the one-step prediction is cached between samples; a learner saved after asking for it
  // predicts as the original does from there on
  Learner L = MidStream();
  const auto before = L.Predict(10);
  Learner M = Learner::Deserialize(L.Serialize());
  const auto after = M.Predict(10);
  for (size_t h = 0; h < before.size(); ++h) ASSERT_EQ(before[h].p, after[h].p);
  for (const Vec3& x : Continuation()) {
    L.Observe(x);
    M.Observe(x);
    const auto pl = L.Predict(10), pm = M.Predict(10);
    for (size_t h = 0; h < pl.size(); ++h) ASSERT_EQ(pl[h].p, pm[h].p) << h;
  }
  EXPECT_TRUE(L.Memory() == M.Memory());
}

TEST_F(LearnerIo, SaveIsAtomic) {
  const Learner L = MidStream();
  const std::string path = Path("memory.bin");
  WriteBytes(path, "an older file");
  L.Save(path);
  EXPECT_EQ(ReadBytes(path), L.Serialize());
  EXPECT_EQ(Listing(), std::set<std::string>{"memory.bin"});  // no temporary left behind
  // saving again replaces it
  Learner M = L;
  M.Observe(Vec3(0.1, 0.3, 0.3));
  M.Save(path);
  EXPECT_EQ(ReadBytes(path), M.Serialize());
  EXPECT_EQ(Listing(), std::set<std::string>{"memory.bin"});
  // a folder that does not exist: an error, nothing written
  EXPECT_THROW(L.Save(Path("absent/memory.bin")), sticky::io::OutputError);
  EXPECT_EQ(Listing(), std::set<std::string>{"memory.bin"});
  // a target that cannot be replaced (a folder): an error, the folder kept, no temporary left
  fs::create_directories(dir_ / "taken" / "inside");
  EXPECT_THROW(L.Save(Path("taken")), sticky::io::OutputError);
  EXPECT_TRUE(fs::is_directory(dir_ / "taken" / "inside"));
  EXPECT_EQ(Listing(), (std::set<std::string>{"memory.bin", "taken"}));
}

TEST_F(LearnerIo, EveryTruncationIsRefused) {
  const Learner L = MidStream();
  const std::string bytes = L.Serialize();
  ASSERT_GT(bytes.size(), 1000u);
  for (size_t n = 0; n < bytes.size(); ++n) {
    try {
      Learner::Deserialize(bytes.substr(0, n), "cut.mem");
      ADD_FAILURE() << "a file cut to " << n << " bytes loaded";
    } catch (const sticky::core::Error& e) {
      const std::string msg = e.what();
      ASSERT_EQ(msg.rfind("cut.mem: ", 0), 0u) << msg;
      ASSERT_GT(msg.size(), 12u);
    }
  }
  // and through Load, on a sample of lengths: the learner is left as it was
  for (size_t n = 0; n < bytes.size(); n += n < 64 ? 1 : 311) {
    const std::string msg = LoadFails(L, bytes.substr(0, n));
    if (n >= 8) {
      EXPECT_NE(msg.find("truncated"), std::string::npos) << n << ": " << msg;
    }
  }
  LoadFails(L, bytes.substr(0, bytes.size() - 1));
  // a byte too many is refused as well
  EXPECT_NE(LoadFails(L, bytes + '\0').find("trailing"), std::string::npos);
}

TEST_F(LearnerIo, EveryFlippedByteIsRefused) {
  const Learner L = MidStream();
  const std::string bytes = L.Serialize();
  const size_t header = 8 + 4 + 8;  // magic, version, payload size
  for (size_t i = 0; i < bytes.size(); ++i) {
    std::string bad = bytes;
    bad[i] = static_cast<char>(bad[i] ^ 0x21);
    std::string msg;
    try {
      Learner::Deserialize(bad);
      ADD_FAILURE() << "a file with byte " << i << " flipped loaded";
      continue;
    } catch (const sticky::core::Error& e) {
      msg = e.what();
    }
    // each part of the file is checked by what guards it
    const char* expect = i < 8        ? "magic"
                         : i < 12     ? "version"
                         : i < header ? "payload"  // "truncated file" or "trailing bytes"
                                      : "checksum";
    if (i >= 12 && i < header) {
      ASSERT_TRUE(msg.find("truncated") != std::string::npos ||
                  msg.find("trailing") != std::string::npos)
          << i << ": " << msg;
    } else {
      ASSERT_NE(msg.find(expect), std::string::npos) << i << ": " << msg;
    }
  }
  // through Load: the learner is untouched
  for (size_t i : {size_t{0}, size_t{9}, size_t{13}, header, bytes.size() / 2, bytes.size() - 1}) {
    std::string bad = bytes;
    bad[i] = static_cast<char>(bad[i] ^ 0x01);
    LoadFails(L, bad);
  }
}

TEST_F(LearnerIo, ForeignEmptyMissingAndOtherVersionFilesAreRefused) {
  const Learner L = MidStream();
  const std::string bytes = L.Serialize();
  EXPECT_NE(LoadFails(L, "").find("magic"), std::string::npos);
  EXPECT_NE(LoadFails(L, "t,x,y,z\n0,0.1,0.2,0.3\n0.1,0.1,0.2,0.3\n").find("not a sticky-hands"),
            std::string::npos);
  EXPECT_NE(LoadFails(L, std::string("\x89PNG\r\n\x1a\n\0\0\0\rIHDR", 16)).find("magic"),
            std::string::npos);
  // the magic alone, or with a header cut short
  EXPECT_NE(LoadFails(L, bytes.substr(0, 8)).find("truncated"), std::string::npos);
  // another format version
  std::string v2 = bytes;
  const uint32_t two = 2;
  std::memcpy(v2.data() + 8, &two, 4);
  const std::string msg = LoadFails(L, v2);
  EXPECT_NE(msg.find("version 2"), std::string::npos) << msg;
  // no file at all
  Learner copy = L;
  EXPECT_THROW(copy.Load(Path("absent.mem")), sticky::core::Error);
  EXPECT_TRUE(copy == L);
  // a folder
  EXPECT_THROW(copy.Load(dir_.string()), sticky::core::Error);
  EXPECT_TRUE(copy == L);
}

// CRC-32 (IEEE, reflected), as the file format uses it
uint32_t Crc32(const std::string& data, size_t begin, size_t end) {
  uint32_t crc = 0xFFFFFFFFu;
  for (size_t i = begin; i < end; ++i) {
    crc ^= static_cast<unsigned char>(data[i]);
    for (int k = 0; k < 8; ++k) crc = (crc & 1) ? 0xEDB88320u ^ (crc >> 1) : crc >> 1;
  }
  return crc ^ 0xFFFFFFFFu;
}

// the file with the text value of a parameter replaced (same length) and the checksum redone
std::string WithParam(const std::string& bytes, const std::string& name, const std::string& from,
                      const std::string& to) {
  auto field = [](const std::string& s) {
    std::string out(4, '\0');
    const uint32_t n = static_cast<uint32_t>(s.size());
    std::memcpy(out.data(), &n, 4);
    return out + s;
  };
  const std::string key = field(name) + field(from);
  const size_t at = bytes.find(key);
  EXPECT_NE(at, std::string::npos) << name << " = " << from << " not found";
  EXPECT_EQ(from.size(), to.size());
  if (at == std::string::npos) return bytes;
  std::string out = bytes;
  out.replace(at + 4 + name.size() + 4, from.size(), to);
  const uint32_t crc = Crc32(out, 20, out.size() - 4);
  std::memcpy(out.data() + out.size() - 4, &crc, 4);
  return out;
}

TEST_F(LearnerIo, InconsistentContentIsRefused) {
  const Learner L = MidStream();
  const std::string bytes = L.Serialize();
  // the checksum is the standard CRC-32 of the payload (so the edits below pass it)
  uint32_t stored;
  std::memcpy(&stored, bytes.data() + bytes.size() - 4, 4);
  ASSERT_EQ(stored, Crc32(bytes, 20, bytes.size() - 4));
  ASSERT_EQ(Crc32("123456789", 0, 9), 0xCBF43926u);
  // an unchanged edit loads
  EXPECT_TRUE(Learner::Deserialize(WithParam(bytes, "gp", "0.0025", "0.0025")) == L);
  // a parameter out of range
  std::string msg = LoadFails(L, WithParam(bytes, "gp", "0.0025", "7.0025"));
  EXPECT_NE(msg.find("gp"), std::string::npos) << msg;
  // more prototypes than the bound
  msg = LoadFails(L, WithParam(bytes, "max_prototypes", "60", "10"));
  EXPECT_NE(msg.find("max_prototypes"), std::string::npos) << msg;
  // a smoothing buffer longer than its parameter
  msg = LoadFails(L, WithParam(bytes, "smoothing", "5", "3"));
  EXPECT_NE(msg.find("buffer"), std::string::npos) << msg;
  // a cube of 40 cm no longer holds the prototypes
  msg = LoadFails(L, WithParam(bytes, "grid", "50", "10"));
  EXPECT_NE(msg.find("outside the cube"), std::string::npos) << msg;
  // a value that is not a number
  msg = LoadFails(L, WithParam(bytes, "delay", "50", "5x"));
  EXPECT_NE(msg.find("delay"), std::string::npos) << msg;
}

}  // namespace
}  // namespace sticky::learning
