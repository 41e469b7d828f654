// Small maths shared by the modules.
#pragma once

#include <algorithm>

namespace sticky::core {

/// The smoothstep 3u^2 - 2u^3 of u clamped to [0, 1]: 0 before, 1 after, no jump in slope.
inline double Smoothstep(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return u * u * (3.0 - 2.0 * u);
}

/// Its slope d Smoothstep / du: 6u(1 - u) inside (0, 1), 0 outside.
inline double SmoothstepSlope(double u) {
  return u <= 0.0 || u >= 1.0 ? 0.0 : 6.0 * u * (1.0 - u);
}

}  // namespace sticky::core
