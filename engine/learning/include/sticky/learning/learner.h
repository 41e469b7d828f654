// The online trajectory learner of the paper's section 2: observe samples, learn prototypes,
// predict where the trajectory goes next.
#pragma once

#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "sticky/learning/memory.h"
#include "sticky/learning/params.h"
#include "sticky/learning/prototype.h"

namespace sticky::learning {

/// One predicted sample.
struct Prediction {
  Vec3 p = Vec3::Zero();
  bool matched = false;   ///< a stored prototype was used (else extrapolated)
  uint32_t slot = kNone;  ///< the matched prototype
  float d = 0.0f;         ///< its distance
  bool operator==(const Prediction& o) const {
    return p == o.p && matched == o.matched && slot == o.slot && d == o.d;
  }
};

/// Counters that describe what the learner has done.
struct LearnerStats {
  uint64_t samples = 0;   ///< accepted samples (the clock)
  uint64_t rejected = 0;  ///< non-finite or absurdly far samples refused
  uint64_t at_rest = 0;   ///< samples that gave no prototype (a step shorter than kMinStep)
  uint64_t inserted = 0;  ///< prototypes inserted into memory
  uint64_t blended = 0;   ///< prototypes merged into a stored one
  uint64_t outside = 0;   ///< prototypes dropped because they lay outside the cube
  uint64_t searches = 0;  ///< memory searches (prediction and merge)
  uint64_t cut = 0;       ///< searches cut short by the budget
  bool operator==(const LearnerStats&) const = default;
};

/// The start of a rollout: the latest point p0 = p'_j and the two before it.
struct TrajectoryState {
  Vec3 p0 = Vec3::Zero(), p1 = Vec3::Zero(), p2 = Vec3::Zero();
  int points = 0;  ///< how many of p0, p1, p2 are valid (0 to 3)
  bool operator==(const TrajectoryState&) const = default;
};

class Learner {
 public:
  /// Validates the parameters (throws ParamError).
  explicit Learner(const LearnerParams& params);

  /// Feeds one sample (m, robot frame). Non-finite samples, and coordinates beyond
  /// kMaxCoordinate, are refused (counted as rejected, false).
  bool Observe(const Vec3& sample);
  /// The next sample predicted from the current state (cached until the next Observe).
  Prediction PredictNext();
  /// Rolls predictions forward h = 1..horizon, searching memory at every step and learning
  /// nothing. Empty before the first sample.
  std::vector<Prediction> Predict(int horizon);
  /// Exactly what Predict(horizon) would give now, changing nothing (no search counters, no
  /// cached prediction): for drawing the path ahead from a const learner.
  std::vector<Prediction> Rollout(int horizon) const;
  /// The same into *out (cleared first; no allocation once it has the capacity).
  void Rollout(int horizon, std::vector<Prediction>* out) const;
  /// One prediction step of eqs 6-7 (or extrapolation) from an arbitrary state.
  Prediction Step(const TrajectoryState& s);

  /// A gap in the trajectory (the hand was held, frozen or handed over): the smoothing
  /// buffer, the tracker and the cached prediction start again from the next sample, so no
  /// prototype spans the gap. Memory, the delay buffer, the arbiter and the clock are kept.
  void Restart();

  /// Moves the trajectory so far by d (its samples, the tracker, the smoothing and delay
  /// buffers), as if it had been observed there: a run the controller takes back. Memory and
  /// the velocities are kept; a non-finite d changes nothing.
  void Shift(const Vec3& d);

  /// True while the arbiter prefers extrapolation because memory has predicted worse.
  bool MemoryVetoed() const { return veto_; }
  /// Where the rollout starts: the tracker's filtered state, or the last raw samples.
  TrajectoryState Start() const;

  const LearnerParams& Params() const { return params_; }
  /// Changes the parameters of a running learner. Those that shape the memory or the buffers
  /// (voxel, grid, center_*, mp, ma, mp_merge, ma_merge, smoothing, delay, max_prototypes,
  /// literal_match) must stay as they are: a difference throws ParamError naming it.
  void SetParams(const LearnerParams& p);
  const PrototypeMemory& Memory() const { return memory_; }
  const LearnerStats& Stats() const { return stats_; }
  uint64_t Clock() const { return stats_.samples; }
  /// Bytes held by the learner (memory, buffers).
  size_t MemoryBytes() const;

  /// Writes the whole state to path (temporary file, then rename). Throws core::Error.
  void Save(const std::string& path) const;
  /// Replaces the whole state (parameters included) by the file's. A truncated, corrupted,
  /// foreign or inconsistent file throws core::Error and leaves this learner as it was.
  void Load(const std::string& path);
  /// The serialised state (the file's content).
  std::string Serialize() const;
  /// Builds a learner from serialised state; throws core::Error naming the problem.
  static Learner Deserialize(const std::string& bytes, const std::string& what = "memory");

  bool operator==(const Learner& o) const;

 private:
  // the two one-step predictions from a state: from a stored prototype (if one matches)
  // and the trajectory's own extrapolation
  struct Candidates {
    Prediction remembered;
    Prediction extrapolated;
    bool from_memory = false;
    bool operator==(const Candidates&) const = default;
  };
  Candidates Propose(const TrajectoryState& s);
  // Propose without counting: `searched` and `cut` say what the search did
  Candidates Proposed(const TrajectoryState& s, bool* searched, bool* cut) const;
  // the rollout of Predict and Rollout: step(s, h) gives the prediction h from state s
  template <class StepFn>
  void RollForward(int horizon, StepFn step, std::vector<Prediction>* out) const;
  Prediction Choose(const Candidates& c) const;
  Prediction Extrapolate(const TrajectoryState& s) const;
  Vec3 Capped(const Vec3& step) const;
  void Learn(const Prototype& proto);
  void Store(const Prototype& proto);
  // eq 14 with the improved variant's cap (LearnerParams::retention_cap)
  double Retention(double blends) const;
  std::optional<Prototype> Smoothed() const;

  LearnerParams params_;
  PrototypeMemory memory_;
  std::vector<double> smoothing_weights_;
  LearnerStats stats_;
  TrajectoryState raw_;               // last raw samples
  Vec3 x_ = Vec3::Zero();             // tracker position
  Vec3 v_ = Vec3::Zero();             // tracker velocity (m per sample)
  Vec3 v_prev_ = Vec3::Zero();        // tracker velocity one sample earlier
  int tracked_ = 0;                   // samples the tracker has seen (capped at 3)
  std::vector<Prototype> smoothing_;  // newest at the back
  std::deque<Prototype> delay_;       // newest at the back
  double memory_err_ = 0.0;           // arbiter: running mean squared one-step errors
  double extrap_err_ = 0.0;
  bool veto_ = false;               // arbiter: memory has been worse than extrapolation
  std::optional<Candidates> next_;  // cached one-step candidates
};

/// A memory file's bytes with its payload size and CRC set to fit them (a file shorter than
/// the header is returned as it is): for the fuzzer, so that mutated files reach the decoder
/// past the checksum (tests/fuzz).
std::string WithRepairedChecksum(std::string file);

}  // namespace sticky::learning
