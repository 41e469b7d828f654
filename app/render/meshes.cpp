#include "meshes.h"

#include <cmath>
#include <numbers>

#include <Eigen/Core>

namespace sticky::render::internal {
namespace {

void Put(std::vector<float>* out, const Eigen::Vector3f& p, const Eigen::Vector3f& n) {
  out->insert(out->end(), {p.x(), p.y(), p.z(), n.x(), n.y(), n.z()});
}

void Box(std::vector<float>* out) {
  // each face from its normal n and two axes with u x v = n, so the winding faces out
  const Eigen::Vector3f axes[3] = {Eigen::Vector3f::UnitX(), Eigen::Vector3f::UnitY(),
                                   Eigen::Vector3f::UnitZ()};
  for (int a = 0; a < 3; ++a) {
    for (float sign : {1.0f, -1.0f}) {
      const Eigen::Vector3f n = sign * axes[a];
      const Eigen::Vector3f u = axes[(a + 1) % 3];
      const Eigen::Vector3f v = n.cross(u);
      auto corner = [&](float su, float sv) -> Eigen::Vector3f {
        return 0.5f * (n + su * u + sv * v);
      };
      Put(out, corner(-1, -1), n);
      Put(out, corner(1, -1), n);
      Put(out, corner(1, 1), n);
      Put(out, corner(-1, -1), n);
      Put(out, corner(1, 1), n);
      Put(out, corner(-1, 1), n);
    }
  }
}

// a point of the unit circle: j of `slices` around
Eigen::Vector3f Ring(int j, int slices) {
  const float phi = 2.0f * std::numbers::pi_v<float> * static_cast<float>(j) / slices;
  return {std::cos(phi), std::sin(phi), 0.0f};
}

void Sphere(std::vector<float>* out, int slices) {
  const int stacks = slices / 2;
  auto at = [&](int i, int j) -> Eigen::Vector3f {
    const float theta = std::numbers::pi_v<float> * static_cast<float>(i) / stacks;
    const Eigen::Vector3f r = Ring(j, slices);
    return {std::sin(theta) * r.x(), std::sin(theta) * r.y(), std::cos(theta)};
  };
  for (int i = 0; i < stacks; ++i) {
    for (int j = 0; j < slices; ++j) {
      const Eigen::Vector3f a = at(i, j), b = at(i + 1, j), c = at(i + 1, j + 1), d = at(i, j + 1);
      // the poles' quads are triangles: skip the one that would have no area
      if (i != stacks - 1) {
        Put(out, 0.5f * a, a);
        Put(out, 0.5f * b, b);
        Put(out, 0.5f * c, c);
      }
      if (i != 0) {
        Put(out, 0.5f * a, a);
        Put(out, 0.5f * c, c);
        Put(out, 0.5f * d, d);
      }
    }
  }
}

void Disc(std::vector<float>* out, float z, bool up, int slices) {
  const Eigen::Vector3f n(0, 0, up ? 1.0f : -1.0f), centre(0, 0, z);
  for (int j = 0; j < slices; ++j) {
    Eigen::Vector3f p = 0.5f * Ring(j, slices), q = 0.5f * Ring(j + 1, slices);
    p.z() = q.z() = z;
    Put(out, centre, n);
    Put(out, up ? p : q, n);
    Put(out, up ? q : p, n);
  }
}

void Cylinder(std::vector<float>* out, int slices) {
  for (int j = 0; j < slices; ++j) {
    const Eigen::Vector3f n0 = Ring(j, slices), n1 = Ring(j + 1, slices);
    const Eigen::Vector3f b0 = 0.5f * n0 - Eigen::Vector3f(0, 0, 0.5f),
                          b1 = 0.5f * n1 - Eigen::Vector3f(0, 0, 0.5f),
                          t0 = 0.5f * n0 + Eigen::Vector3f(0, 0, 0.5f),
                          t1 = 0.5f * n1 + Eigen::Vector3f(0, 0, 0.5f);
    Put(out, b0, n0);
    Put(out, b1, n1);
    Put(out, t1, n1);
    Put(out, b0, n0);
    Put(out, t1, n1);
    Put(out, t0, n0);
  }
  Disc(out, 0.5f, true, slices);
  Disc(out, -0.5f, false, slices);
}

void Cone(std::vector<float>* out, int slices) {
  // the side's normal leans up by the slope: radius 0.5 over length 1
  auto normal = [](const Eigen::Vector3f& r) -> Eigen::Vector3f {
    return Eigen::Vector3f(r.x(), r.y(), 0.5f).normalized();
  };
  const Eigen::Vector3f tip(0, 0, 0.5f);
  for (int j = 0; j < slices; ++j) {
    const Eigen::Vector3f r0 = Ring(j, slices), r1 = Ring(j + 1, slices);
    const Eigen::Vector3f mid = (r0 + r1).normalized();
    Put(out, 0.5f * r0 - Eigen::Vector3f(0, 0, 0.5f), normal(r0));
    Put(out, 0.5f * r1 - Eigen::Vector3f(0, 0, 0.5f), normal(r1));
    Put(out, tip, normal(mid));
  }
  Disc(out, -0.5f, false, slices);
}

}  // namespace

int LodFor(float radius_px) {
  // the sag of a chord across one facet: r (1 - cos(pi / n))
  for (size_t k = 0; k + 1 < kLodSlices.size(); ++k) {
    const float n = static_cast<float>(kLodSlices[k]);
    if (radius_px * (1.0f - std::cos(std::numbers::pi_v<float> / n)) <= kMaxSagPx) {
      return static_cast<int>(k);
    }
  }
  return static_cast<int>(kLodSlices.size()) - 1;
}

std::vector<float> UnitMesh(scene::Primitive shape, int slices) {
  std::vector<float> out;
  switch (shape) {
    case scene::Primitive::kBox:
      Box(&out);
      break;
    case scene::Primitive::kSphere:
      Sphere(&out, slices);
      break;
    case scene::Primitive::kCylinder:
      Cylinder(&out, slices);
      break;
    case scene::Primitive::kCone:
      Cone(&out, slices);
      break;
  }
  return out;
}

}  // namespace sticky::render::internal
