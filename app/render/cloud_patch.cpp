#include "cloud_patch.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <iterator>

namespace sticky::render::internal {
namespace {

using scene::CloudPoint;

// points compared by their bytes, as the renderer compares clouds (CloudPoint has no
// padding: seven four-byte fields)
static_assert(sizeof(CloudPoint) == 7 * 4);
bool Same(const CloudPoint& a, const CloudPoint& b) {
  return std::memcmp(&a, &b, sizeof(CloudPoint)) == 0;
}
bool Before(const CloudPoint& a, const CloudPoint& b) {
  return std::memcmp(&a, &b, sizeof(CloudPoint)) < 0;
}

// past the sprite's half size and a line's half width, for how the rasteriser rounds
constexpr float kSlackPx = 2.0f;

PointReach ReachOf(const CloudPoint& c, const scene::PointCloud& cloud, const Eigen::Matrix4f& vp,
                   int width, int height) {
  auto to_pixels = [&](const Eigen::Vector3f& p, Eigen::Vector2f* px) {
    const Eigen::Vector4f clip = vp * p.homogeneous();
    if (!(clip.w() > 1e-6f)) return false;
    *px = {(clip.x() / clip.w() + 1.0f) * 0.5f * static_cast<float>(width),
           (clip.y() / clip.w() + 1.0f) * 0.5f * static_cast<float>(height)};
    return true;
  };
  PointReach out;
  out.anywhere = true;
  Eigen::Vector2f a;
  if (!to_pixels(c.p, &a)) return out;
  // the renderer draws sprites at least a pixel across
  const float half = 0.5f * std::max(cloud.size_px, 1.0f) + kSlackPx;
  out.x0 = a.x() - half;
  out.y0 = a.y() - half;
  out.x1 = a.x() + half;
  out.y1 = a.y() + half;
  if (cloud.ticks) {
    Eigen::Vector2f b;
    if (!to_pixels(c.p + cloud.tick_scale * c.v, &b)) return out;
    out.x0 = std::min(out.x0, b.x() - kSlackPx);
    out.y0 = std::min(out.y0, b.y() - kSlackPx);
    out.x1 = std::max(out.x1, b.x() + kSlackPx);
    out.y1 = std::max(out.y1, b.y() + kSlackPx);
  }
  // NaN coordinates (a NaN point) reach anywhere too
  out.anywhere = !std::isfinite(out.x0 + out.y0 + out.x1 + out.y1);
  return out;
}

// the tiles a reach touches, clamped to the grid; false when it misses the image
struct TileSpan {
  int x0, y0, x1, y1;
};
bool TilesOf(const PointReach& r, int tiles_x, int tiles_y, TileSpan* out) {
  const auto tile = [](float px) { return static_cast<int>(std::floor(px / kPatchTile)); };
  *out = {std::max(tile(r.x0), 0), std::max(tile(r.y0), 0), std::min(tile(r.x1), tiles_x - 1),
          std::min(tile(r.y1), tiles_y - 1)};
  return out->x0 <= out->x1 && out->y0 <= out->y1;
}

// the dirty tiles as few rectangles: runs along each row, a run continued down while the
// next row has the same run; `rect_of` gets each dirty tile's rectangle
void MergeTiles(const std::vector<uint8_t>& dirty, int tiles_x, int tiles_y, int width, int height,
                std::vector<PixelRect>* rects, std::vector<int>* rect_of) {
  struct Open {
    int x0, x1, y0;
    bool continued;
  };
  std::vector<Open> open, next;
  auto close = [&](const Open& o, int y_end) {
    const int x = o.x0 * kPatchTile, y = o.y0 * kPatchTile;
    const int k = static_cast<int>(rects->size());
    rects->push_back({x, y, std::min((o.x1 + 1) * kPatchTile, width) - x,
                      std::min(y_end * kPatchTile, height) - y});
    for (int ty = o.y0; ty < y_end; ++ty) {
      for (int tx = o.x0; tx <= o.x1; ++tx) (*rect_of)[static_cast<size_t>(ty * tiles_x + tx)] = k;
    }
  };
  for (int ty = 0; ty <= tiles_y; ++ty) {
    next.clear();
    for (Open& o : open) o.continued = false;
    for (int tx = 0; ty < tiles_y && tx < tiles_x;) {
      if (!dirty[static_cast<size_t>(ty * tiles_x + tx)]) {
        ++tx;
        continue;
      }
      int end = tx;
      while (end + 1 < tiles_x && dirty[static_cast<size_t>(ty * tiles_x + end + 1)]) ++end;
      auto same = std::find_if(open.begin(), open.end(),
                               [&](const Open& o) { return o.x0 == tx && o.x1 == end; });
      if (same != open.end()) {
        same->continued = true;
        next.push_back(*same);
      } else {
        next.push_back({tx, end, ty, true});
      }
      tx = end + 1;
    }
    for (const Open& o : open) {
      if (!o.continued) close(o, ty);
    }
    open.swap(next);
  }
}

}  // namespace

void PlanCloudPatch(const std::vector<CloudPoint>& before, const scene::PointCloud& after,
                    const Eigen::Matrix4f& view_projection, int width, int height,
                    std::vector<PointReach>* reaches, CloudPatch* patch, size_t max_changed) {
  patch->full = false;
  patch->rects.clear();
  patch->points.clear();
  patch->first.clear();
  const std::vector<CloudPoint>& now = after.points;
  auto reach = [&](const CloudPoint& c) {
    return ReachOf(c, after, view_projection, width, height);
  };
  auto give_up = [&] {
    patch->full = true;
    reaches->clear();
  };

  // the points that differ place by place; the heap's reordering makes a few such places
  // for each real change, so a bound a few times max_changed says early that it is too many.
  // after's reaches: before's where the place holds the same point
  const bool known = reaches->size() == before.size();
  std::vector<PointReach> next(now.size());
  std::vector<CloudPoint> gone, came;
  const size_t common = std::min(before.size(), now.size());
  const size_t max_places = 4 * max_changed + 64;
  for (size_t i = 0; i < common; ++i) {
    if (Same(before[i], now[i])) {
      next[i] = known ? (*reaches)[i] : reach(now[i]);
      continue;
    }
    next[i] = reach(now[i]);
    gone.push_back(before[i]);
    came.push_back(now[i]);
    if (gone.size() > max_places) return give_up();
  }
  for (size_t i = common; i < now.size(); ++i) next[i] = reach(now[i]);
  reaches->swap(next);
  gone.insert(gone.end(), before.begin() + static_cast<std::ptrdiff_t>(common), before.end());
  came.insert(came.end(), now.begin() + static_cast<std::ptrdiff_t>(common), now.end());
  if (gone.size() + came.size() > 2 * max_places) return give_up();
  // a point found on both sides only moved in the list: removed and added are the rest
  std::sort(gone.begin(), gone.end(), Before);
  std::sort(came.begin(), came.end(), Before);
  std::vector<CloudPoint> changed;
  std::set_symmetric_difference(gone.begin(), gone.end(), came.begin(), came.end(),
                                std::back_inserter(changed), Before);
  if (changed.empty()) return;
  if (changed.size() > max_changed) return give_up();

  // the tiles the removed and the added points cover
  const int tiles_x = (width + kPatchTile - 1) / kPatchTile;
  const int tiles_y = (height + kPatchTile - 1) / kPatchTile;
  std::vector<uint8_t> dirty(static_cast<size_t>(tiles_x * tiles_y), 0);
  int dirty_count = 0;
  for (const CloudPoint& c : changed) {
    const PointReach r = reach(c);
    if (r.anywhere) return give_up();
    TileSpan s;
    if (!TilesOf(r, tiles_x, tiles_y, &s)) continue;
    for (int ty = s.y0; ty <= s.y1; ++ty) {
      for (int tx = s.x0; tx <= s.x1; ++tx) {
        uint8_t& d = dirty[static_cast<size_t>(ty * tiles_x + tx)];
        dirty_count += d == 0 ? 1 : 0;
        d = 1;
      }
    }
  }
  if (dirty_count == 0) return;  // all off the image
  if (3 * dirty_count > tiles_x * tiles_y) return give_up();
  std::vector<int> rect_of(dirty.size(), -1);
  MergeTiles(dirty, tiles_x, tiles_y, width, height, &patch->rects, &rect_of);

  // each rectangle's points: every point of the new cloud reaching into one of its tiles
  std::vector<std::vector<uint32_t>> per_rect(patch->rects.size());
  std::vector<int> hit;
  PointReach bounds{1e30f, 1e30f, -1e30f, -1e30f, false};
  for (const PixelRect& rect : patch->rects) {
    bounds.x0 = std::min(bounds.x0, static_cast<float>(rect.x));
    bounds.y0 = std::min(bounds.y0, static_cast<float>(rect.y));
    bounds.x1 = std::max(bounds.x1, static_cast<float>(rect.x + rect.width));
    bounds.y1 = std::max(bounds.y1, static_cast<float>(rect.y + rect.height));
  }
  for (size_t i = 0; i < now.size(); ++i) {
    hit.clear();
    const PointReach& r = (*reaches)[i];
    if (r.anywhere) {
      // behind the eye: it may show anywhere (clipped), so everywhere it is drawn again
      for (size_t k = 0; k < per_rect.size(); ++k) per_rect[k].push_back(static_cast<uint32_t>(i));
      continue;
    }
    if (r.x1 < bounds.x0 || r.x0 > bounds.x1 || r.y1 < bounds.y0 || r.y0 > bounds.y1) continue;
    TileSpan s;
    if (!TilesOf(r, tiles_x, tiles_y, &s)) continue;
    for (int ty = s.y0; ty <= s.y1; ++ty) {
      for (int tx = s.x0; tx <= s.x1; ++tx) {
        const int k = rect_of[static_cast<size_t>(ty * tiles_x + tx)];
        if (k >= 0 && std::find(hit.begin(), hit.end(), k) == hit.end()) hit.push_back(k);
      }
    }
    for (const int k : hit) per_rect[static_cast<size_t>(k)].push_back(static_cast<uint32_t>(i));
  }
  for (const std::vector<uint32_t>& list : per_rect) {
    patch->first.push_back(patch->points.size());
    patch->points.insert(patch->points.end(), list.begin(), list.end());
  }
  patch->first.push_back(patch->points.size());
}

}  // namespace sticky::render::internal
