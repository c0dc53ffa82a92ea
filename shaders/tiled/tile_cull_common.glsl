// tile_cull_common.glsl: what both GPU tilers share — the frame block and lights, the
// uniforms, and one light's tile rectangle by the same maths as the CPU binner
// (frustum cull, then the chosen light_bounds.h method, then tl_pixelRectToTiles).
#ifndef TL_TILE_CULL_COMMON_GLSL
#define TL_TILE_CULL_COMMON_GLSL
#include "frame.glsl"
#include "light_bounds.h"
#include "tile_cull_shared.h"

layout(location = 0) uniform uint uBounds;    // TL_LOC_BOUNDS
layout(location = 1) uniform uint uDepth;     // TL_LOC_DEPTH
layout(location = 2) uniform uint uPass;      // TL_LOC_PASS
layout(location = 3) uniform uint uCapacity;  // TL_LOC_CAPACITY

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

// Importance of a light for tile (tx, ty), as CpuBinner's tileImportance without row
// refinement: coverage of the tile by the light's rect * r / max(|c|, near).
float tileImportance(vec4 rect, vec3 c, float r, uvec2 tile) {
    vec4 t = tl_tilePixelRect(tile.x, tile.y, uFrame.viewport.z, vec2(uFrame.viewport.xy));
    float ox = max(0.0, min(rect.z, t.z) - max(rect.x, t.x)) / (t.z - t.x);
    float oy = max(0.0, min(rect.w, t.w) - max(rect.y, t.y)) / (t.w - t.y);
    float weight = r / max(length(c), tl_projNearFar(uFrame.proj).x);
    return ox * oy * weight;
}

#endif
