// hit_rank.glsl: order-preserving compaction in a workgroup of N threads (N: a multiple of 32,
// `const uint N` declared before the include). Each thread's hit gets its rank among the hits
// of lower threads: the flags collected as bits in shared words (atomicOr), then counted with
// bitCount -- three barriers per batch instead of a log2(N)-step scan. Writing hits at
// base + rank keeps a list in source order (ascending light id). Shared by the ordered cull
// (tile_cull.comp) and tiled-cpu's depth refinement (tile_refine.comp).
#ifndef TL_HIT_RANK_GLSL
#define TL_HIT_RANK_GLSL

shared uint sHitW[N / 32u];   // one batch's hit flags, a bit per thread

// Exclusive rank of this thread's hit among the batch's hits, and their total. Uniform control
// flow only.
uint hitRank(bool hit, out uint total) {
    uint lid = gl_LocalInvocationID.x, w = lid >> 5u;
    if (lid < N / 32u) sHitW[lid] = 0u;
    barrier();
    if (hit) atomicOr(sHitW[w], 1u << (lid & 31u));
    barrier();
    uint r = uint(bitCount(sHitW[w] & ((1u << (lid & 31u)) - 1u)));
    total = 0u;
    for (uint i = 0u; i < N / 32u; ++i) {
        uint c = uint(bitCount(sHitW[i]));
        if (i < w) r += c;
        total += c;
    }
    barrier();
    return r;
}

#endif
