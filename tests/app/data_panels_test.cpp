// The data panels without a window (ImGui with no backend): the memory's Save (a loadable
// file; a failed save keeps the old file byte-identical), Load (the running parameters kept;
// a missing or malformed file keeps the memory) and Clear; the CSV log (exactly the headless
// header and rows, renamed into place when it stops); the frames' schedule by simulated time;
// and the panels' buttons doing these things.
#include "sticky/gui/data_panels.h"

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <imgui.h>

#include <imgui_internal.h>
#include "headless_imgui.h"
#include "sticky/io/outputs.h"

#include "humanoid.h"
#include "sticky/learning/learner.h"
#include "sticky/robot/robot_model.h"
#include "sticky/scenarios/scenario.h"

namespace {

namespace fs = std::filesystem;
using namespace sticky::gui;
using sticky::learning::Learner;

const std::string kSrc = STICKY_SOURCE_DIR;

std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
void WriteBytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

class DataPanels : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("sticky_data_panels_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    cfg_.scenario = sticky::scenarios::LoadScenario(kSrc + "/assets/scenarios/circle.toml");
    session_ = std::make_unique<sticky::game::Session>(model_, cfg_);
  }
  void TearDown() override {
    session_.reset();
    fs::remove_all(dir_);
  }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  std::set<std::string> Listing() const {
    std::set<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_)) names.insert(e.path().filename().string());
    return names;
  }
  void Run(double seconds) {
    while (session_->Time() < seconds - 1e-9) session_->Step();
  }
  size_t Prototypes() const { return session_->Controller().Learner().Memory().Size(); }

  sticky::robot::RobotModel model_ = sticky::testing::Humanoid();
  sticky::game::SessionConfig cfg_;
  std::unique_ptr<sticky::game::Session> session_;
  fs::path dir_;
};

TEST_F(DataPanels, SaveWritesALoadableFile) {
  Run(8.0);
  ASSERT_GT(Prototypes(), 0u);
  const std::string path = Path("memory.bin");
  const Outcome o = SaveMemory(*session_, path);
  EXPECT_TRUE(o.ok) << o.message;
  EXPECT_NE(o.message.find(path), std::string::npos) << o.message;
  Learner loaded(cfg_.learner);
  loaded.Load(path);
  EXPECT_TRUE(loaded.Memory() == session_->Controller().Learner().Memory());
  EXPECT_EQ(Listing(), std::set<std::string>{"memory.bin"}) << "no temporary left";
}

TEST_F(DataPanels, AFailedSaveKeepsTheOldFileByteIdentical) {
  Run(2.0);
  const std::string path = Path("memory.bin");
  WriteBytes(path, "the old memory, byte for byte");
  // the temporary beside it cannot be made (a folder stands in its way): the save fails
  // before the rename, the old file stays
  const std::string tmp = sticky::io::TemporaryName(path);
  fs::create_directories(tmp);
  const Outcome o = SaveMemory(*session_, path);
  EXPECT_FALSE(o.ok);
  EXPECT_NE(o.message.find("memory.bin"), std::string::npos) << o.message;
  EXPECT_EQ(ReadBytes(path), "the old memory, byte for byte");
  fs::remove(tmp);
  // a folder that does not exist, a path that is a folder: an error, nothing else changes
  EXPECT_FALSE(SaveMemory(*session_, Path("absent/memory.bin")).ok);
  fs::create_directories(dir_ / "taken" / "inside");
  EXPECT_FALSE(SaveMemory(*session_, Path("taken")).ok);
  EXPECT_TRUE(fs::is_directory(dir_ / "taken" / "inside"));
  EXPECT_FALSE(SaveMemory(*session_, "").ok);
  EXPECT_EQ(Listing(), (std::set<std::string>{"memory.bin", "taken"}));
  EXPECT_EQ(ReadBytes(path), "the old memory, byte for byte");
}

TEST_F(DataPanels, LoadReplacesTheMemoryAndKeepsTheRunningParameters) {
  Run(8.0);
  const std::string path = Path("memory.bin");
  ASSERT_TRUE(SaveMemory(*session_, path).ok);
  const Learner saved = session_->Controller().Learner();
  ASSERT_GT(saved.Memory().Size(), 0u);
  // a new game with a live edit of a parameter
  session_ = std::make_unique<sticky::game::Session>(model_, cfg_);
  Run(1.0);
  auto live = session_->Controller().Learner().Params();
  live.gp = 0.125;
  session_->Controller().Learner().SetParams(live);
  const Outcome o = LoadMemory(*session_, path);
  EXPECT_TRUE(o.ok) << o.message;
  EXPECT_TRUE(session_->Controller().Learner().Memory() == saved.Memory());
  EXPECT_EQ(session_->Controller().Learner().Params(), live) << "the running parameters";
  Run(3.0);
  EXPECT_TRUE(session_->Summarize().finite);
}

TEST_F(DataPanels, AMissingOrMalformedFileKeepsTheMemory) {
  Run(3.0);
  const std::string before = session_->Controller().Learner().Serialize();
  const Outcome missing = LoadMemory(*session_, Path("none.bin"));
  EXPECT_FALSE(missing.ok);
  EXPECT_NE(missing.message.find("none.bin"), std::string::npos) << missing.message;
  WriteBytes(Path("bad.bin"), "not a memory at all");
  EXPECT_FALSE(LoadMemory(*session_, Path("bad.bin")).ok);
  // a real memory, truncated
  ASSERT_TRUE(SaveMemory(*session_, Path("good.bin")).ok);
  const std::string good = ReadBytes(Path("good.bin"));
  WriteBytes(Path("cut.bin"), good.substr(0, good.size() / 2));
  EXPECT_FALSE(LoadMemory(*session_, Path("cut.bin")).ok);
  EXPECT_EQ(session_->Controller().Learner().Serialize(), before);
}

// Reset's "keep what it learnt": the new game starts from the old one's memory, with the
// new game's parameters; a memory they cannot take leaves the new learner as it was
TEST_F(DataPanels, AResetCanCarryTheLearntMemoryIntoTheNewGame) {
  Run(8.0);
  const size_t learnt = Prototypes();
  ASSERT_GT(learnt, 10u);
  sticky::game::Session next(model_, cfg_);
  EXPECT_EQ(next.Controller().Learner().Memory().Size(), 0u);
  const Outcome o = CarryMemory(*session_, next);
  ASSERT_TRUE(o.ok) << o.message;
  EXPECT_EQ(next.Controller().Learner().Memory().Size(), learnt);
  EXPECT_NE(o.message.find(std::to_string(learnt)), std::string::npos) << o.message;
  // other voxels: refused, nothing changed
  sticky::game::SessionConfig other = cfg_;
  other.learner.voxel *= 2;
  sticky::game::Session odd(model_, other);
  EXPECT_FALSE(CarryMemory(*session_, odd).ok);
  EXPECT_EQ(odd.Controller().Learner().Memory().Size(), 0u);
}

TEST_F(DataPanels, ClearForgetsEveryPrototype) {
  Run(8.0);
  const size_t n = Prototypes();
  ASSERT_GT(n, 0u);
  const Outcome o = ClearMemory(*session_);
  EXPECT_TRUE(o.ok);
  EXPECT_NE(o.message.find(std::to_string(n)), std::string::npos) << o.message;
  EXPECT_EQ(Prototypes(), 0u);
}

// the log: the header and the rows exactly as `play` writes them, in place only at the stop
TEST_F(DataPanels, TheCsvLogIsTheHeadlessFormatRenamedIntoPlaceAtTheStop) {
  const std::string path = Path("log.csv");
  WriteBytes(path, "an older log");
  CsvRecorder log;
  Outcome o = StartLog(log, path);
  ASSERT_TRUE(o.ok) << o.message;
  EXPECT_TRUE(log.Recording());
  std::string expected = sticky::game::Session::CsvHeader();
  while (session_->Time() < 3.0 - 1e-9) {
    if (session_->Step()) {
      log.Add(session_->LastRow());
      expected += sticky::game::Session::CsvRow(session_->LastRow());
    }
  }
  EXPECT_EQ(log.Rows(), 30u);
  EXPECT_EQ(ReadBytes(path), "an older log") << "not yet in place";
  o = StopLog(log);
  EXPECT_TRUE(o.ok) << o.message;
  EXPECT_NE(o.message.find("30 rows"), std::string::npos) << o.message;
  EXPECT_FALSE(log.Recording());
  EXPECT_EQ(ReadBytes(path), expected);
  EXPECT_EQ(Listing(), std::set<std::string>{"log.csv"});
  // rows after the stop go nowhere
  log.Add(session_->LastRow());
  EXPECT_EQ(ReadBytes(path), expected);
}

TEST_F(DataPanels, ALogThatCannotBeWrittenSaysSoAndOneNotStoppedLeavesTheOldFile) {
  CsvRecorder log;
  const Outcome bad = StartLog(log, Path("absent/log.csv"));
  EXPECT_FALSE(bad.ok);
  EXPECT_NE(bad.message.find("absent"), std::string::npos) << bad.message;
  EXPECT_FALSE(log.Recording());
  const std::string path = Path("log.csv");
  WriteBytes(path, "an older log");
  {
    CsvRecorder dropped;
    ASSERT_TRUE(StartLog(dropped, path).ok);
    dropped.Add(session_->LastRow());
  }
  EXPECT_EQ(ReadBytes(path), "an older log");
  EXPECT_EQ(Listing(), std::set<std::string>{"log.csv"}) << "no temporary left";
}

// a reset used to end the log silently: the rows so far stay in log.csv, the game goes on in
// log-2.csv, then log-3.csv, each said in the status line
TEST_F(DataPanels, AResetKeepsTheLogAndGoesOnInANumberedFile) {
  const std::string path = Path("log.csv");
  CsvRecorder log;
  ASSERT_TRUE(StartLog(log, path).ok);
  for (int i = 0; i < 500; ++i)
    if (session_->Step()) log.Add(session_->LastRow());
  Outcome o = ContinueLog(log);
  ASSERT_TRUE(o.ok) << o.message;
  EXPECT_NE(o.message.find("wrote 10 rows to " + path), std::string::npos) << o.message;
  EXPECT_NE(o.message.find(Path("log-2.csv")), std::string::npos) << o.message;
  EXPECT_EQ(log.Path(), Path("log-2.csv"));
  const std::string first = ReadBytes(path);
  EXPECT_EQ(std::count(first.begin(), first.end(), '\n'), 11);
  for (int i = 0; i < 250; ++i)
    if (session_->Step()) log.Add(session_->LastRow());
  ASSERT_TRUE(ContinueLog(log).ok);
  EXPECT_EQ(log.Path(), Path("log-3.csv"));
  ASSERT_TRUE(StopLog(log).ok);
  const std::string second = ReadBytes(Path("log-2.csv"));
  EXPECT_EQ(std::count(second.begin(), second.end(), '\n'), 6);
  EXPECT_EQ(Listing(), (std::set<std::string>{"log.csv", "log-2.csv", "log-3.csv"}));
  EXPECT_TRUE(ContinueLog(log).message.empty()) << "not logging: nothing to go on";
}

TEST_F(DataPanels, NumberedNamesSkipWhatIsThere) {
  EXPECT_EQ(NumberedPath(Path("log.csv")), Path("log-2.csv"));
  WriteBytes(Path("log-2.csv"), "x");
  WriteBytes(Path("log-3.csv"), "x");
  EXPECT_EQ(NumberedPath(Path("log.csv")), Path("log-4.csv"));
  EXPECT_EQ(NumberedPath(Path("log-3.csv")), Path("log-4.csv")) << "not log-3-2.csv";
  EXPECT_EQ(NumberedPath(Path("run-7")), Path("run-8"));
  EXPECT_EQ(NumberedPath("plain.csv"), "plain-2.csv");
}

TEST(FrameScheduleTest, PicksFramesBySimulatedTime) {
  // 30 Hz at 500 Hz: 16.67 steps a frame, frame n at the step nearest n / 30 s
  FrameSchedule s(30, 0.002);
  std::vector<uint64_t> due;
  for (int i = 0; i < 1000; ++i)
    if (s.AfterStep()) due.push_back(s.Steps());
  ASSERT_EQ(due.size(), 60u) << "two simulated seconds";
  EXPECT_EQ(due[0], 17u);
  EXPECT_EQ(due[1], 33u);
  EXPECT_EQ(due[2], 50u);
  EXPECT_EQ(due.back(), 1000u);
  // faster than the steps: one frame a step
  FrameSchedule every(1000, 0.002);
  int n = 0;
  for (int i = 0; i < 10; ++i) n += every.AfterStep();
  EXPECT_EQ(n, 10);
}

// the panels themselves: drawn with no backend, their buttons pressed through ImGui's
// ActivateItem (the next frame presses the item, as a click would)
class DataPanelsUi : public DataPanels {
 protected:
  void SetUp() override {
    DataPanels::SetUp();
    imgui_.emplace();
  }
  void TearDown() override {
    imgui_.reset();
    DataPanels::TearDown();
  }
  std::optional<sticky::testing::HeadlessImGui> imgui_;
  // one frame of the three panels (expanded: they start collapsed)
  PanelRequests Frame() {
    ImGui::NewFrame();
    for (const char* name : {"Memory", "Record"}) ImGui::SetWindowCollapsed(name, false);
    PanelRequests req;
    PlotsPanel(history_);
    MemoryPanel(*session_, memory_);
    RecordPanel(log_, frames_, record_, req);
    ImGui::Render();
    return req;
  }
  // presses `label` in `window`: the item is activated during one frame, pressed in the next
  PanelRequests Press(const char* window, const char* label) {
    ImGui::NewFrame();
    ImGuiWindow* w = ImGui::FindWindowByName(window);
    EXPECT_NE(w, nullptr) << window;
    if (w) ImGui::ActivateItem(w->GetID(label));
    PanelRequests req;
    PlotsPanel(history_);
    MemoryPanel(*session_, memory_);
    RecordPanel(log_, frames_, record_, req);
    ImGui::Render();
    const PanelRequests pressed = Frame();
    return pressed;
  }

  History history_;
  MemoryPanelState memory_;
  RecordPanelState record_;
  CsvRecorder log_;
  FrameRecordingInfo frames_;
};

TEST_F(DataPanelsUi, DrawAndAskForNothingUntouched) {
  Run(2.0);
  for (int i = 0; i < 20; ++i) {
    HistorySample s;
    s.t = i * 0.1;
    s.force_n = 3 + 0.1 * i;
    history_.Push(s);
  }
  for (int frame = 0; frame < 4; ++frame) {
    const PanelRequests req = Frame();
    EXPECT_TRUE(req.screenshot.empty());
    EXPECT_FALSE(req.frames_start || req.frames_stop);
    if (frame > 0) {
      EXPECT_GT(ImGui::GetDrawData()->TotalVtxCount, 100);
    }
  }
  for (const char* name : {"Plots", "Memory", "Record"})
    EXPECT_NE(ImGui::FindWindowByName(name), nullptr) << name;
  EXPECT_FALSE(log_.Recording());
  EXPECT_TRUE(memory_.status.message.empty());
}

TEST_F(DataPanelsUi, TheMemoryButtonsSaveLoadAndClear) {
  Run(8.0);
  memory_.path = Path("memory.bin");
  for (int i = 0; i < 3; ++i) Frame();
  Press("Memory", "Save");
  EXPECT_TRUE(memory_.status.ok) << memory_.status.message;
  ASSERT_TRUE(fs::exists(memory_.path));
  const size_t n = Prototypes();
  Press("Memory", "Clear");
  EXPECT_EQ(Prototypes(), 0u);
  Press("Memory", "Load");
  EXPECT_TRUE(memory_.status.ok) << memory_.status.message;
  EXPECT_EQ(Prototypes(), n);
  memory_.path = Path("none.bin");
  Press("Memory", "Load");
  EXPECT_FALSE(memory_.status.ok);
  EXPECT_EQ(Prototypes(), n) << "kept";
}

TEST_F(DataPanelsUi, TheRecordPanelLogsAndAsksForTheScreenshotAndTheFrames) {
  record_.csv_path = Path("log.csv");
  for (int i = 0; i < 3; ++i) Frame();
  Press("Record", "log CSV");
  EXPECT_TRUE(log_.Recording()) << record_.status.message;
  while (session_->Time() < 1.0 - 1e-9)
    if (session_->Step()) log_.Add(session_->LastRow());
  Press("Record", "log CSV");
  EXPECT_FALSE(log_.Recording());
  EXPECT_TRUE(record_.status.ok) << record_.status.message;
  const std::string csv = ReadBytes(record_.csv_path);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 11) << "the header and 10 rows";

  // again with the same name: asked first, the file untouched until the answer
  Press("Record", "log CSV");
  EXPECT_FALSE(log_.Recording()) << "not started over the file";
  EXPECT_FALSE(ImGui::GetCurrentContext()->OpenPopupStack.empty()) << "asked";
  EXPECT_EQ(record_.csv_alternative, Path("log-2.csv"));
  ImGuiWindow* ask = ImGui::FindWindowByName("Replace the log?");
  ASSERT_NE(ask, nullptr);
  Press("Replace the log?", ("Write " + Path("log-2.csv")).c_str());
  EXPECT_TRUE(log_.Recording());
  EXPECT_EQ(log_.Path(), Path("log-2.csv"));
  EXPECT_EQ(ReadBytes(Path("log.csv")), csv) << "the first log kept";
  Press("Record", "log CSV");
  EXPECT_FALSE(log_.Recording());
  EXPECT_TRUE(ImGui::GetCurrentContext()->OpenPopupStack.empty());

  record_.screenshot_path = Path("shot.png");
  EXPECT_EQ(Press("Record", "Screenshot").screenshot, Path("shot.png"));

  // PNG frames: asked of the app
  EXPECT_TRUE(Press("Record", "Start frames").frames_start);
  // an mp4 without ffmpeg: said, not asked
  record_.video = true;
  record_.ffmpeg_available = false;
  Frame();
  EXPECT_FALSE(Press("Record", "Start frames").frames_start);
  EXPECT_FALSE(record_.status.ok);
  EXPECT_NE(record_.status.message.find("ffmpeg"), std::string::npos) << record_.status.message;
  // while frames are written: Stop asks to stop
  frames_.active = true;
  frames_.target = "frames";
  Frame();
  EXPECT_TRUE(Press("Record", "Stop frames").frames_stop);
}

}  // namespace
