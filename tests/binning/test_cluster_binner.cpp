// binClusters (the CPU cluster builder) against a brute-force reference: random points inside the
// view frustum, every light whose sphere holds the point must be in the list of the point's
// cluster (the pixel's tile x the slice of its view distance) unless that cluster dropped lights —
// a conservative culler never misses a light. Plus the slice maths, occupancy, drop and unbounded.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "BinningTestUtil.h"
#include "ClusterBinner.h"

using namespace tl::binning;

namespace {

ClusterGrid grid(uint32_t slices, const TileGrid& tg, float nearZ = 0.1f, float farZ = 200.0f, float firstNear = 0.0f) {
    return ClusterGrid::make(tg, slices, nearZ, farZ, firstNear);
}

// sliceOf agrees with the boundary table: random distances 0.01 m .. 10 km land between their
// slice's boundaries, and a distance exactly on a boundary goes to the slice that starts there.
void expectSliceOfMatchesTable(const ClusterGrid& g, uint32_t seed) {
    const uint32_t n = g.slices;
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-3.0f, 3.0f);
    for (int i = 0; i < 2000; ++i) {
        float d = 0.1f * std::pow(10.0f, u(rng) + 1.0f);
        uint32_t k = g.sliceOf(d);
        ASSERT_LT(k, n);
        if (k > 0) {
            EXPECT_GE(d, g.boundary[k]) << d;
        }
        if (k + 1 < n) {
            EXPECT_LT(d, g.boundary[k + 1]) << d;
        }
    }
    for (uint32_t k = 1; k < n; ++k) EXPECT_EQ(g.sliceOf(g.boundary[k]), k);
}

}  // namespace

TEST(ClusterGrid, SlicesAreExponentialAndSliceOfMatchesTheTable) {
    TileGrid tg = TileGrid::make(320, 180, 16);
    for (uint32_t n : {1u, 7u, 24u, 32u, 33u, 64u}) {
        ClusterGrid g = grid(n, tg);
        ASSERT_EQ(g.boundary.size(), n + 1);
        EXPECT_FLOAT_EQ(g.boundary.front(), 0.1f);
        EXPECT_NEAR(g.boundary.back(), 200.0f, 1e-3f);
        for (uint32_t k = 0; k + 1 < n; ++k) {   // constant ratio between boundaries
            EXPECT_GT(g.boundary[k + 1], g.boundary[k]);
            EXPECT_NEAR(g.boundary[k + 1] / g.boundary[k], g.boundary[1] / g.boundary[0], 1e-3);
        }
        expectSliceOfMatchesTable(g, n);
        EXPECT_EQ(g.sliceOf(0.0f), 0u);
        EXPECT_EQ(g.sliceOf(1e9f), n - 1);
        EXPECT_EQ(g.sliceOf(std::nanf("")), 0u);
    }
}

// cluster_near: slice 0 ends at the given distance, the others are exponential from there to far;
// sliceOf still agrees with the table everywhere; 0 (or out of range) is the plain spacing.
TEST(ClusterGrid, FirstSliceEndsAtClusterNear) {
    TileGrid tg = TileGrid::make(320, 180, 16);
    for (uint32_t n : {2u, 24u, 64u}) {
        ClusterGrid g = grid(n, tg, 0.1f, 200.0f, 3.0f);
        ASSERT_EQ(g.boundary.size(), n + 1);
        EXPECT_FLOAT_EQ(g.boundary[0], 0.1f);
        EXPECT_FLOAT_EQ(g.boundary[1], 3.0f);
        EXPECT_NEAR(g.boundary[n], 200.0f, 1e-2f);
        for (uint32_t k = 1; k + 1 < n; ++k)
            EXPECT_NEAR(g.boundary[k + 1] / g.boundary[k], g.boundary[2] / g.boundary[1], 1e-3) << k;
        expectSliceOfMatchesTable(g, n);
    }
    ClusterGrid plain = grid(24, tg), zero = grid(24, tg, 0.1f, 200.0f, 0.0f), past = grid(24, tg, 0.1f, 200.0f, 500.0f);
    EXPECT_EQ(plain.boundary, zero.boundary);
    EXPECT_LT(past.boundary[1], 200.0f);   // clamped inside (near, far)
    EXPECT_EQ(grid(1, tg, 0.1f, 200.0f, 3.0f).boundary.back(), grid(1, tg).boundary.back());
}

TEST(ClusterBinner, NeverMissesALightTouchingAPointOfTheCluster) {
    for (uint32_t seed = 1; seed <= 10; ++seed) {
        TileGrid tg = TileGrid::make(seed % 2 ? 333 : 320, 181, seed % 3 == 0 ? 7 : 16);
        test::Scene sc = test::randomScene(seed, tg, 200);
        ClusterGrid g = grid(seed % 2 ? 24 : 64, tg, 0.1f, 200.0f, seed % 3 == 1 ? 4.0f : 0.0f);   // some with cluster_near
        for (BoundsMethod m : {BoundsMethod::Sphere, BoundsMethod::AabbCorners}) {
            ClusterOptions o;
            o.bounds = m;
            o.overflow = OverflowPolicy::Unbounded;
            ClusterLists L;
            binClusters(sc.lights, sc.view, sc.proj, g, {}, o, L);
            ASSERT_EQ(L.count.size(), g.clusterCount());
            const glm::mat4 inv = glm::inverse(sc.proj * sc.view);
            std::mt19937 rng(seed * 7 + uint32_t(m));
            std::uniform_real_distribution<float> ux(0.0f, float(tg.width)), uy(0.0f, float(tg.height)), ud(0.0f, 1.0f);
            int checked = 0;
            for (int i = 0; i < 20000; ++i) {
                float px = ux(rng), py = uy(rng);
                float d = g.nearZ * std::pow(60.0f / g.nearZ, ud(rng));   // view distance, near .. 60 m
                // The world point at pixel (px, py), view distance d.
                glm::vec4 ndcNear(2.0f * px / tg.width - 1.0f, 2.0f * py / tg.height - 1.0f, -1.0f, 1.0f);
                glm::vec4 w = inv * ndcNear;
                glm::vec3 pn = glm::vec3(w) / w.w;
                glm::vec3 eye = glm::vec3(glm::inverse(sc.view)[3]);
                glm::vec3 dirView = glm::vec3(sc.view * glm::vec4(pn, 1.0f));
                glm::vec3 pView = dirView * (d / -dirView.z);
                glm::vec3 p = glm::vec3(glm::inverse(sc.view) * glm::vec4(pView, 1.0f));
                (void)eye;
                uint32_t t = tg.index(std::min(uint32_t(px) / tg.tileSize, tg.tilesX - 1), std::min(uint32_t(py) / tg.tileSize, tg.tilesY - 1));
                uint32_t c = g.index(t, g.sliceOf(d));
                auto list = L.list(c);
                for (uint32_t id = 0; id < sc.lights.size(); ++id) {
                    const glm::vec4 l = sc.lights[id];
                    float dist = glm::length(glm::vec3(l) - p);
                    if (dist > l.w * 0.999f) continue;
                    ++checked;
                    EXPECT_TRUE(std::find(list.begin(), list.end(), id) != list.end())
                        << "seed " << seed << " light " << id << " missing from cluster " << c;
                }
            }
            EXPECT_GT(checked, 1000) << "the test should exercise many light-point pairs";
        }
    }
}

TEST(ClusterBinner, OccupancyDropAndUnbounded) {
    TileGrid tg = TileGrid::make(320, 180, 32);
    test::Scene sc = test::randomScene(3, tg, 3000);
    ClusterGrid g = grid(32, tg);
    std::vector<uint64_t> occ(tg.tileCount());
    std::mt19937 rng(5);
    for (uint64_t& m : occ) m = (uint64_t(rng()) << 32 | rng()) & uint64_t(rng()) & 0xffffffffull;   // ~1/4 of the slices
    ClusterOptions o;
    o.overflow = OverflowPolicy::Unbounded;
    ClusterLists all, un, dr;
    binClusters(sc.lights, sc.view, sc.proj, g, {}, o, all);
    binClusters(sc.lights, sc.view, sc.proj, g, occ, o, un);
    o.overflow = OverflowPolicy::Drop;
    o.depth = 5;
    binClusters(sc.lights, sc.view, sc.proj, g, occ, o, dr);
    EXPECT_EQ(un.visibleLights, all.visibleLights);
    EXPECT_GT(dr.droppedRefs(), 0u);
    for (uint32_t t = 0; t < tg.tileCount(); ++t)
        for (uint32_t k = 0; k < g.slices; ++k) {
            uint32_t c = g.index(t, k);
            bool occupied = (occ[t] >> k) & 1u;
            if (!occupied) {
                EXPECT_EQ(un.count[c], 0u);
                EXPECT_EQ(dr.count[c] + dr.dropped[c], 0u);
                continue;
            }
            // Occupied clusters get exactly the lists they would get without occupancy.
            auto a = all.list(c), b = un.list(c), d = dr.list(c);
            ASSERT_TRUE(std::equal(a.begin(), a.end(), b.begin(), b.end())) << c;
            ASSERT_TRUE(std::is_sorted(b.begin(), b.end()));
            // Drop keeps the first `depth` ids and counts the rest.
            EXPECT_EQ(dr.count[c], std::min<uint32_t>(un.count[c], 5));
            EXPECT_EQ(dr.dropped[c], un.count[c] - dr.count[c]);
            ASSERT_TRUE(std::equal(d.begin(), d.end(), b.begin()));
        }
    EXPECT_EQ(dr.saturatedClusters(), uint32_t(std::count_if(un.count.begin(), un.count.end(), [](uint32_t n) { return n >= 5; })));
    EXPECT_EQ(un.occupiedClusters(), uint32_t([&] { uint32_t n = 0; for (uint64_t m : occ) n += __builtin_popcountll(m); return n; }()));
}

TEST(ClusterBinner, ImportanceKeepsTheMostImportantInAscendingId) {
    TileGrid tg = TileGrid::make(320, 180, 32);
    test::Scene sc = test::randomScene(4, tg, 2000);
    ClusterGrid g = grid(16, tg);
    ClusterOptions o;
    o.overflow = OverflowPolicy::Unbounded;
    ClusterLists un, im, dr;
    binClusters(sc.lights, sc.view, sc.proj, g, {}, o, un);
    o.overflow = OverflowPolicy::Importance;
    o.depth = 4;
    binClusters(sc.lights, sc.view, sc.proj, g, {}, o, im);
    o.overflow = OverflowPolicy::Drop;
    binClusters(sc.lights, sc.view, sc.proj, g, {}, o, dr);
    EXPECT_EQ(im.count, dr.count);
    EXPECT_EQ(im.dropped, dr.dropped);
    ASSERT_GT(im.droppedRefs(), 0u);
    int differentFromDrop = 0;
    for (uint32_t c = 0; c < g.clusterCount(); ++c) {
        auto a = im.list(c), all = un.list(c), d = dr.list(c);
        ASSERT_TRUE(std::is_sorted(a.begin(), a.end()));
        for (uint32_t id : a) ASSERT_TRUE(std::binary_search(all.begin(), all.end(), id));
        differentFromDrop += !std::equal(a.begin(), a.end(), d.begin(), d.end());
        if (im.dropped[c] == 0) {
            ASSERT_TRUE(std::equal(a.begin(), a.end(), all.begin(), all.end()));
        }
    }
    EXPECT_GT(differentFromDrop, 0) << "importance should keep other lights than drop somewhere";
}
