// Patching the cloud's cached layer (no GL here): which parts of the image a change of the
// cloud touches and which points must be drawn again there.
//
// The learner changes its memory a few prototypes at a time (each learner step: one added,
// merged or deleted, with the heap reordering a few more), while drawing a full memory's
// points and ticks is costly on llvmpipe (tests/bench/RESULTS.md). So the layer is redrawn
// only in the tiles that a point removed or added covers, old and new: each such rectangle
// cleared and the points that reach into it drawn again, in the cloud's order, clipped to it.
// A point merely moved within the list (the heap's reordering) changes nothing. The patched
// layer equals a full redraw but where two points tie in depth on a sample (the later drawn
// wins, and a reordered point's turn is not redone).
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "sticky/scene/scene.h"

namespace sticky::render::internal {

/// A rectangle of the image in pixels, GL's window coordinates (origin bottom left).
struct PixelRect {
  int x = 0, y = 0, width = 0, height = 0;
};

/// What a point may cover on the image, in pixels (window coordinates): its sprite and its
/// tick. `anywhere` when it or its tick's end is behind the eye (clipped, it may show anywhere).
struct PointReach {
  float x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool anywhere = false;
};

/// Where the layer is drawn again and what with.
struct CloudPatch {
  /// Too much changed (or a changed point is behind the eye): draw the whole cloud again.
  bool full = false;
  /// The rectangles to clear and draw again (disjoint, whole tiles).
  std::vector<PixelRect> rects;
  /// For rects[k], the points of the new cloud reaching into it: indices from
  /// first[k] to first[k + 1] of `points`, ascending.
  std::vector<uint32_t> points;
  std::vector<size_t> first;
};

/// The tile the patch works in, pixels on a side.
inline constexpr int kPatchTile = 8;

/// Plans the patch turning the layer drawn from `before` into one of `after` (same point
/// size, ticks, camera and image size). Neither changed: no rectangles. A patch covering
/// more than a third of the image, or more than max_changed points removed or added, is
/// full. `reaches` holds before's points' reaches as the last plan left them (or is empty)
/// and gets after's, so a plan projects only the points that changed place (after a full
/// one it is empty).
void PlanCloudPatch(const std::vector<scene::CloudPoint>& before, const scene::PointCloud& after,
                    const Eigen::Matrix4f& view_projection, int width, int height,
                    std::vector<PointReach>* reaches, CloudPatch* patch, size_t max_changed = 2000);

}  // namespace sticky::render::internal
