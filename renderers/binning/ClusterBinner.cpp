#include "ClusterBinner.h"

#include <algorithm>
#include <cmath>

#include "cluster_shared.h"
#include "light_bounds.h"

namespace tl::binning {

ClusterGrid ClusterGrid::make(const TileGrid& tiles, uint32_t slices, float nearZ, float farZ, float firstNear) {
    ClusterGrid g;
    g.tiles = tiles;
    g.slices = std::clamp<uint32_t>(slices, 1, gpu::TL_MAX_CLUSTER_SLICES);
    g.nearZ = nearZ;
    g.farZ = std::max(farZ, nearZ * 1.0001f);
    const float plain = g.nearZ * std::pow(g.farZ / g.nearZ, 1.0f / float(g.slices));
    g.firstZ = firstNear > 0.0f && g.slices > 1 ? std::clamp(firstNear, g.nearZ * 1.0001f, g.farZ * 0.9999f) : plain;
    g.boundary.resize(g.slices + 1);
    for (uint32_t k = 0; k <= g.slices; ++k) g.boundary[k] = gpu::tl_clusterSliceBoundary(k, g.slices, g.nearZ, g.firstZ, g.farZ);
    return g;
}

uint32_t ClusterGrid::sliceOf(float d) const {
    // The same steps as clusterSliceOf() in shaders/clustered/cluster_common.glsl: a log() guess
    // from the table's own ends, then fixed up by comparisons with the table.
    if (slices <= 1 || !(d >= boundary[1])) return 0;   // also NaN
    float guess = 1.0f + std::floor(std::log(d / boundary[1]) / std::log(boundary[slices] / boundary[1]) * float(slices - 1));
    uint32_t k = uint32_t(std::clamp(guess, 0.0f, float(slices - 1)));
    while (k + 1 < slices && d >= boundary[k + 1]) ++k;
    while (k > 0 && d < boundary[k]) --k;
    return k;
}

uint64_t ClusterLists::totalRefs() const {
    uint64_t s = 0;
    for (uint32_t c : count) s += c;
    return s;
}
uint64_t ClusterLists::droppedRefs() const {
    uint64_t s = 0;
    for (uint32_t d : dropped) s += d;
    return s;
}
uint32_t ClusterLists::maxCount() const { return count.empty() ? 0 : *std::max_element(count.begin(), count.end()); }
uint32_t ClusterLists::occupiedClusters() const {
    uint32_t n = 0;
    for (uint64_t m : occupancy) n += uint32_t(__builtin_popcountll(m));
    return n;
}
double ClusterLists::meanCount() const {
    uint32_t n = occupiedClusters();
    return n ? double(totalRefs()) / n : 0.0;
}
uint32_t ClusterLists::saturatedClusters() const {
    if (policy == OverflowPolicy::Unbounded) return 0;
    return uint32_t(std::count_if(count.begin(), count.end(), [&](uint32_t c) { return c >= depth && depth > 0; }));
}

namespace {

struct Candidate {
    uint32_t id;
    glm::ivec4 tiles;   // tx0, ty0, tx1, ty1
    uint32_t k0, k1;    // slice range
    glm::vec4 rect;     // pixel rect (importance)
    float weight;       // r / max(|c|, near) * power (importance)
};

// Importance of a light for a tile (shared by all the tile's slices): the tile's coverage by the
// light's pixel rect x r / max(|c|, near) x its power -- tileImportance() of the GPU tilers.
float clusterImportance(const Candidate& cd, const TileGrid& g, uint32_t t) {
    const glm::vec4 r = g.tilePixelRect(t % g.tilesX, t / g.tilesX);
    const float ox = std::max(0.0f, std::min(cd.rect.z, r.z) - std::max(cd.rect.x, r.x)) / (r.z - r.x);
    const float oy = std::max(0.0f, std::min(cd.rect.w, r.w) - std::max(cd.rect.y, r.y)) / (r.w - r.y);
    return ox * oy * cd.weight;
}

}  // namespace

void binClusters(std::span<const glm::vec4> lightsWorld, const glm::mat4& view, const glm::mat4& proj,
                 const ClusterGrid& grid, std::span<const uint64_t> occupancy, const ClusterOptions& o, ClusterLists& out,
                 std::span<const float> lightPower) {
    const TileGrid& tg = grid.tiles;
    const uint32_t tiles = tg.tileCount(), clusters = grid.clusterCount(), N = grid.slices;
    out.grid = grid;
    out.depth = std::max<uint32_t>(o.depth, 1);
    out.policy = o.overflow;
    const uint64_t all = N >= 64 ? ~0ull : ((1ull << N) - 1);
    out.occupancy.assign(tiles, all);
    if (occupancy.size() == tiles)
        for (uint32_t t = 0; t < tiles; ++t) out.occupancy[t] = occupancy[t] & all;
    out.offset.assign(clusters, 0);
    out.count.assign(clusters, 0);
    out.dropped.assign(clusters, 0);
    out.visibleLights = 0;

    const glm::vec2 vp(float(tg.width), float(tg.height));
    const glm::mat4 viewProj = proj * view;
    std::vector<Candidate> cand;
    cand.reserve(lightsWorld.size() / 4 + 16);
    for (uint32_t i = 0; i < lightsWorld.size(); ++i) {
        const glm::vec4 L = lightsWorld[i];
        const glm::vec3 c = glm::vec3(view * glm::vec4(glm::vec3(L), 1.0f));
        if (!gpu::tl_sphereInFrustum(c, L.w, proj)) continue;
        ++out.visibleLights;
        glm::vec4 rect;
        if (o.bounds == BoundsMethod::Sphere) rect = gpu::tl_boundsSphereUnculled(c, L.w, proj, vp);
        else if (o.bounds == BoundsMethod::AabbCorners) rect = gpu::tl_boundsAabbCorners(glm::vec3(L), L.w, viewProj, vp);
        else rect = gpu::tl_boundsNaiveCorners(glm::vec3(L), L.w, viewProj, vp);
        glm::ivec4 r = gpu::tl_pixelRectToTiles(rect, tg.tileSize, tg.tilesX, tg.tilesY);
        if (r.x > r.z || r.y > r.w) continue;
        const float d = -c.z;
        const float pad = CLUSTER_DEPTH_PAD * (std::fabs(d) + L.w);
        float weight = L.w / std::max(glm::length(c), grid.nearZ);
        if (lightPower.size() == lightsWorld.size()) weight *= lightPower[i];
        cand.push_back({i, r, grid.sliceOf(d - L.w - pad), grid.sliceOf(d + L.w + pad), rect, weight});
    }
    // Count (raw) per cluster.
    std::vector<uint32_t> raw(clusters, 0);
    auto forEach = [&](const Candidate& cd, auto&& fn) {
        const uint64_t range = (cd.k1 >= 63 ? ~0ull : ((1ull << (cd.k1 + 1)) - 1)) & ~((1ull << cd.k0) - 1);
        for (int ty = cd.tiles.y; ty <= cd.tiles.w; ++ty)
            for (int tx = cd.tiles.x; tx <= cd.tiles.z; ++tx) {
                const uint32_t t = tg.index(uint32_t(tx), uint32_t(ty));
                uint64_t m = out.occupancy[t] & range;
                while (m) {
                    const uint32_t k = uint32_t(__builtin_ctzll(m));
                    m &= m - 1;
                    fn(grid.index(t, k));
                }
            }
    };
    for (const Candidate& cd : cand) forEach(cd, [&](uint32_t c) { ++raw[c]; });
    uint64_t total = 0;
    const bool drop = out.policy != OverflowPolicy::Unbounded;
    for (uint32_t c = 0; c < clusters; ++c) {
        const uint32_t keep = drop ? std::min(raw[c], out.depth) : raw[c];
        out.offset[c] = uint32_t(total);
        out.dropped[c] = raw[c] - keep;
        total += keep;
    }
    out.indices.assign(size_t(total), 0u);
    if (out.policy != OverflowPolicy::Importance) {
        for (const Candidate& cd : cand)
            forEach(cd, [&](uint32_t c) {
                const uint32_t keep = raw[c] - out.dropped[c];
                if (out.count[c] < keep) out.indices[out.offset[c] + out.count[c]++] = cd.id;
            });
        return;
    }
    // Importance: every candidate of an overflowing cluster is gathered (candidate index, in
    // ascending id), then the cluster keeps its `depth` most important (ties: lower id), written
    // in ascending id -- the rule of the tile binners and of the GPU (cluster_cull.comp).
    std::vector<uint32_t> ovOff(clusters + 1, 0);
    for (uint32_t c = 0; c < clusters; ++c) ovOff[c + 1] = ovOff[c] + (out.dropped[c] ? raw[c] : 0);
    std::vector<uint32_t> ov(ovOff[clusters]), ovCur(ovOff.begin(), ovOff.end() - 1);
    for (uint32_t ci = 0; ci < cand.size(); ++ci)
        forEach(cand[ci], [&](uint32_t c) {
            if (out.dropped[c]) ov[ovCur[c]++] = ci;
            else out.indices[out.offset[c] + out.count[c]++] = cand[ci].id;
        });
    std::vector<std::pair<float, uint32_t>> sel;
    for (uint32_t c = 0; c < clusters; ++c) {
        if (!out.dropped[c]) continue;
        const uint32_t t = c / N;
        sel.clear();
        for (uint32_t k = ovOff[c]; k < ovOff[c + 1]; ++k) sel.push_back({clusterImportance(cand[ov[k]], tg, t), cand[ov[k]].id});
        const uint32_t keep = raw[c] - out.dropped[c];
        std::nth_element(sel.begin(), sel.begin() + (keep - 1), sel.end(), [](const auto& a, const auto& b) {
            return a.first != b.first ? a.first > b.first : a.second < b.second;
        });
        std::sort(sel.begin(), sel.begin() + keep, [](const auto& a, const auto& b) { return a.second < b.second; });
        for (uint32_t k = 0; k < keep; ++k) out.indices[out.offset[c] + out.count[c]++] = sel[k].second;
    }
}

}  // namespace tl::binning
