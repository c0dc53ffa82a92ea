// tile_cull_shared.h: slots, uniform locations and enums of the GPU tilers (TiledGpuRenderer),
// seen by C++ (renderers/TiledGpuRenderer.cpp) and by the compute shaders under shaders/tiled/.
// The tile lists themselves use gpu_shared.h's slots (TL_SSBO_TILE_HEADERS / _INDICES).
#ifndef TL_TILE_CULL_SHARED_H
#define TL_TILE_CULL_SHARED_H
#include "tl_compat.h"

TL_NAMESPACE_BEGIN

// Shader storage blocks private to the culling passes (after gpu_shared.h's 0..3).
TL_CONST uint TL_SSBO_CULL_STATS = 4u;     // uvec4(visibleLights, totalRefs, -, -)
TL_CONST uint TL_SSBO_TILE_COUNTS = 5u;    // per tile: raw count of lights touching it
TL_CONST uint TL_SSBO_TILE_CURSORS = 6u;   // per tile: fill cursor (atomic unbounded fill)
TL_CONST uint TL_SSBO_COARSE_HEADERS = 7u; // two-level: per coarse tile (offset, count, dropped, -)
TL_CONST uint TL_SSBO_COARSE_INDICES = 8u; // two-level: coarse tiles' light lists (ascending ids)
TL_CONST uint TL_SSBO_LIGHT_RECORDS = 12u; // ordered tiler: per light uvec4 record (tile_lights.comp)
TL_CONST uint TL_SSBO_RECT_COUNTS = 13u;   // ordered tiler: per tile 2D difference of the light rects (tile_rect_counts.comp)
TL_CONST uint TL_SSBO_TRANSPARENT_CELLS = 14u; // per tile: which of 32 log-depth cells its transparent fragments lie in
TL_CONST uint TL_LOG_CELLS = 32u;              //   (transparent_range.frag; tile_transparent_range.comp makes the tile's mask)
// The per-tile depth bounds (gpu_shared.h's TL_SSBO_TILE_DEPTH, slot 3) hold
// vec4(zmin, zmax, uintBitsToFloat(geometry mask), 0): view distances; zmin > zmax = no geometry.

TL_CONST uint TL_ATOMIC_GROUP_SIZE = 64u;  // threads per workgroup of the one-thread-per-light cull
TL_CONST uint TL_SCAN_GROUP_SIZE = 1024u;  // the single workgroup of the prefix sum over tiles
TL_CONST uint TL_CLAMP_GROUP_SIZE = 256u;
TL_CONST uint TL_RECT_SCAN_GROUP_SIZE = 256u; // threads per row / column of tile_rect_counts.comp
TL_CONST uint TL_LIGHTS_GROUP_SIZE = 256u; // threads per workgroup of tile_lights.comp
TL_CONST uint TL_DEPTH_GROUP_SIZE = 256u;  // threads per tile of the depth-bounds reduction
TL_CONST uint TL_REFINE_GROUP_SIZE = 64u;  // threads per tile of tiled-cpu's depth refinement (tile_refine.comp)
TL_CONST uint TL_COARSE_FACTOR = 8u;       // two-level: a coarse tile is 8 x 8 fine tiles
TL_CONST uint TL_COARSE_CHUNK = 4096u;     // two-level: lights per coarse workgroup (a chunk)
TL_CONST uint TL_DEPTH_EMPTY = 0x7f7fffffu; // float bits of FLT_MAX: zmin of a tile without geometry

// Uniform locations (explicit, set with glProgramUniform*).
TL_CONST int TL_LOC_BOUNDS = 0;            // TL_BOUNDS_*
TL_CONST int TL_LOC_DEPTH = 1;             // tile depth D (drop)
TL_CONST int TL_LOC_PASS = 2;              // TL_PASS_*
TL_CONST int TL_LOC_CAPACITY = 3;          // index list capacity (unbounded)
TL_CONST int TL_LOC_DEPTH_MODE = 4;        // TL_DEPTHB_*
TL_CONST int TL_LOC_LEVEL = 5;             // TL_LEVEL_* (ordered tiler)
TL_CONST int TL_LOC_SCAN_TILES = 6;        // tile_scan.comp: tiles to scan (0 = the frame's grid)
TL_CONST int TL_LOC_COARSE_GRID = 7;       // uvec2: coarse tiles in x and y
TL_CONST int TL_LOC_COARSE_CHUNKS = 10;    // two-level: light chunks per coarse tile
TL_CONST int TL_LOC_RECT_COUNTS = 11;      // uint: 1 = per-tile counts from the light rects (depth bounds off)
TL_CONST int TL_LOC_RECT_AXIS = 12;        // tile_rect_counts.comp: 0 = scan the rows, 1 = the columns
TL_CONST int TL_LOC_CELL_RANGE = 13;       // vec2: the view-distance interval the log-depth cells divide (log_cells.glsl)
TL_CONST int TL_LOC_IMPORTANCE_DEPTH = 14; // uint: 1 = importance scores 0 the lights missing tileDepth's range (depth bounds off)

// Depth bounds modes of the cull shaders (uDepthMode).
TL_CONST uint TL_DEPTHB_OFF = 0u;
TL_CONST uint TL_DEPTHB_MINMAX = 1u;       // keep if [z-r, z+r] overlaps [zmin, zmax]
TL_CONST uint TL_DEPTHB_BITMASK = 2u;      // 2.5D: keep if the 32-cell masks intersect
TL_CONST uint TL_DEPTHB_MAX_ONLY = 3u;     // transparent lists: [near, zmax] (no tile: no bound)

// Levels of the ordered tiler (uLevel).
TL_CONST uint TL_LEVEL_ONE = 0u;           // every fine tile tests every light
TL_CONST uint TL_LEVEL_COARSE = 1u;        // workgroup = coarse tile, all lights, no depth bounds
TL_CONST uint TL_LEVEL_FINE = 2u;          // fine tile tests its coarse tile's list only

// Bound methods: the order of binning::BoundsMethod.
TL_CONST uint TL_BOUNDS_SPHERE = 0u;
TL_CONST uint TL_BOUNDS_AABB_CORNERS = 1u;
TL_CONST uint TL_BOUNDS_NAIVE_CORNERS = 2u;

// Passes of the cull shaders.
TL_CONST uint TL_PASS_DROP = 0u;           // fixed-depth lists, keep the first D
TL_CONST uint TL_PASS_COUNT = 1u;          // unbounded, pass 1: count per tile
TL_CONST uint TL_PASS_FILL = 2u;           // unbounded, pass 3: write at the scanned offsets
TL_CONST uint TL_PASS_IMPORTANCE = 3u;     // fixed-depth lists, keep the D most important (ordered only)

TL_NAMESPACE_END

#endif  // TL_TILE_CULL_SHARED_H
