// What bench_learner and bench_search share (declared in bench_common.h).
#include "bench_common.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>
#include <string>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "sticky/learning/learner.h"
#include "sticky/learning/memory.h"
#include "sticky/scenarios/paths.h"

namespace sticky::bench {

namespace {
constexpr double kTwoPi = 6.28318530717958647692;
double Wave(double t, double period, double phase) {
  return std::sin(kTwoPi * t / period + phase);
}
}  // namespace

// A partner circling the hand as in Fig. 5 / Fig. 6 of the paper, but never in quite the same
// place: a torsion loop (6 s a lap, about 10 cm/s) whose centre drifts slowly through a box in
// front of the robot, whose radius (7-13 cm) and height (2-6 cm) breathe and whose plane tilts by
// up to +-30 degrees. 2 mm Gaussian noise per axis, 10 Hz. The drift periods are
// incommensurate, so the session keeps reaching new places (merging keeps a loop that stays put
// at about 60 prototypes). spread 1: the centre's box is 40 x 30 x 20 cm (the prototypes then
// cover about 65 x 55 x 40 cm, an arm's comfortable workspace), drifting 0.2-0.5 cm/s (2-3 cm a
// lap); spread 2 doubles the box and the drift speed.
std::vector<Eigen::Vector3d> DriftingSession(size_t count, uint32_t seed, double spread) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.002);
  std::vector<Eigen::Vector3d> out;
  out.reserve(count);
  scenarios::TorsionLoop loop;
  loop.center = Eigen::Vector3d::Zero();
  loop.period = 6.0;
  for (size_t k = 0; k < count; ++k) {
    const double t = static_cast<double>(k) / 10.0;
    const Eigen::Vector3d c(0.08 + spread * 0.20 * Wave(t, 397.0, 0.3),
                            0.30 + spread * 0.15 * Wave(t, 283.0, 1.1),
                            0.40 + spread * 0.10 * Wave(t, 211.0, 2.0));
    loop.radius = 0.10 + 0.03 * Wave(t, 89.0, 0.0);
    loop.height = 0.04 + 0.02 * Wave(t, 151.0, 0.7);
    const Eigen::Matrix3d R =
        (Eigen::AngleAxisd(0.5 * Wave(t, 173.0, 0.0), Eigen::Vector3d::UnitX()) *
         Eigen::AngleAxisd(0.3 * Wave(t, 229.0, 1.3), Eigen::Vector3d::UnitY()))
            .toRotationMatrix();
    out.push_back(c + R * loop.At(t) + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
  }
  return out;
}

bool FillTo(learning::Learner& learner, const std::vector<Eigen::Vector3d>& session, size_t target,
            size_t* next) {
  while (learner.Memory().Size() < target) {
    if (*next >= session.size()) return false;
    learner.Observe(session[(*next)++]);
  }
  return true;
}

std::string Describe(const learning::PrototypeMemory& memory, const learning::LearnerParams& p) {
  const auto slots = memory.ExportSlots();
  const double half = 0.5 * p.grid * p.voxel;
  const double lo[3] = {p.center_x - half, p.center_y - half, p.center_z - half};
  std::unordered_map<int64_t, int> per_voxel;
  double bb_lo[3] = {1e9, 1e9, 1e9}, bb_hi[3] = {-1e9, -1e9, -1e9};
  for (const auto& s : slots) {
    if (!s.alive) continue;
    int64_t key = 0;
    for (int k = 0; k < 3; ++k) {
      const auto c = static_cast<int64_t>(std::floor((s.f[k] - lo[k]) / p.voxel));
      key = key * p.grid + std::clamp<int64_t>(c, 0, p.grid - 1);
      bb_lo[k] = std::min(bb_lo[k], static_cast<double>(s.f[k]));
      bb_hi[k] = std::max(bb_hi[k], static_cast<double>(s.f[k]));
    }
    ++per_voxel[key];
  }
  int most = 0;
  for (const auto& [key, n] : per_voxel) most = std::max(most, n);
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "%zu prototypes in %zu slots, %zu occupied voxels (%.1f per occupied voxel, "
                "at most %d), extent %.0f x %.0f x %.0f cm, %.0f kB allocated",
                memory.Size(), memory.SlotCount(), per_voxel.size(),
                per_voxel.empty() ? 0.0 : double(memory.Size()) / double(per_voxel.size()), most,
                100 * (bb_hi[0] - bb_lo[0]), 100 * (bb_hi[1] - bb_lo[1]),
                100 * (bb_hi[2] - bb_lo[2]), double(memory.MemoryBytes()) / 1024.0);
  return buf;
}

}  // namespace sticky::bench
