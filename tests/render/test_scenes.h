// Hand-built frames for the GL tests: the four primitives, a polyline and a cloud from a
// fixed seed, seen by a fixed camera.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

#include "sticky/scene/camera.h"
#include "sticky/scene/scene.h"

namespace sticky::testing {

inline uint32_t Pack(float r, float g, float b, float a = 1.0f) {
  auto byte = [](float v) {
    return static_cast<uint32_t>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f));
  };
  return byte(r) | byte(g) << 8 | byte(b) << 16 | byte(a) << 24;
}

inline scene::Camera TestCamera() {
  scene::Camera camera;
  camera.target = {0.0, 0.1, 0.0};
  camera.distance = 1.6;
  camera.yaw = 0.5;
  camera.pitch = 0.35;
  return camera;
}

inline scene::Solid MakeSolid(scene::Primitive shape, const Eigen::Vector3d& p,
                              const Eigen::Vector3d& scale, const scene::Colour& colour,
                              const Eigen::AngleAxisd& rotation = {0.0, Eigen::Vector3d::UnitY()}) {
  scene::Solid s;
  s.shape = shape;
  s.X_WS.linear() = rotation.toRotationMatrix();
  s.X_WS.translation() = p;
  s.scale = scale;
  s.colour = colour;
  return s;
}

/// The box is solids[0] (the one the moved-solid test moves).
inline scene::SceneFrame TestScene(int cloud_points = 300) {
  using scene::Primitive;
  scene::SceneFrame f;
  f.solids.push_back(MakeSolid(Primitive::kBox, {-0.35, 0.05, 0.15}, {0.16, 0.12, 0.2},
                               {0.85, 0.45, 0.2, 1.0f},
                               Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitY())));
  f.solids.push_back(
      MakeSolid(Primitive::kSphere, {0.0, 0.15, 0.0}, {0.22, 0.22, 0.22}, {0.25, 0.5, 0.9, 1.0f}));
  f.solids.push_back(MakeSolid(Primitive::kCylinder, {0.32, 0.1, -0.05}, {0.1, 0.1, 0.3},
                               {0.3, 0.75, 0.35, 1.0f},
                               Eigen::AngleAxisd(-std::numbers::pi / 2, Eigen::Vector3d::UnitX())));
  f.solids.push_back(MakeSolid(Primitive::kCone, {0.05, -0.12, 0.3}, {0.14, 0.14, 0.2},
                               {0.8, 0.25, 0.6, 1.0f},
                               Eigen::AngleAxisd(-std::numbers::pi / 2, Eigen::Vector3d::UnitX())));
  // a see-through one, drawn after the rest
  f.solids.push_back(
      MakeSolid(Primitive::kBox, {0.15, -0.2, -0.15}, {0.5, 0.02, 0.3}, {0.2, 0.2, 0.25, 0.35f}));
  scene::Polyline helix;
  for (int i = 0; i <= 60; ++i) {
    const float t = static_cast<float>(i) / 60.0f;
    helix.points.emplace_back(0.3f * std::cos(9.0f * t) - 0.05f, -0.15f + 0.5f * t,
                              0.3f * std::sin(9.0f * t));
  }
  helix.colour = {0.1f, 0.1f, 0.1f, 1.0f};
  helix.width_px = 2.5f;
  f.lines.push_back(helix);
  scene::Polyline ray;
  ray.points = {{-0.5f, 0.4f, 0.0f}, {0.5f, 0.4f, 0.0f}};
  ray.colour = {0.9f, 0.1f, 0.1f, 1.0f};
  ray.width_px = 4.0f;
  ray.on_top = true;
  f.lines.push_back(ray);
  // the cloud: std::mt19937's sequence is fixed by the standard (the distributions are not)
  std::mt19937 rng(1234);
  auto unit = [&] { return static_cast<float>(rng()) / 4294967296.0f; };
  for (int i = 0; i < cloud_points; ++i) {
    scene::CloudPoint p;
    p.p = Eigen::Vector3f(-0.5f + unit(), -0.1f + 0.6f * unit(), -0.4f + 0.8f * unit());
    p.v = Eigen::Vector3f(unit() - 0.5f, unit() - 0.5f, unit() - 0.5f) * 0.01f;
    p.rgba = Pack(0.1f, 0.2f + 0.8f * unit(), 0.9f);
    f.prototypes.points.push_back(p);
  }
  f.prototypes.size_px = 4.0f;
  return f;
}

}  // namespace sticky::testing
