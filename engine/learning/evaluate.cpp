#include "sticky/learning/evaluate.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

namespace sticky::learning {

double StreamResult::MeanError(int h) const {
  const auto c = error_count.find(h);
  if (c == error_count.end() || c->second == 0) return 0.0;
  return error_sum.at(h) / static_cast<double>(c->second);
}

StreamResult Stream(Learner& learner, const std::vector<Vec3>& samples, const StreamOptions& opt) {
  using Clock = std::chrono::steady_clock;
  StreamResult res;
  if (opt.time) res.sample_us.reserve(samples.size());
  for (size_t step = 0; step < samples.size(); ++step) {
    const auto t0 = Clock::now();
    learner.Observe(samples[step]);
    const Prediction next = learner.PredictNext();
    if (opt.time)
      res.sample_us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
    ++res.samples;
    if (next.matched) ++res.matched;
    if (opt.horizon <= 0) continue;
    const auto roll = learner.Predict(opt.horizon);
    for (int h = 1; h <= static_cast<int>(roll.size()); ++h) {
      const Prediction& p = roll[static_cast<size_t>(h - 1)];
      if (opt.on_prediction) opt.on_prediction(step, h, p);
      if (step >= opt.score_from && step + static_cast<size_t>(h) < samples.size() &&
          std::find(opt.scored.begin(), opt.scored.end(), h) != opt.scored.end()) {
        res.error_sum[h] += (p.p - samples[step + static_cast<size_t>(h)]).norm();
        ++res.error_count[h];
      }
    }
  }
  return res;
}

std::vector<Vec3> Generate(Learner& learner, size_t count) {
  std::vector<Vec3> out;
  out.reserve(count);
  for (size_t k = 0; k < count; ++k) {
    const Vec3 p = learner.PredictNext().p;
    learner.Observe(p);
    out.push_back(p);
  }
  return out;
}

GenerationScore ScoreGeneration(const std::vector<Vec3>& learned,
                                const std::vector<Vec3>& generated, size_t from) {
  GenerationScore s;
  if (learned.size() < 2 || generated.size() <= from + 1) return s;
  std::vector<double> dist;
  dist.reserve(generated.size() - from);
  for (size_t k = from; k < generated.size(); ++k) {
    const Vec3& q = generated[k];
    double best = std::numeric_limits<double>::infinity();
    for (size_t i = 1; i < learned.size(); ++i) {
      const Vec3 a = learned[i - 1], ab = learned[i] - a;
      const double len2 = ab.squaredNorm();
      const double t = len2 > 0 ? std::clamp((q - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
      best = std::min(best, (a + t * ab - q).squaredNorm());
    }
    dist.push_back(std::sqrt(best));
  }
  s.max_m = *std::max_element(dist.begin(), dist.end());
  s.median_m = Quantile(dist, 0.5);
  // speed from chords over kChord samples, the same estimator for both: the plain path length of
  // a noisy recording would count the noise as motion
  auto speed = [](const std::vector<Vec3>& p, size_t begin) {
    constexpr size_t kChord = 5;
    double sum = 0.0;
    size_t n = 0;
    for (size_t k = begin; k + kChord < p.size(); ++k, ++n) sum += (p[k + kChord] - p[k]).norm();
    return n ? sum / static_cast<double>(n * kChord) : 0.0;
  };
  const double gen_speed = speed(generated, from);
  const double learned_speed = speed(learned, 0);
  s.speed_ratio = learned_speed > 0 ? gen_speed / learned_speed : 0.0;
  return s;
}

double ConstantVelocityError(const std::vector<Vec3>& s, int h, size_t score_from) {
  double sum = 0.0;
  size_t n = 0;
  for (size_t j = std::max<size_t>(score_from, 1); j + static_cast<size_t>(h) < s.size(); ++j) {
    const Vec3 pred = s[j] + h * (s[j] - s[j - 1]);
    sum += (pred - s[j + static_cast<size_t>(h)]).norm();
    ++n;
  }
  return n ? sum / static_cast<double>(n) : 0.0;
}

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  const size_t k =
      std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size() - 1) + 0.5));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

}  // namespace sticky::learning
