// log_cells.glsl: the transparent fragments' depth cells. transparent_range.frag cannot know a
// tile's depth range while it runs (tile_transparent_range.comp reduces it afterwards), so it
// marks cells of one division for the whole frame instead: the view-distance interval [a, b]
// of the transparent geometry's bounding box this frame (uCellRange, from the CPU), in
// TL_LOG_CELLS cells of equal ratio (cell k = [a q^k, a q^(k+1)], q = (b / a)^(1 / TL_LOG_CELLS);
// below a: cell 0, beyond b: the last, both open-ended). The reduce turns a tile's marked cells
// into its 32-cell mask relative to its [zmin, zmax] (Harada's 2.5D test of the cull), so a light
// between two banners of one tile is no longer in the tile's transparent list.
#ifndef TL_LOG_CELLS_GLSL
#define TL_LOG_CELLS_GLSL
#include "tile_cull_shared.h"   // TL_LOG_CELLS
#include "cell_masks.glsl"

layout(location = 13) uniform vec2 uCellRange;   // TL_LOC_CELL_RANGE: [a, b], 0 < a < b

float logCellScale() { return float(TL_LOG_CELLS) / log2(uCellRange.y / uCellRange.x); }

uint logCell(float d) {
    float x = log2(max(d, 1e-30) / uCellRange.x) * logCellScale();
    return uint(clamp(floor(x), 0.0, float(TL_LOG_CELLS - 1u)));
}

// The cells a fragment's view-distance interval [lo, hi] lies in, as a mask.
uint logCellMask(float lo, float hi) { return cellSpanMask(logCell(lo), logCell(hi)); }

// The view-distance interval cell k stands for (the end cells open to 0 and infinity).
vec2 logCellInterval(uint k) {
    float inv = 1.0 / logCellScale();
    float lo = k == 0u ? 0.0 : uCellRange.x * exp2(float(k) * inv);
    float hi = k + 1u >= TL_LOG_CELLS ? 3.0e38 : uCellRange.x * exp2(float(k + 1u) * inv);
    // (a hair wider: exp2 / log2 round differently from the marking side)
    return vec2(lo * (1.0 - 1e-4), hi * (1.0 + 1e-4));
}

#endif
