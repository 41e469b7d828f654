// The data panels: Plots (the last seconds of the game), Memory (save, load and clear the
// running learner's memory) and Record (the CSV log, a screenshot, frames as PNGs or an mp4).
// What needs no GL is done here at once (memory, the CSV log); the screenshot and the frames
// need the window's pixels and go to the app as PanelRequests. Errors and successes are one
// status line in the panel: nothing here throws out of the frame.
#pragma once

#include <string>

#include "sticky/game/session.h"
#include "sticky/gui/history.h"
#include "sticky/gui/panels.h"
#include "sticky/gui/recorder.h"

namespace sticky::gui {

/// What an action did: the panel's status line.
struct Outcome {
  bool ok = false;
  std::string message;
};

/// Saves the running learner (its whole state) to path through a temporary file: a failed
/// save leaves the file that was there as it was.
Outcome SaveMemory(const game::Session& session, const std::string& path);
/// Replaces the running learner's memory by the file's, keeping the running learner
/// parameters; a missing, malformed or otherwise shaped file changes nothing.
Outcome LoadMemory(game::Session& session, const std::string& path);
/// A reset that keeps what the robot learnt: `from`'s whole memory into `to`'s learner, with
/// `to`'s parameters (a memory the new parameters cannot take is refused, `to` unchanged).
Outcome CarryMemory(const game::Session& from, game::Session& to);
/// Forgets every prototype (a fresh learner with the running parameters).
Outcome ClearMemory(game::Session& session);

/// Starts or stops the CSV log (the headless format; renamed into place when it stops).
Outcome StartLog(CsvRecorder& log, const std::string& path);
Outcome StopLog(CsvRecorder& log);
/// A reset while logging: the log so far kept where it is, the rows from now on in the next
/// numbered file beside it (NumberedPath), both said in the one status line.
Outcome ContinueLog(CsvRecorder& log);

struct MemoryPanelState {
  std::string path = "memory.bin";  ///< what `play --save-memory` writes
  Outcome status;
};

/// What the app's frame recording is doing, for the Record panel to show.
struct FrameRecordingInfo {
  bool active = false;
  int frames = 0;
  std::string target;  ///< the folder or the video
};

struct RecordPanelState {
  std::string csv_path = "log.csv";
  std::string csv_alternative;  ///< the numbered name offered when csv_path is there
  std::string screenshot_path = "screenshot.png";
  bool video = false;  ///< frames as an mp4 (else a PNG sequence)
  std::string frames_dir = "frames";
  std::string video_path = "video.mp4";
  int frames_hz = 30;            ///< frames per simulated second
  bool ffmpeg_available = true;  ///< the app says (FindFfmpeg)
  Outcome status;
};

/// Force, prediction error, prototypes and knot translations over the kept history.
void PlotsPanel(const History& history);
void MemoryPanel(game::Session& session, MemoryPanelState& state);
/// The log is started and stopped here; the screenshot and the frames are asked of the app.
void RecordPanel(CsvRecorder& log, const FrameRecordingInfo& frames, RecordPanelState& state,
                 PanelRequests& req);

}  // namespace sticky::gui
