// What bench_learner and bench_search share: a long hand-like session and filling a learner's
// memory from it (defined in bench_common.cpp).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "sticky/learning/learner.h"
#include "sticky/learning/memory.h"

namespace sticky::bench {

/// A torsion loop whose centre drifts slowly, 2 mm noise, at 10 Hz; spread scales the drift.
std::vector<Eigen::Vector3d> DriftingSession(size_t count, uint32_t seed, double spread);
/// Feeds session[*next..] until the memory holds target prototypes; false if it never does.
bool FillTo(learning::Learner& learner, const std::vector<Eigen::Vector3d>& session, size_t target,
            size_t* next);
/// One line describing how a memory is spread over the grid.
std::string Describe(const learning::PrototypeMemory& memory, const learning::LearnerParams& p);

}  // namespace sticky::bench
