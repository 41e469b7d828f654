// Streaming a trajectory through a learner and scoring its predictions: shared by the
// `learn` command, the demo, the tests and the benchmarks.
#pragma once

#include <functional>
#include <map>
#include <vector>

#include "sticky/learning/learner.h"

namespace sticky::learning {

struct StreamResult {
  size_t samples = 0;
  size_t matched = 0;               ///< one-step predictions that used a stored prototype
  std::map<int, double> error_sum;  ///< horizon -> summed error (m) where truth is known
  std::map<int, size_t> error_count;
  std::vector<double> sample_us;  ///< observe + one-step predict, per sample (if timed)
  double MeanError(int h) const;
  double MatchedFraction() const { return samples ? double(matched) / double(samples) : 0.0; }
};

struct StreamOptions {
  int horizon = 10;                      ///< rollout length after each sample (0: none)
  std::vector<int> scored = {1, 5, 10};  ///< horizons whose mean error is kept
  size_t score_from = 0;                 ///< first step whose errors count
  bool time = false;                     ///< measure observe + one-step predict per sample
  /// called for each rollout step: (step, h, prediction)
  std::function<void(size_t, int, const Prediction&)> on_prediction;
};

/// Observes each sample in turn; after sample `step` rolls out predictions of samples
/// step+1 .. step+horizon and scores them against the samples where they exist.
StreamResult Stream(Learner& learner, const std::vector<Vec3>& samples, const StreamOptions& opt);

/// Feeds the learner its own one-step prediction `count` times (learning normally), as if the
/// contact force were always balanced (the paper's Fig. 5); returns the generated samples.
std::vector<Vec3> Generate(Learner& learner, size_t count);

/// How a generated path (Generate) compares with the learned one, over generated[from..]:
/// the median and largest distance to the polyline through the learned samples, and the
/// generated mean speed as a fraction of the learned mean speed (both from chords of a few
/// samples).
struct GenerationScore {
  double median_m = 0.0;
  double max_m = 0.0;
  double speed_ratio = 0.0;
};
GenerationScore ScoreGeneration(const std::vector<Vec3>& learned,
                                const std::vector<Vec3>& generated, size_t from);

/// Mean error of constant-velocity extrapolation p_j + h (p_j - p_{j-1}) at horizon h, over
/// the same steps Stream scores.
double ConstantVelocityError(const std::vector<Vec3>& samples, int h, size_t score_from = 0);

/// The q-quantile (0..1) of values (copied and partially sorted).
double Quantile(std::vector<double> values, double q);

}  // namespace sticky::learning
