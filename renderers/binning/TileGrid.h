// TileGrid.h: the screen's tile grid and the per-tile light lists the binners fill.
//
//   window pixels (0,0) bottom-left             tile t = ty * tilesX + tx
//   +------+------+------+---+  <- H            (ty = 0 is the bottom row)
//   | t=8  | t=9  | t=10 |11 |  partial top row: tiles keep only their real pixels,
//   +------+------+------+---+                  so their frusta are narrower too
//   | t=4  | t=5  | t=6  | 7 |
//   +------+------+------+---+
//   | t=0  | t=1  | t=2  | 3 |  <- partial right column
//   +------+------+------+---+
//   0      S     2S     3S   W      tilesX = ceil(W/S), tilesY = ceil(H/S)
//
//   TileLists (one frame's result; the indices are light ids, ascending within a tile)
//     offset[t]  count[t]  dropped[t]       indices[]
//     ---------  --------  ----------       +---------------------------------------------+
//     Drop/Importance: offset[t] = t*depth  | t0: id id id . . . | t1: id . . . . . | ...  |
//       (fixed stride = the thesis's 3D     +---------------------------------------------+
//        texture, layer k = k-th light;       slots past count[t] are never written
//        at most `depth` kept per tile,
//        dropped[t] = lights that touched the tile but did not fit)
//     Unbounded: offset = prefix sum of count, indices packed, dropped all 0:
//                                           | t0: id id id | t1: id | t2: | t3: id id | ...
//
// Memory (Drop/Importance): 4 * tilesX * tilesY * depth bytes, e.g. 1920x1080, S = 16,
// depth 128: 120 * 68 * 128 * 4 = 4.2 MB. Plus 12 bytes per tile for offset/count/dropped.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec4.hpp>

namespace tl::binning {

struct TileGrid {
    uint32_t width = 0;     // viewport in pixels
    uint32_t height = 0;
    uint32_t tileSize = 16; // S: tiles are S x S pixels, TL_MIN_TILE_SIZE..TL_MAX_TILE_SIZE
    uint32_t tilesX = 0;    // ceil(width / S)
    uint32_t tilesY = 0;    // ceil(height / S)

    static TileGrid make(uint32_t width, uint32_t height, uint32_t tileSize);

    uint32_t tileCount() const { return tilesX * tilesY; }
    uint32_t index(uint32_t tx, uint32_t ty) const { return ty * tilesX + tx; }
    // Real pixels of the tile: [x0, x1) x [y0, y1) as vec4(x0, y0, x1, y1).
    glm::vec4 tilePixelRect(uint32_t tx, uint32_t ty) const;
    bool operator==(const TileGrid&) const = default;
};

// What happens when more than `depth` lights touch a tile.
enum class OverflowPolicy {
    Drop,        // keep the first `depth` in ascending light id (the thesis), count the rest
    Importance,  // keep the `depth` with the highest importance for the tile (ties: lower id)
    Unbounded,   // no limit: counted, prefix-summed, packed
};
std::string_view toString(OverflowPolicy p);
std::optional<OverflowPolicy> parseOverflowPolicy(std::string_view s);
std::span<const std::string_view> overflowPolicyNames();

// "a, b, c": for error messages listing the valid names.
std::string joinNames(std::span<const std::string_view> names);

struct TileLists {
    TileGrid grid;
    uint32_t depth = 0;                      // capacity per tile (Drop/Importance)
    OverflowPolicy policy = OverflowPolicy::Drop;
    std::vector<uint32_t> offset, count, dropped;  // one per tile
    // List of tile t = indices[offset[t] .. offset[t]+count[t]). Layouts differ by producer (fixed
    // offset = t * depth, or compact tile after tile): never assume one, read through offset.
    std::vector<uint32_t> indices;
    uint32_t visibleLights = 0;              // lights that passed the sphere-vs-frustum cull

    std::span<const uint32_t> list(uint32_t t) const { return {indices.data() + offset[t], count[t]}; }
    uint64_t totalRefs() const;       // sum of count: light-tile references stored
    uint64_t droppedRefs() const;     // sum of dropped: light-tile references lost to the depth limit
    uint32_t maxCount() const;
    double meanCount() const;         // over all tiles, empty ones included
    // Tiles whose list is full: count == depth (Drop/Importance; a lost light implies a full
    // tile, so every overflowed tile is counted, plus tiles that are exactly full). 0 for Unbounded.
    uint32_t saturatedTiles() const;
    uint32_t overflowedTiles() const; // tiles with dropped > 0: lights were lost there
};

}  // namespace tl::binning
