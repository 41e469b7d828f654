// The unit meshes of scene::Primitive, as interleaved triangles (position, normal).
#pragma once

#include <vector>

#include "sticky/scene/scene.h"

namespace sticky::render::internal {

/// Counter-clockwise triangles seen from outside, 6 floats a vertex (x y z nx ny nz), in the
/// shape's unit frame (scene.h: box [-0.5, 0.5]^3, sphere of diameter 1, cylinder and cone
/// of diameter 1 along z).
std::vector<float> UnitMesh(scene::Primitive shape);

}  // namespace sticky::render::internal
