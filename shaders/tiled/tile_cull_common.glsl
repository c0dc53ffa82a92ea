// tile_cull_common.glsl: what both GPU tilers share — the frame block and lights, the
// uniforms, one light's tile rectangle by the same maths as the CPU binner
// (frustum cull, then the chosen light_bounds.h method, then tl_pixelRectToTiles), and the
// depth-bounds test against the per-tile range tile_depth.comp wrote (uDepthMode).
#ifndef TL_TILE_CULL_COMMON_GLSL
#define TL_TILE_CULL_COMMON_GLSL
#include "frame.glsl"
#include "light_bounds.h"
#include "tile_cull_shared.h"

layout(location = 0) uniform uint uBounds;    // TL_LOC_BOUNDS
layout(location = 1) uniform uint uDepth;     // TL_LOC_DEPTH
layout(location = 2) uniform uint uPass;      // TL_LOC_PASS
layout(location = 3) uniform uint uCapacity;  // TL_LOC_CAPACITY
layout(location = 4) uniform uint uDepthMode; // TL_LOC_DEPTH_MODE: TL_DEPTHB_*
layout(location = 5) uniform uint uLevel;     // TL_LOC_LEVEL: TL_LEVEL_* (ordered tiler)
layout(location = 6) uniform uint uScanTiles; // TL_LOC_SCAN_TILES (0 = the frame's tiles)
layout(location = 7) uniform uvec2 uCoarseGrid; // TL_LOC_COARSE_GRID
layout(location = 10) uniform uint uCoarseChunks; // TL_LOC_COARSE_CHUNKS
layout(location = 9) uniform uint uScanLimit; // TL_LOC_SCAN_LIMIT: tile_scan.comp keeps at most this per entry (0 = all)
layout(location = 14) uniform uint uImportanceDepth; // TL_LOC_IMPORTANCE_DEPTH: 1 = importance by tileDepth's min/max range (culling stays off)
layout(location = 11) uniform uint uRectCounts; // TL_LOC_RECT_COUNTS: 1 = tileCounts[] holds each tile's exact count (ordered tiler, depth bounds off)

// Per tile uvec4(floatBits(zmin), floatBits(zmax), geometry mask, 0): view distances of the
// opaque depth buffer (gpu_shared.h: vec4(zmin, zmax, ..)); zmin > zmax: no geometry.
// Declared as uints so the mask's bits never pass through a float register.
layout(std430, binding = 3) buffer TileDepthBlock { uvec4 tileDepth[]; };   // TL_SSBO_TILE_DEPTH

layout(std430, binding = 4) buffer CullStatsBlock { uvec4 cullStats; };   // TL_SSBO_CULL_STATS

uint tilesX() { return uFrame.viewport.w; }
uint tilesY() { return uFrame.counts.z; }
uint tileCount() { return uFrame.viewport.w * uFrame.counts.z; }

// Tile rect ivec4(tx0, ty0, tx1, ty1) of light L (world xyz, r); empty (x > z) when off screen.
// `visible`: passed the sphere-vs-frustum cull (the CPU's visibleLights).
// `rect`: the clipped pixel rect, `c`: the view-space centre (for the importance).
ivec4 lightTileRect(vec4 L, out bool visible, out vec4 rect, out vec3 c) {
    vec2 vp = vec2(uFrame.viewport.xy);
    c = (uFrame.view * vec4(L.xyz, 1.0)).xyz;
    rect = tl_emptyRect();
    visible = tl_sphereInFrustum(c, L.w, uFrame.proj);
    if (!visible) return ivec4(1, 1, 0, 0);
    if (uBounds == TL_BOUNDS_SPHERE) rect = tl_boundsSphereUnculled(c, L.w, uFrame.proj, vp);
    else if (uBounds == TL_BOUNDS_AABB_CORNERS) rect = tl_boundsAabbCorners(L.xyz, L.w, uFrame.viewProj, vp);
    else rect = tl_boundsNaiveCorners(L.xyz, L.w, uFrame.viewProj, vp);
    return tl_pixelRectToTiles(rect, uFrame.viewport.z, tilesX(), tilesY());
}

ivec4 lightTileRect(vec4 L, out bool visible) {
    vec4 rect;
    vec3 c;
    return lightTileRect(L, visible, rect, c);
}

// ---- Depth bounds ------------------------------------------------------------------------
// Padding of a light's depth interval (relative to |distance| + r): float error of the
// depth buffer's linearisation and of the view transform; it only ever keeps more lights.
const float TL_DEPTH_PAD = 2e-3;

// Cell 0..31 of view distance d in [zmin, zmax] (2.5D culling, Harada). Monotonic in d, so a
// sample inside a light's interval always lands in a cell inside the light's cell span.
uint depthCell(float d, float zmin, float zmax) {
    float w = (zmax - zmin) * (1.0 / 32.0);
    if (!(w > 0.0)) return 0u;
    return uint(clamp(floor((d - zmin) / w), 0.0, 31.0));
}

#include "cell_masks.glsl"   // cellSpanMask

// Does a light (view-space centre c, radius r) pass tile t's depth bounds under uDepthMode?
// d: the light's view distance (-c.z).
bool depthBoundsPassD(float d, float r, uint t) {
    if (uDepthMode == TL_DEPTHB_OFF) return true;
    uvec4 b = tileDepth[t];
    float zmin = uintBitsToFloat(b.x), zmax = uintBitsToFloat(b.y);
    bool empty = zmin > zmax;
    float pad = TL_DEPTH_PAD * (abs(d) + r);
    float lo = d - r - pad, hi = d + r + pad;
    if (uDepthMode == TL_DEPTHB_MAX_ONLY) return empty || lo <= zmax;   // transparent: [near, zmax]
    if (empty || hi < zmin || lo > zmax) return false;
    if (uDepthMode == TL_DEPTHB_MINMAX) return true;
    // One extra cell each side: the two shaders' cell maths may round differently.
    uint c0 = depthCell(lo, zmin, zmax), c1 = depthCell(hi, zmin, zmax);
    c0 = c0 > 0u ? c0 - 1u : 0u;
    c1 = min(c1 + 1u, 31u);
    return (b.z & cellSpanMask(c0, c1)) != 0u;
}

bool depthBoundsPass(vec3 c, float r, uint t) { return depthBoundsPassD(-c.z, r, t); }

// ---- Light records (tile_lights.comp, once per light; the ordered tiler reads them) ---------------
// uvec4(tx0 | ty0 << 16, tx1 | ty1 << 16, floatBits(view distance), floatBits(radius)); a light the
// frustum culls has x = TL_RECORD_CULLED; a visible light on no tile an empty rect (tx0 > tx1).
const uint TL_RECORD_CULLED = 0xffffffffu;

uvec4 makeLightRecord(vec4 L) {
    bool visible;
    vec4 rect;
    vec3 c;
    ivec4 r = lightTileRect(L, visible, rect, c);
    if (!visible) return uvec4(TL_RECORD_CULLED, 0u, 0u, 0u);
    if (r.x > r.z || r.y > r.w) return uvec4(1u, 0u, floatBitsToUint(-c.z), floatBitsToUint(L.w));
    return uvec4(uint(r.x) | (uint(r.y) << 16u), uint(r.z) | (uint(r.w) << 16u), floatBitsToUint(-c.z), floatBitsToUint(L.w));
}

ivec4 recordTileRect(uvec4 rec) {
    if (rec.x == TL_RECORD_CULLED) return ivec4(1, 1, 0, 0);
    return ivec4(rec.x & 0xffffu, rec.x >> 16u, rec.y & 0xffffu, rec.y >> 16u);
}

// Importance of a light for tile (tx, ty), as CpuBinner's tileImportance without row
// refinement: coverage of the tile by the light's rect * r / max(|c|, near) * its power
// (tl_lightPower).
// precise: the selection computes a light's importance again in every pass over the tile
// (count, four radix histograms, the rewrite) and the passes should agree bit for bit, which
// multiply-adds fused differently per inlined call site do not guarantee (on an H200 a tile's
// passes disagreed and its list kept stale ids). precise covers this function and the callers'
// locals, not the bounds maths inside lightTileRect(); the selection itself is made safe against
// any disagreement left (the list is what the rewrite wrote, capped at D).
float tileImportance(vec4 rect, vec3 c, float r, float power, uvec2 tile) {
    precise vec4 t = tl_tilePixelRect(tile.x, tile.y, uFrame.viewport.z, vec2(uFrame.viewport.xy));
    precise float ox = max(0.0, min(rect.z, t.z) - max(rect.x, t.x)) / (t.z - t.x);
    precise float oy = max(0.0, min(rect.w, t.w) - max(rect.y, t.y)) / (t.w - t.y);
    precise float weight = r / max(length(c), tl_projNearFar(uFrame.proj).x) * power;
    precise float imp = ox * oy * weight;
    return imp;
}

#endif
