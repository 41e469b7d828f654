// The learner on its own: a hand circling 10 cm at 6 s a lap, sampled at 10 Hz with a little
// noise, is learnt for 60 s; then the learner generates the loop from memory for 30 s (each
// prediction fed back as the next sample), and the program prints how far the generated path
// stays from the circle and how fast it goes round. Exit 0 when the median is within 2 cm
// and the speed within 20% of the circle's, 1 otherwise.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "sticky/learning/learner.h"

int main() {
  using sticky::learning::Vec3;
  constexpr double kPi = 3.14159265358979323846;
  constexpr double kRadius = 0.10, kLap = 6.0, kRate = 10.0;
  const Vec3 centre(0.2, 0.3, 0.3);
  auto circle = [&](double t) {
    const double a = 2 * kPi * t / kLap;
    return Vec3(centre + kRadius * Vec3(std::cos(a), std::sin(a), 0.0));
  };

  sticky::learning::LearnerParams params;  // the improved variant, as the game plays it
  sticky::learning::Learner learner(params);
  std::mt19937 rng(1);
  std::normal_distribution<double> noise(0.0, 0.002);
  int samples = 0;
  for (; samples < 60 * kRate; ++samples)
    learner.Observe(circle(samples / kRate) + Vec3(noise(rng), noise(rng), noise(rng)));

  // generated: the learner's own prediction is its next sample
  std::vector<double> off;
  double path = 0;
  Vec3 last = learner.Start().p0;
  for (int i = 0; i < 30 * kRate; ++i) {
    const Vec3 p = learner.PredictNext().p;
    learner.Observe(p);
    path += (p - last).norm();
    last = p;
    const Vec3 r = p - centre;
    off.push_back(std::hypot(std::hypot(r.x(), r.y()) - kRadius, r.z()));
  }
  std::sort(off.begin(), off.end());
  const double median = off[off.size() / 2], worst = off.back();
  const double speed = path / 30.0 / (2 * kPi * kRadius / kLap);
  std::printf(
      "prototypes %zu, generated 30 s: median %.2f cm, max %.2f cm off the circle, "
      "%.0f%% of its speed\n",
      learner.Memory().Size(), 100 * median, 100 * worst, 100 * speed);
  return std::isfinite(worst) && median < 0.02 && std::abs(speed - 1.0) < 0.2 ? 0 : 1;
}
