// Private to engine/learning: the scalar kernels of the prototype metric, branch-free with
// SSE2 where it is there, and Metric::Eval<K> on them. The search and the brute force
// (voxel_search.cpp) use the same ones, so both give bit for bit the same d
// (Memory.VoxelSearchEqualsBruteForce).
#pragma once

#include <cmath>

#include "sticky/learning/memory.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace sticky::learning {

namespace detail {
// max(x, 0) and clamp(x, -1, 1) without a data-dependent branch (GCC 12 compiles std::max on
// floats into jumps, which mispredict on this data)
inline float Max0(float x) {
#if defined(__SSE2__)
  return _mm_cvtss_f32(_mm_max_ss(_mm_set_ss(x), _mm_setzero_ps()));
#else
  return x > 0.0f ? x : 0.0f;
#endif
}
inline float Clamp1(float x) {
#if defined(__SSE2__)
  return _mm_cvtss_f32(_mm_min_ss(_mm_max_ss(_mm_set_ss(x), _mm_set_ss(-1.0f)), _mm_set_ss(1.0f)));
#else
  return x < -1.0f ? -1.0f : (x > 1.0f ? 1.0f : x);
#endif
}
inline float Sqrt(float x) {
#if defined(__SSE2__)
  return _mm_cvtss_f32(_mm_sqrt_ss(_mm_set_ss(x)));
#else
  return std::sqrt(x);
#endif
}
// 1 - cos(theta') for theta' = min(pi, 2^K theta), from c = cos(theta), by double angles:
// cos 2x = 2 cos^2 x - 1, clamped at x = pi/2 by max(c, 0)
template <int K>
inline float AngularTerm(float c) {
  for (int k = 0; k < K; ++k) {
    const float m = Max0(c);
    c = 2.0f * m * m - 1.0f;
  }
  return 1.0f - Clamp1(c);
}
}  // namespace detail

// here, not in metric.cpp, so that the search's inner loops inline it
template <int K>
float Metric::Eval(float dist_sq, float cos_theta) const {
  return detail::AngularTerm<K>(cos_theta) + detail::Sqrt(dist_sq) * inv_mp_;
}

}  // namespace sticky::learning
