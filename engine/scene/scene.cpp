#include "sticky/scene/scene.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace sticky::scene {
namespace {

uint32_t Byte(float x) {
  // NaN counts as 0: a bad colour shows black, not a random byte
  const float c = std::isnan(x) ? 0.0f : std::clamp(x, 0.0f, 1.0f);
  return static_cast<uint32_t>(std::lround(c * 255.0f));
}

// the ramp's stops, evenly spaced: dark blue, cyan, green, yellow. Their luminance rises
// stop to stop, so the ramp reads as "more" from one end to the other in grey too
constexpr std::array<std::array<float, 3>, 4> kRamp = {{
    {0.10f, 0.15f, 0.55f},
    {0.10f, 0.72f, 0.85f},
    {0.30f, 0.80f, 0.30f},
    {0.98f, 0.90f, 0.15f},
}};

}  // namespace

uint32_t PackRgba(const Colour& c) {
  return Byte(c[0]) | Byte(c[1]) << 8 | Byte(c[2]) << 16 | Byte(c[3]) << 24;
}

Colour BlendColour(uint32_t blends, uint32_t max_blends) {
  const float u = max_blends == 0 ? 1.0f
                                  : static_cast<float>(std::min(blends, max_blends)) /
                                        static_cast<float>(max_blends);
  const float x = u * static_cast<float>(kRamp.size() - 1);
  const size_t i = std::min(static_cast<size_t>(x), kRamp.size() - 2);
  const float w = x - static_cast<float>(i);
  Colour out;
  for (int k = 0; k < 3; ++k)
    out[k] =
        (1.0f - w) * kRamp[i][static_cast<size_t>(k)] + w * kRamp[i + 1][static_cast<size_t>(k)];
  out[3] = 1.0f;
  return out;
}

}  // namespace sticky::scene
