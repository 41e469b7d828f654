// The prototype metric: closed forms by double angles where M_a allows, else acos and cos.
#include "sticky/learning/memory.h"

#include <algorithm>
#include <cmath>

#include "metric_kernels.h"

namespace sticky::learning {
namespace {

constexpr double kPi = 3.14159265358979323846;

// the number of double-angle steps k with pi / (2 M_a) = 2^k, or -1
int DoublingsFor(double ma) {
  for (int k = 0; k <= 6; ++k) {
    const double ma_k = kPi / std::ldexp(2.0, k);
    if (std::abs(ma - ma_k) < 1e-12 * ma_k) return k;
  }
  return -1;
}

}  // namespace

Metric::Metric(double mp, double ma)
    : mp_(mp),
      ma_(ma),
      inv_mp_(static_cast<float>(1.0 / mp)),
      doublings_(DoublingsFor(ma) <= 3 ? DoublingsFor(ma) : -1),
      factor_(static_cast<float>(kPi / (2.0 * ma))) {}

float Metric::operator()(float dist_sq, float cos_theta) const {
  switch (doublings_) {
    case 0:
      return Eval<0>(dist_sq, cos_theta);
    case 1:
      return Eval<1>(dist_sq, cos_theta);
    case 2:
      return Eval<2>(dist_sq, cos_theta);
    case 3:
      return Eval<3>(dist_sq, cos_theta);
    default:
      return General(dist_sq, cos_theta);
  }
}

template float Metric::Eval<0>(float, float) const;
template float Metric::Eval<1>(float, float) const;
template float Metric::Eval<2>(float, float) const;
template float Metric::Eval<3>(float, float) const;

float Metric::General(float dist_sq, float cos_theta) const {
  const float theta = std::acos(detail::Clamp1(cos_theta));
  const float angular = 1.0f - std::cos(std::min(static_cast<float>(kPi), factor_ * theta));
  return angular + detail::Sqrt(dist_sq) * inv_mp_;
}

}  // namespace sticky::learning
