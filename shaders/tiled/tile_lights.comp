#version 450 core
// tile_lights.comp: the ordered tiler's first pass, one thread per light: the light's record
// (makeLightRecord, tile_cull_common.glsl: frustum cull, the chosen bounds method, tile rect, view
// distance, radius), which every tile's workgroup in tile_cull.comp then reads instead of
// projecting the sphere again — the projection runs lights times, not tiles x lights times.
#include "tile_cull_common.glsl"

layout(local_size_x = 64) in;

layout(std430, binding = 12) writeonly buffer LightRecordBlock { uvec4 lightRecords[]; };

void main() {
    uint id = gl_GlobalInvocationID.x;
    if (id < uFrame.counts.x) lightRecords[id] = makeLightRecord(lights[id].posRadius);
}
