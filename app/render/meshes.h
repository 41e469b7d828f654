// The unit meshes of scene::Primitive, as interleaved triangles (position, normal).
#pragma once

#include <array>
#include <vector>

#include "sticky/scene/scene.h"

namespace sticky::render::internal {

/// The facets around a round shape's axis (sphere, cylinder, cone), coarse to fine: each
/// shape is built at every level, and a solid is drawn with the coarsest whose outline stays
/// within kMaxSagPx of the true one on the image (a small knot needs far fewer facets than a
/// large sphere, and llvmpipe pays for every triangle:
/// GoldenTest.RoundSolidsGetTheFacetsTheirSizeOnTheImageNeeds).
inline constexpr std::array<int, 3> kLodSlices = {12, 24, 40};
inline constexpr float kMaxSagPx = 0.25f;

/// The level of kLodSlices for a round shape whose radius is `radius_px` on the image.
int LodFor(float radius_px);

/// Counter-clockwise triangles seen from outside, 6 floats a vertex (x y z nx ny nz), in the
/// shape's unit frame (scene.h: box [-0.5, 0.5]^3, sphere of diameter 1, cylinder and cone
/// of diameter 1 along z), with `slices` facets around (a sphere has slices / 2 stacks; a box
/// ignores it).
std::vector<float> UnitMesh(scene::Primitive shape, int slices);

}  // namespace sticky::render::internal
