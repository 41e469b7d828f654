// Scenario files: what the virtual partner does during a run, as a TOML file of time segments.
//
// Frame W is the robot's: x to the robot's left, y up, z forward (toward the partner), origin
// at the sacrum; metres, seconds, newtons. Layout (every key optional unless marked):
//
//   name = "circle"                  # default: the file's stem
//   description = "..."
//   seconds = 120                    # default run length, (0, 86400]
//   seed = 1                         # default seed, integer >= 0
//   [partner]
//   push = 4.0                       # N, the light push along the palm normal, [0, 30]
//   recenter_gain = 0.5              # how strongly the hand keeps to the palm's middle, [0, 1]
//   stance_stiffness = 0             # N/m, following: the push grows as the palm comes nearer
//   delay = 0.1                      # s, following: how late the partner answers the palm
//   tremor = 0.001                   # m, the tremor on its hand (the session's when absent)
//   face = [0.05, 0.55, 0.80]        # the partner's face and right shoulder (gaze, drawing)
//   shoulder = [0.20, 0.42, 0.78]
//   [set]                            # controller/learner parameters, name = number|bool|string
//   gp = 0.003                       # kept as text in file order (bools as 1/0)
//   [[segment]]                      # one per phase of the run, in time order
//   at = 0                           # required: start, s; the first is 0, then increasing
//   mode = "lead"                    # required: lead | follow | away | shove
//   blend = 1.0                      # s, smoothstep from the previous segment's command [0, 30]
//   push = 4.0                       # lead, follow, shove: overrides [partner].push
//   # lead only: the path the intended contact point follows
//   path = "circle"                  # circle | ellipse | figure-eight | torsion-loop | csv
//   center = [0.18, 0.28, 0.30]
//   radius = 0.10                    # circle, figure-eight (half-width), torsion-loop: (0, 0.5]
//   height = 0.04                    # torsion-loop z amplitude, [0, 0.5]
//   radius_y = 0.06                  # ellipse half-height, (0, 0.5]
//   tilt = 0.3                       # rad, the plane turned about x, top toward the partner
//   period = 6.0                     # s per lap at speed 1 (not csv), [0.5, 600]
//   speed = 1.0                      # rate multiplier, (0, 10]
//   direction = 1                    # 1 or -1, see PathSpec::direction
//   drift_to = [0.26, 0.36, 0.26]    # the centre moves here linearly over drift_seconds
//   drift_seconds = 120              # (0, 86400], required with drift_to and only with it
//   csv = "hand.csv"                 # csv: t,x,y,z file relative to this file; "" = --partner-csv
//   recenter = true                  # csv: move the recording's mean to center
//   scale = 1.0                      # csv: about the mean, (0, 1000]
//   time_scale = 1.0                 # csv: > 1 slows it down, (0, 100]
//   loop = true                      # csv: repeat (joined smoothly) or hold the last point
//   away_distance = 0.25             # away only: retreat along the palm normal, [0, 1]
//   shove_distance = 0.30            # shove only: target depth behind the palm, [0, 1]
//   shove_seconds = 0.3              # shove only: how long the shove lasts, (0, 30]
//
// A lead segment's path keys default to the previous lead segment's path, its centre where
// that segment left it (after its drift), so a drift can carry on from the last one. Keys that
// do nothing for a segment's mode or path kind are errors, as are unknown keys, wrong types,
// NaN or infinite numbers, and values out of range; every message reads "file:line: problem".
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "sticky/core/error.h"

namespace sticky::scenarios {

enum class PartnerMode { kLead, kFollow, kAway, kShove };
/// "lead", "follow", "away", "shove".
std::string_view ModeName(PartnerMode mode);

enum class PathKind { kCircle, kEllipse, kFigureEight, kTorsionLoop, kCsv };
/// "circle", "ellipse", "figure-eight", "torsion-loop", "csv".
std::string_view PathKindName(PathKind kind);

/// The path a leading partner's intended contact point follows. Its phase counts laps; paths
/// at the same phase and centre agree in x and y (the circle, the torsion loop) so a lead
/// segment can change the path kind, period or speed without a jump.
struct PathSpec {
  PathKind kind = PathKind::kCircle;
  Eigen::Vector3d center{0.18, 0.28, 0.30};
  /// m; circle: radius, ellipse: half-width, figure eight: half-width (x = r sin a,
  /// y = r sin a cos a), torsion loop: radius (TorsionLoop of paths.h).
  double radius = 0.10;
  double height = 0.04;    ///< torsion loop z amplitude, m
  double radius_y = 0.06;  ///< ellipse half-height, m
  /// rad: the loop's plane turned about the x axis through its centre, its top toward the
  /// partner for a positive tilt (a loop with depth); not for csv.
  double tilt = 0.0;
  double period = 6.0;  ///< s per lap at speed 1 (csv: the recording's length times time_scale)
  double speed = 1.0;   ///< multiplies the rate of going round (1 = one lap per period)
  /// +1: from +x (the robot's left, the partner's right) toward +y (up) first, which is
  /// counter-clockwise seen by the partner and clockwise seen by the robot; -1 reverses
  /// (a csv recording then plays backwards).
  int direction = +1;
  /// kCsv: a t,x,y,z file, resolved against the scenario file's folder when parsed (kept as
  /// given when absolute); "" = must come from the command line (--partner-csv).
  std::string csv;
  bool recenter = true;     ///< kCsv: move the recording's mean position to `center`
  double scale = 1.0;       ///< kCsv: scale about its mean
  double time_scale = 1.0;  ///< kCsv: > 1 slows it down
  /// kCsv: repeat from the start at the end, the last moments bent toward the start so that
  /// the join does not jump; false: hold the last point.
  bool loop = true;
};

struct Segment {
  double at = 0;  ///< s, start; the first is 0, the rest strictly increasing
  PartnerMode mode = PartnerMode::kLead;
  PathSpec path;  ///< lead only
  /// lead: the path's centre moves linearly from path.center to drift_to over drift_seconds
  /// from `at`, then stays there.
  std::optional<Eigen::Vector3d> drift_to;
  double drift_seconds = 0;
  /// s: the command blends (smoothstep) from the previous segment's command, still evaluated
  /// live, to this one's; for the first segment, from holding the hand where it is. Shove
  /// segments start at once (0).
  double blend = 1.0;
  double push = -1;              ///< N; lead, follow, shove: along the palm normal; < 0: default
  double away_distance = 0.25;   ///< away: how far the hand retreats along the palm normal, m
  double shove_distance = 0.30;  ///< shove: target depth behind the palm (about k d newtons), m
  double shove_seconds = 0.3;    ///< shove: how long before the hand relaxes to following
  int line = 0;                  ///< the line of its [[segment]] header, for messages

  /// The path's centre at time t, the drift applied (path.center before `at`).
  Eigen::Vector3d CenterAt(double t) const;
};

/// The partner's body, for the robot's gaze and for drawing.
struct Stance {
  Eigen::Vector3d face{0.05, 0.55, 0.80};
  Eigen::Vector3d shoulder{0.20, 0.42, 0.78};  ///< right shoulder (touching the left hand)
};

struct Scenario {
  std::string name, description;
  std::string source;          ///< the file it came from
  double seconds = 120;        ///< default run length
  uint64_t seed = 1;           ///< default seed
  double push = 4.0;           ///< N, default light push
  double recenter_gain = 0.5;  ///< how strongly the hand keeps to the palm's middle (0..1)
  /// N/m: following, the partner pushes harder by this much per metre the robot's palm comes
  /// nearer than where the game was (the palm's mean over the last lap led): a person keeping
  /// its arm at a comfortable reach. 0: a steady light press.
  double stance_stiffness = 0.0;
  /// s: following, the partner answers what it feels of the palm (where it is, which way it
  /// faces, how it moves) this late: a person's reaction time. Its own hand it knows at once.
  double delay = 0.0;
  static constexpr double kMaxDelay = 1.0;
  /// m: the standard deviation per axis of the tremor on the partner's hand (low-passed
  /// Gaussian noise, game::SessionConfig); < 0: the session's own.
  double tremor = -1.0;
  static constexpr double kMaxTremor = 0.02;
  Stance stance;
  std::vector<Segment> segments;
  /// [set]: controller and learner parameters as name and value text, in file order; the
  /// consumer checks the names (set_lines[i] is the line of set[i], for its messages).
  std::vector<std::pair<std::string, std::string>> set;
  std::vector<int> set_lines;

  /// Some csv segment has no file (csv == ""): the recording must come from the command line.
  bool NeedsCsv() const;
  /// The segment running at time t (the last one with at <= t; 0 before the start).
  int SegmentAt(double t) const;
  /// The push of segment i: its own, or the scenario's default.
  double PushOf(int i) const;
};

/// A malformed scenario: the message reads "file:line: problem" (the line where known).
class ScenarioError : public core::Error {
 public:
  using core::Error::Error;
};

/// Reads and checks a scenario file; a missing file gives "path: cannot open ...".
Scenario LoadScenario(const std::string& path);
/// Parses scenario text; `source` names it in messages and anchors relative csv paths.
Scenario ParseScenario(const std::string& text, const std::string& source);

/// NAME as a file path when it names an existing file or ends with .toml, else
/// scenarios_dir/NAME.toml; throws ScenarioError listing the known names when neither exists.
std::string ResolveScenario(const std::string& name_or_path, const std::string& scenarios_dir);
/// The sorted stems of the *.toml files in a folder (empty when the folder is absent).
std::vector<std::string> ScenarioNames(const std::string& scenarios_dir);

}  // namespace sticky::scenarios
