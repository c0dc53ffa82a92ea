// Tests of CpuBinner against the brute-force reference (BinningTestUtil.h), and of its policies,
// variants and determinism.
#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <numeric>
#include <set>
#include <thread>

#include "BinningTestUtil.h"
#include "CpuBinner.h"
#include "ModeChoice.h"

using namespace tl::binning;
using tl::binning::test::Scene;

namespace {

struct Config {
    BoundsMethod bounds;
    bool refine;
    const char* name;
};
const Config CONFIGS[] = {{BoundsMethod::Sphere, true, "sphere+rows"},
                          {BoundsMethod::Sphere, false, "sphere"},
                          {BoundsMethod::AabbCorners, false, "aabb-corners"},
                          {BoundsMethod::NaiveCorners, false, "naive-corners"}};

TileLists binScene(const Scene& s, const TileGrid& g, BinningOptions o, std::span<const glm::vec2> tileDepth = {})
{
    CpuBinner b;
    b.setOptions(o);
    TileLists out;
    b.bin(s.lights, s.view, s.proj, g, out, tileDepth);
    return out;
}

BinningOptions opts(BoundsMethod m, OverflowPolicy p, CpuTilerVariant v, uint32_t depth = 128, bool refine = true,
                    int threads = 0)
{
    BinningOptions o;
    o.bounds = m;
    o.overflow = p;
    o.variant = v;
    o.tileDepth = depth;
    o.refineRows = refine;
    o.threads = threads;
    return o;
}

// A light straddling the near plane (its AABB straddles w = 0) without holding the eye: the
// naive corners flip and cut the rect short of the right edge of the screen.
Scene nearPlaneScene(const TileGrid& g)
{
    Scene s;
    s.proj = test::makeProj(90.0f, g);
    s.lights = {glm::vec4(1.05f, 0.0f, -0.95f, 1.0f)};
    return s;
}

}  // namespace

TEST(CpuBinnerReference, RandomScenesNoMissingLights)
{
    for (uint32_t tileSize : {16u, 7u}) {
        const TileGrid g = TileGrid::make(1000, 563, tileSize);
        uint64_t loose[4] = {}, refs = 0, naiveMissing = 0;
        for (uint32_t seed = 1; seed <= 12; ++seed) {
            const Scene s = test::randomScene(seed * 977 + tileSize, g);
            const test::Reference ref = test::buildReference(s, g);
            for (int k = 0; k < 4; ++k) {
                const Config& c = CONFIGS[k];
                for (auto v : {CpuTilerVariant::Thesis, CpuTilerVariant::Fast}) {
                    const TileLists l = binScene(s, g, opts(c.bounds, OverflowPolicy::Unbounded, v, 128, c.refine));
                    const test::Comparison cmp = test::compare(ref, l);
                    if (c.bounds == BoundsMethod::NaiveCorners) {
                        naiveMissing += cmp.missing;
                    } else {
                        EXPECT_EQ(cmp.missing, 0u) << c.name << " S=" << tileSize << " seed " << seed;
                    }
                    if (v == CpuTilerVariant::Fast) {
                        loose[k] += cmp.loose;
                        if (k == 0) refs += cmp.refs;
                    }
                }
            }
        }
        std::printf("[ reference ] S=%u, 12 scenes, %llu touching light-tile pairs; loose entries:", tileSize,
                    (unsigned long long)refs);
        for (int k = 0; k < 4; ++k) std::printf(" %s %llu (%.1f%%)", CONFIGS[k].name, (unsigned long long)loose[k],
                                                100.0 * double(loose[k]) / double(std::max<uint64_t>(refs, 1)));
        std::printf("; naive-corners missing %llu\n", (unsigned long long)naiveMissing);
        EXPECT_LT(loose[0], loose[1]);  // the row refinement removes loose tiles
        EXPECT_LT(loose[1], loose[2]);  // the exact rect beats the AABB corners
    }
}

TEST(CpuBinnerReference, NaiveCornersLoseTheNearPlaneLight)
{
    const TileGrid g = TileGrid::make(1000, 563, 16);
    const Scene s = nearPlaneScene(g);
    const test::Reference ref = test::buildReference(s, g);
    for (auto v : {CpuTilerVariant::Thesis, CpuTilerVariant::Fast}) {
        const auto naive = test::compare(ref, binScene(s, g, opts(BoundsMethod::NaiveCorners, OverflowPolicy::Unbounded, v)));
        EXPECT_GT(naive.missing, 50u) << "naive-corners was expected to lose the light in many tiles";
        for (const Config& c : CONFIGS) {
            if (c.bounds == BoundsMethod::NaiveCorners) continue;
            const auto cmp = test::compare(ref, binScene(s, g, opts(c.bounds, OverflowPolicy::Unbounded, v, 128, c.refine)));
            EXPECT_EQ(cmp.missing, 0u) << c.name;
            EXPECT_GT(cmp.refs, 100u);
        }
    }
}

TEST(CpuBinnerReference, CameraInsideLightAndLightsBehind)
{
    const TileGrid g = TileGrid::make(1000, 563, 7);
    Scene s;
    s.view = glm::lookAt(glm::vec3(2, 1, 3), glm::vec3(2, 1, -10), glm::vec3(0, 1, 0));
    s.proj = test::makeProj(60.0f, g);
    s.lights = {glm::vec4(2.5f, 1.2f, 3.5f, 0.5f),    // behind the camera
                glm::vec4(2.0f, 1.0f, 10.0f, 3.0f),   // behind, big
                glm::vec4(2.3f, 0.8f, 3.2f, 2.0f)};   // holds the eye
    const test::Reference ref = test::buildReference(s, g);
    for (const Config& c : CONFIGS) {
        for (auto v : {CpuTilerVariant::Thesis, CpuTilerVariant::Fast}) {
            const TileLists l = binScene(s, g, opts(c.bounds, OverflowPolicy::Unbounded, v, 128, c.refine));
            EXPECT_EQ(l.visibleLights, 1u) << c.name;
            if (c.bounds == BoundsMethod::NaiveCorners) continue;
            EXPECT_EQ(test::compare(ref, l).missing, 0u) << c.name;
            for (uint32_t t = 0; t < g.tileCount(); ++t) ASSERT_EQ(l.list(t).size(), 1u) << c.name << " tile " << t;
            EXPECT_EQ(l.list(0)[0], 2u);
        }
    }
}

TEST(CpuBinnerReference, ZeroLights)
{
    const TileGrid g = TileGrid::make(1000, 563, 16);
    Scene s;
    s.proj = test::makeProj(60.0f, g);
    for (auto p : {OverflowPolicy::Drop, OverflowPolicy::Importance, OverflowPolicy::Unbounded}) {
        for (auto v : {CpuTilerVariant::Thesis, CpuTilerVariant::Fast}) {
            const TileLists l = binScene(s, g, opts(BoundsMethod::Sphere, p, v));
            EXPECT_EQ(l.visibleLights, 0u);
            EXPECT_EQ(l.totalRefs(), 0u);
            EXPECT_EQ(l.droppedRefs(), 0u);
            EXPECT_EQ(l.count.size(), g.tileCount());
            EXPECT_EQ(l.maxCount(), 0u);
        }
    }
}

TEST(CpuBinnerReference, HundredThousandLightsInOneTile)
{
    const TileGrid g = TileGrid::make(1000, 563, 16);
    Scene s;
    s.proj = test::makeProj(60.0f, g);
    // Tile (20, 10): pixels [320,336) x [160,176). Unproject its centre ray at depth 10.
    const glm::mat4 inv = glm::inverse(s.proj);
    const glm::vec4 ndc((328.0f / 1000.0f) * 2 - 1, (168.0f / 563.0f) * 2 - 1, 0.0f, 1.0f);
    glm::vec4 dir = inv * ndc;
    const glm::vec3 ray = glm::normalize(glm::vec3(dir) / dir.w);
    const uint32_t n = 100000, tile = g.index(20, 10);
    for (uint32_t i = 0; i < n; ++i) s.lights.emplace_back(ray * (10.0f + 0.0001f * float(i % 100)), 0.01f);
    for (auto v : {CpuTilerVariant::Thesis, CpuTilerVariant::Fast}) {
        const TileLists drop = binScene(s, g, opts(BoundsMethod::Sphere, OverflowPolicy::Drop, v, 128));
        EXPECT_EQ(drop.visibleLights, n);
        EXPECT_EQ(drop.count[tile], 128u);
        EXPECT_EQ(drop.dropped[tile], n - 128);
        EXPECT_EQ(drop.totalRefs(), 128u);
        EXPECT_EQ(drop.saturatedTiles(), 1u);
        EXPECT_EQ(drop.overflowedTiles(), 1u);
        for (uint32_t k = 0; k < 128; ++k) ASSERT_EQ(drop.list(tile)[k], k);
        const TileLists all = binScene(s, g, opts(BoundsMethod::Sphere, OverflowPolicy::Unbounded, v));
        EXPECT_EQ(all.count[tile], n);
        EXPECT_EQ(all.totalRefs(), n);
        EXPECT_EQ(all.droppedRefs(), 0u);
        const auto list = all.list(tile);
        for (uint32_t k = 0; k < n; ++k) ASSERT_EQ(list[k], k);
    }
}

TEST(CpuBinnerPolicies, TileDepthOneKeepsLowestId)
{
    const TileGrid g = TileGrid::make(1000, 563, 7);
    const Scene s = test::randomScene(5, g);
    for (auto v : {CpuTilerVariant::Thesis, CpuTilerVariant::Fast}) {
        const TileLists all = binScene(s, g, opts(BoundsMethod::Sphere, OverflowPolicy::Unbounded, v));
        const TileLists one = binScene(s, g, opts(BoundsMethod::Sphere, OverflowPolicy::Drop, v, 1));
        ASSERT_EQ(one.indices.size(), g.tileCount());
        for (uint32_t t = 0; t < g.tileCount(); ++t) {
            ASSERT_EQ(one.count[t], std::min(all.count[t], 1u));
            ASSERT_EQ(one.dropped[t], all.count[t] - one.count[t]);
            if (all.count[t]) {
                ASSERT_EQ(one.list(t)[0], all.list(t)[0]);
            }
        }
        EXPECT_GT(one.droppedRefs(), 0u);
    }
}

// Both layouts: fixed (offset = tile * depth: the thesis loop) and compact (the fast variant's
// Drop paths, rows and plain rects: lists tile after tile, or, in a plain-rects band no tile of
// which can saturate, row by row from each row's start). Either way each tile's range lies inside the buffer,
// ranges do not overlap, and no slot outside them is written. Depth 6 saturates most bands,
// depth 200 none (with the AVX-512 sweep: the direct bands).
TEST(CpuBinnerPolicies, DropKeepsFirstDepthAndNeverWritesPastIt)
{
    const TileGrid g = TileGrid::make(1000, 563, 16);
    const Scene s = test::randomScene(21, g, 400);
    const uint32_t GUARD = 0xDEADBEEFu;
    struct Case { CpuTilerVariant v; bool refine; bool compact; uint32_t depth; };
    const Case cases[] = {{CpuTilerVariant::Thesis, true, false, 6}, {CpuTilerVariant::Fast, true, true, 6},
                          {CpuTilerVariant::Fast, false, true, 6}, {CpuTilerVariant::Fast, false, true, 200}};
    for (const Case& c : cases) {
        const uint32_t depth = c.depth;
        const std::string what = std::string(toString(c.v)) + (c.refine ? " rows" : " rects") + " depth " + std::to_string(depth);
        const TileLists all = binScene(s, g, opts(BoundsMethod::Sphere, OverflowPolicy::Unbounded, c.v, 128, c.refine));
        CpuBinner b;
        b.setOptions(opts(BoundsMethod::Sphere, OverflowPolicy::Drop, c.v, depth, c.refine));
        TileLists l;
        b.bin(s.lights, s.view, s.proj, g, l);
        // Poison every slot, rebin into the same buffers: only [offset, offset+count) may change.
        std::fill(l.indices.begin(), l.indices.end(), GUARD);
        const uint32_t* data = l.indices.data();
        b.bin(s.lights, s.view, s.proj, g, l);
        EXPECT_EQ(l.indices.data(), data) << what << ": buffer reallocated";
        if (c.compact) {
            ASSERT_EQ(l.indices.size(), l.totalRefs()) << what;
        } else {
            ASSERT_EQ(l.indices.size(), size_t(g.tileCount()) * depth) << what;
        }
        std::vector<uint8_t> owned(l.indices.size(), 0);
        uint32_t overflowed = 0;
        for (uint32_t t = 0; t < g.tileCount(); ++t) {
            if (!c.compact) {
                ASSERT_EQ(l.offset[t], t * depth) << what;
            }
            ASSERT_LE(l.count[t], depth);
            ASSERT_EQ(l.count[t], std::min(all.count[t], depth)) << what;
            ASSERT_EQ(l.dropped[t], all.count[t] - l.count[t]) << what;
            ASSERT_LE(size_t(l.offset[t]) + l.count[t], l.indices.size()) << what << " tile " << t;
            overflowed += l.dropped[t] > 0;
            for (uint32_t k = 0; k < l.count[t]; ++k) {
                ASSERT_EQ(owned[l.offset[t] + k], 0) << what << ": tiles' ranges overlap at tile " << t;
                owned[l.offset[t] + k] = 1;
                ASSERT_EQ(l.indices[l.offset[t] + k], all.list(t)[k]) << what << " tile " << t;
            }
        }
        for (size_t i = 0; i < owned.size(); ++i) {
            if (!owned[i]) {
                ASSERT_EQ(l.indices[i], GUARD) << what << ": slot " << i << " outside every list written";
            }
        }
        if (depth == 6) {
            EXPECT_GT(overflowed, 10u);
        } else {
            EXPECT_EQ(overflowed, 0u);
        }
        EXPECT_EQ(l.overflowedTiles(), overflowed);
        EXPECT_GE(l.saturatedTiles(), overflowed);
        EXPECT_EQ(l.droppedRefs() + l.totalRefs(), all.totalRefs());
    }
}

TEST(CpuBinnerPolicies, UnboundedNeverDrops)
{
    const TileGrid g = TileGrid::make(1000, 563, 16);
    const Scene s = test::randomScene(3, g, 400);
    for (auto v : {CpuTilerVariant::Thesis, CpuTilerVariant::Fast}) {
        const TileLists l = binScene(s, g, opts(BoundsMethod::Sphere, OverflowPolicy::Unbounded, v, 2));
        EXPECT_EQ(l.droppedRefs(), 0u);
        EXPECT_EQ(l.saturatedTiles(), 0u);
        EXPECT_GT(l.maxCount(), 2u);
        EXPECT_EQ(l.indices.size(), l.totalRefs());
        uint32_t expect = 0;
        for (uint32_t t = 0; t < g.tileCount(); ++t) {
            ASSERT_EQ(l.offset[t], expect);
            expect += l.count[t];
            const auto list = l.list(t);
            ASSERT_TRUE(std::is_sorted(list.begin(), list.end()));
        }
    }
}

TEST(CpuBinnerPolicies, ImportanceKeepsBiggestContributors)
{
    const TileGrid g = TileGrid::make(1000, 563, 32);
    Scene s;
    s.proj = test::makeProj(60.0f, g);
    // 16 small, far lights first (low ids), then 4 big near ones, all over the screen centre.
    for (int i = 0; i < 16; ++i) s.lights.emplace_back(0.05f * float(i - 8), 0.0f, -40.0f, 0.5f);
    for (int i = 0; i < 4; ++i) s.lights.emplace_back(0.1f * float(i), 0.0f, -6.0f, 2.0f);
    const uint32_t tile = g.index(500 / 32, 281 / 32);  // holds the screen centre
    for (auto v : {CpuTilerVariant::Thesis, CpuTilerVariant::Fast}) {
        const TileLists imp = binScene(s, g, opts(BoundsMethod::Sphere, OverflowPolicy::Importance, v, 4));
        const TileLists drop = binScene(s, g, opts(BoundsMethod::Sphere, OverflowPolicy::Drop, v, 4));
        ASSERT_EQ(imp.count[tile], 4u);
        EXPECT_EQ(imp.dropped[tile], 16u);
        const auto kept = imp.list(tile);
        EXPECT_EQ(std::vector<uint32_t>(kept.begin(), kept.end()), (std::vector<uint32_t>{16, 17, 18, 19}));
        const auto first = drop.list(tile);
        EXPECT_EQ(std::vector<uint32_t>(first.begin(), first.end()), (std::vector<uint32_t>{0, 1, 2, 3}));
    }
    // With the tiles' depth ranges (a wall at 39.5-41 m behind the centre): the near lights reach
    // no surface there and score 0, so four far ones are kept (the best covering of them, the same
    // for both variants); with the wall at 6 m the near ones again. A range no light reaches (or
    // an empty one): all tie, lowest ids, as drop. A span of the wrong size is ignored.
    auto keptWith = [&](CpuTilerVariant v, std::span<const glm::vec2> depth) {
        const TileLists l = binScene(s, g, opts(BoundsMethod::Sphere, OverflowPolicy::Importance, v, 4), depth);
        const auto k = l.list(tile);
        EXPECT_EQ(l.dropped[tile], 16u);
        return std::vector<uint32_t>(k.begin(), k.end());
    };
    auto everywhere = [&](glm::vec2 z) { return std::vector<glm::vec2>(g.tileCount(), z); };
    const auto farWall = everywhere({39.5f, 41.0f});
    const std::vector<uint32_t> far = keptWith(CpuTilerVariant::Thesis, farWall);
    ASSERT_EQ(far.size(), 4u);
    EXPECT_LT(far.back(), 16u) << "a near light kept where only the far ones reach the wall";
    EXPECT_EQ(keptWith(CpuTilerVariant::Fast, farWall), far);
    for (auto v : {CpuTilerVariant::Thesis, CpuTilerVariant::Fast}) {
        EXPECT_EQ(keptWith(v, everywhere({5.5f, 6.5f})), (std::vector<uint32_t>{16, 17, 18, 19})) << toString(v);
        EXPECT_EQ(keptWith(v, everywhere({100.0f, 120.0f})), (std::vector<uint32_t>{0, 1, 2, 3})) << toString(v);
        EXPECT_EQ(keptWith(v, everywhere({2.0f, 3.0f})), (std::vector<uint32_t>{0, 1, 2, 3})) << toString(v);   // all behind it
        EXPECT_EQ(keptWith(v, everywhere({1.0f, -1.0f})), (std::vector<uint32_t>{0, 1, 2, 3})) << toString(v);
        EXPECT_EQ(keptWith(v, std::vector<glm::vec2>(3, glm::vec2(39.5f, 41.0f))), (std::vector<uint32_t>{16, 17, 18, 19}));
    }
    // Light power (bin()'s lightPower): a far light 1000x brighter than the rest displaces one
    // of the near ones; all equal powers change nothing; a span of the wrong size is ignored.
    for (auto v : {CpuTilerVariant::Thesis, CpuTilerVariant::Fast}) {
        std::vector<float> power(s.lights.size(), 1.0f);
        auto keptBy = [&](std::span<const float> pw) {
            CpuBinner b;
            b.setOptions(opts(BoundsMethod::Sphere, OverflowPolicy::Importance, v, 4));
            TileLists l;
            b.bin(s.lights, s.view, s.proj, g, l, {}, pw);
            return std::vector<uint32_t>(l.list(tile).begin(), l.list(tile).end());
        };
        EXPECT_EQ(keptBy(power), (std::vector<uint32_t>{16, 17, 18, 19})) << toString(v);
        power[2] = 1000.0f;
        const std::vector<uint32_t> k = keptBy(power);
        ASSERT_EQ(k.size(), 4u);
        EXPECT_EQ(k.front(), 2u) << toString(v) << ": the bright far light is not kept";
        EXPECT_EQ(keptBy(std::span<const float>(power).first(5)), (std::vector<uint32_t>{16, 17, 18, 19})) << toString(v);
    }
    // On random scenes with random depth ranges: thesis and fast keep the same lights.
    {
        const TileGrid g3 = TileGrid::make(640, 360, 16);
        const Scene r = test::randomScene(11, g3, 300);
        std::mt19937 rng(5);
        std::uniform_real_distribution<float> u(0.0f, 40.0f);
        std::vector<glm::vec2> depth(g3.tileCount());
        for (glm::vec2& z : depth) { const float a = u(rng), b = u(rng); z = glm::vec2(std::min(a, b), std::max(a, b)); }
        const TileLists a = binScene(r, g3, opts(BoundsMethod::Sphere, OverflowPolicy::Importance, CpuTilerVariant::Thesis, 3), depth);
        const TileLists b = binScene(r, g3, opts(BoundsMethod::Sphere, OverflowPolicy::Importance, CpuTilerVariant::Fast, 3), depth);
        const TileLists plain = binScene(r, g3, opts(BoundsMethod::Sphere, OverflowPolicy::Importance, CpuTilerVariant::Fast, 3));
        ASSERT_GT(a.droppedRefs(), 0u);
        bool differs = false;
        for (uint32_t t = 0; t < g3.tileCount(); ++t) {
            ASSERT_TRUE(std::ranges::equal(a.list(t), b.list(t))) << "tile " << t;
            ASSERT_EQ(a.dropped[t], b.dropped[t]);
            differs |= !std::ranges::equal(a.list(t), plain.list(t));
        }
        EXPECT_TRUE(differs) << "the depth ranges changed no tile's choice";
    }
    // On random scenes the kept sets are subsets of the candidates, ascending, as many as fit.
    const TileGrid g2 = TileGrid::make(1000, 563, 16);
    const Scene r = test::randomScene(9, g2, 400);
    const TileLists all = binScene(r, g2, opts(BoundsMethod::Sphere, OverflowPolicy::Unbounded, CpuTilerVariant::Fast));
    const TileLists imp = binScene(r, g2, opts(BoundsMethod::Sphere, OverflowPolicy::Importance, CpuTilerVariant::Fast, 5));
    for (uint32_t t = 0; t < g2.tileCount(); ++t) {
        const auto a = all.list(t), k = imp.list(t);
        ASSERT_EQ(k.size(), std::min<size_t>(a.size(), 5));
        ASSERT_EQ(imp.dropped[t], a.size() - k.size());
        ASSERT_TRUE(std::is_sorted(k.begin(), k.end()));
        ASSERT_TRUE(std::includes(a.begin(), a.end(), k.begin(), k.end()));
    }
}

TEST(CpuBinnerDeterminism, ThesisAndFastGiveTheSameLists)
{
    for (uint32_t tileSize : {16u, 7u}) {
        const TileGrid g = TileGrid::make(1000, 563, tileSize);
        for (uint32_t seed = 1; seed <= 6; ++seed) {
            const Scene s = test::randomScene(seed * 31, g, 600);
            for (const Config& c : CONFIGS) {
                for (auto p : {OverflowPolicy::Drop, OverflowPolicy::Importance, OverflowPolicy::Unbounded}) {
                    const TileLists a = binScene(s, g, opts(c.bounds, p, CpuTilerVariant::Thesis, 8, c.refine));
                    const TileLists b = binScene(s, g, opts(c.bounds, p, CpuTilerVariant::Fast, 8, c.refine));
                    ASSERT_TRUE(test::sameLists(a, b)) << c.name << " " << toString(p) << " seed " << seed;
                }
            }
        }
    }
}

// Without the lights around the eye, no light reaches the near plane, so (on AVX-512 / AVX2 CPUs)
// the fast variant emits whole groups of 16 / 8 rects by compressed stores: the same lists as the thesis
// loop, for tile sizes that are and are not powers of two, saturating or not, 1 to 3 threads.
TEST(CpuBinnerDeterminism, FastPlainRectsMatchThesisWithoutNearLights)
{
    for (uint32_t tileSize : {16u, 7u, 32u}) {
        const TileGrid g = TileGrid::make(1000, 563, tileSize);
        for (uint32_t seed = 1; seed <= 6; ++seed) {
            // (sparse scenes too: row segments without a light after ones with lights)
            Scene s = test::randomScene(seed * 53 + tileSize, g, seed <= 4 ? 2000 : 60);
            std::vector<glm::vec4> far;
            for (size_t i = 0; i < s.lights.size(); ++i)
                if (i % 10) far.push_back(s.lights[i]);   // randomScene puts every 10th near the eye
            s.lights = far;
            for (uint32_t depth : {8u, 512u}) {
                const TileLists a = binScene(s, g, opts(BoundsMethod::Sphere, OverflowPolicy::Drop, CpuTilerVariant::Thesis, depth, false));
                for (int threads : {1, 2, 3})
                    for (uint32_t bandRows : {4u, 8u}) {
                        const uint32_t setting = bandRowsSetting();
                        setBandRows(bandRows);
                        const TileLists b = binScene(s, g, opts(BoundsMethod::Sphere, OverflowPolicy::Drop, CpuTilerVariant::Fast, depth, false, threads));
                        setBandRows(setting);
                        ASSERT_TRUE(test::sameLists(a, b)) << "tile " << tileSize << " seed " << seed << " depth " << depth
                                                           << " threads " << threads << " band rows " << bandRows;
                        ASSERT_TRUE(test::compactPacked(b)) << "tile " << tileSize << " seed " << seed << " threads " << threads;
                        ASSERT_EQ(a.visibleLights, b.visibleLights);
                    }
            }
        }
    }
}

TEST(CpuBinnerDeterminism, FastIdenticalAcrossThreadCounts)
{
    const TileGrid g = TileGrid::make(1000, 563, 16);
    for (uint32_t seed = 1; seed <= 4; ++seed) {
        const Scene s = test::randomScene(seed * 101, g, 3000);  // above the single-thread cut-off
        for (auto p : {OverflowPolicy::Drop, OverflowPolicy::Importance, OverflowPolicy::Unbounded}) {
            CpuBinner b;
            TileLists first;
            for (int threads : {1, 2, 3, 8}) {
                b.setOptions(opts(BoundsMethod::Sphere, p, CpuTilerVariant::Fast, 16, true, threads));
                TileLists l;
                for (int frame = 0; frame < 2; ++frame) b.bin(s.lights, s.view, s.proj, g, l);  // reused pool
                EXPECT_EQ(b.threadCount(), threads);
                if (threads == 1) {
                    first = l;
                    continue;
                }
                ASSERT_TRUE(test::sameLists(first, l)) << toString(p) << " threads " << threads;
            }
        }
    }
}

// One binner, one pool, frames alternating between the plain-rects path and the row path (two
// different regions, both open to workers that wake late: WorkerPool::runOpen), some after a
// pause long enough for the workers to fall asleep on the futex, so late workers meet finished
// and newer frames. Every frame's lists must still equal a single-thread binner's.
TEST(CpuBinnerPool, LateWorkersAndMixedRegions)
{
    const TileGrid g = TileGrid::make(1000, 563, 16);
    const Scene s = test::randomScene(901, g, 3000);
    const TileLists refRects = binScene(s, g, opts(BoundsMethod::Sphere, OverflowPolicy::Drop, CpuTilerVariant::Fast, 16, false, 1));
    const TileLists refRows = binScene(s, g, opts(BoundsMethod::Sphere, OverflowPolicy::Drop, CpuTilerVariant::Fast, 16, true, 1));
    CpuBinner b;
    TileLists l;
    for (int frame = 0; frame < 120; ++frame) {
        const bool rows = frame % 3 == 2;
        b.setOptions(opts(BoundsMethod::Sphere, OverflowPolicy::Drop, CpuTilerVariant::Fast, 16, rows, 3));
        if (frame % 7 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(2));
        b.bin(s.lights, s.view, s.proj, g, l);
        ASSERT_TRUE(test::sameLists(rows ? refRows : refRects, l)) << "frame " << frame;
    }
}

// threads = 0: each frame on one thread or on all (ModeChoice; Drop: in bands of 4 or 8 rows
// too), the lists the same either way:
// frame after frame, some after a pause (the workers asleep), every one equals a single-thread
// binner's, and on a machine with several cores both modes ran (the first frames measure both).
TEST(CpuBinnerPool, AdaptiveThreadsSameLists)
{
    const TileGrid g = TileGrid::make(1000, 563, 16);
    const Scene s = test::randomScene(4242, g, 3000);
    for (bool rows : {false, true}) {
        const TileLists ref = binScene(s, g, opts(BoundsMethod::Sphere, OverflowPolicy::Drop, CpuTilerVariant::Fast, 16, rows, 1));
        CpuBinner b;
        b.setOptions(opts(BoundsMethod::Sphere, OverflowPolicy::Drop, CpuTilerVariant::Fast, 16, rows, 0));
        TileLists l;
        std::set<int> used;
        std::set<uint32_t> bands;
        for (int frame = 0; frame < 80; ++frame) {
            if (frame % 9 == 4) std::this_thread::sleep_for(std::chrono::milliseconds(2));
            b.bin(s.lights, s.view, s.proj, g, l);
            used.insert(b.lastThreads());
            bands.insert(b.lastBandRows());
            ASSERT_TRUE(test::sameLists(ref, l)) << "rows " << rows << " frame " << frame;
        }
        const int all = b.threadCount();
        for (int t : used) EXPECT_TRUE(t == 1 || t == all) << t;
        if (all > 1) {
            EXPECT_EQ(used.size(), 2u);
        }
        if (bandRowsSetting() == 0) {   // (Drop, plain rects or rows: both band heights were measured)
            EXPECT_EQ(bands, (std::set<uint32_t>{4u, 8u}));
        }
    }
}

// The policy alone, on made-up times, two modes (one thread, all): both measured first (a burst
// each, only its last call counted), then the faster used, the other re-measured every PERIOD
// calls, and a change in the times followed; light-count classes apart.
TEST(ModeChoicePolicy, MeasuresBothThenUsesTheFaster)
{
    ModeChoice c;
    auto call = [&](size_t lights, double serialMs, double parallelMs) {
        const bool all = c.next(lights, 3u) == 1;
        c.record(all ? parallelMs : serialMs);
        return all;
    };
    // The first burst: all threads (the highest mode), only the third call counted.
    EXPECT_EQ(c.next(3000, 3u), 1); c.record(50.0);
    EXPECT_EQ(c.next(3000, 3u), 1); c.record(50.0);
    EXPECT_EQ(c.next(3000, 3u), 1); c.record(2.0);
    EXPECT_DOUBLE_EQ(c.ms(3000, 1), 2.0);
    // Then one thread, the same way.
    for (int i = 0; i < int(ModeChoice::BURST); ++i) EXPECT_FALSE(call(3000, 1.0, 2.0));
    EXPECT_DOUBLE_EQ(c.ms(3000, 0), 1.0);
    // One thread is faster: used, except for a burst of all threads every PERIOD calls.
    int parallel = 0;
    const int calls = 4 * int(ModeChoice::PERIOD);
    for (int i = 0; i < calls; ++i) parallel += call(3000, 1.0, 2.0);
    EXPECT_EQ(parallel, 4 * int(ModeChoice::BURST));
    // All threads become faster (e.g. frames now come back to back): the next re-measurement
    // finds it, and from then on all threads are used but for the bursts of one thread.
    for (int i = 0; i < int(ModeChoice::PERIOD) + int(ModeChoice::BURST); ++i) call(3000, 1.0, 0.5);
    EXPECT_DOUBLE_EQ(c.ms(3000, 1), 0.5);
    int serial = 0;
    for (int i = 0; i < calls; ++i) serial += !call(3000, 1.0, 0.5);
    EXPECT_EQ(serial, 4 * int(ModeChoice::BURST));
    // The mode in use follows its times smoothly.
    for (int i = 0; i < 20; ++i) call(3000, 1.0, 0.7);
    EXPECT_GT(c.ms(3000, 1), 0.69);
    EXPECT_LT(c.ms(3000, 1), 0.7);
    // Another class of light counts starts over.
    EXPECT_EQ(c.next(100000, 3u), 1);
    EXPECT_DOUBLE_EQ(c.ms(100000, 0), 0.0);
}

// Four modes, one of them not allowed at times: each allowed one measured once (highest first),
// then the fastest used; every PERIOD calls one other re-measured: the runner-up, every fourth
// time the next in turn; a mode not allowed is never returned.
TEST(ModeChoicePolicy, FourModesRunnerUpAndInTurn)
{
    ModeChoice c;
    const double times[4] = {3.0, 2.0, 1.0, 4.0};   // mode 2 the fastest, mode 1 the runner-up
    std::array<int, 4> used{};
    auto call = [&](uint32_t allowed) {
        const int m = c.next(5000, allowed);
        EXPECT_TRUE(allowed >> m & 1u) << m;
        ++used[size_t(m)];
        c.record(times[m]);
        return m;
    };
    for (int expect : {3, 2, 1, 0})
        for (int i = 0; i < int(ModeChoice::BURST); ++i) EXPECT_EQ(call(15u), expect);
    used = {};
    const int periods = 12, calls = periods * int(ModeChoice::PERIOD);
    for (int i = 0; i < calls; ++i) call(15u);
    // 9 runner-up bursts (mode 1), 3 in turn (modes 1, 3, 0)
    EXPECT_EQ(used[1], 10 * int(ModeChoice::BURST));
    EXPECT_EQ(used[3], int(ModeChoice::BURST));
    EXPECT_EQ(used[0], int(ModeChoice::BURST));
    EXPECT_EQ(used[2], calls - periods * int(ModeChoice::BURST));
    // Mode 2 not allowed: the fastest of the others (mode 1).
    for (int i = 0; i < 10; ++i) EXPECT_EQ(call(11u), 1);
    // Only one mode allowed: that one.
    for (int i = 0; i < 10; ++i) EXPECT_EQ(call(1u << 3), 3);
}

// A burst of a mode that the next call no longer allows ends there: that call gets an allowed mode.
TEST(ModeChoicePolicy, BurstOfAModeNoLongerAllowedEnds)
{
    ModeChoice c;
    EXPECT_EQ(c.next(5000, 15u), 3);   // (the burst measuring mode 3 starts)
    c.record(1.0);
    const int m = c.next(5000, 7u);
    EXPECT_NE(m, 3);
    EXPECT_TRUE(7u >> m & 1u);
}

// A frame far slower than usual (the VM interrupted it) moves the mode in use's time by at most
// OUTLIER times its weight, so one such frame does not switch to a slower mode.
TEST(ModeChoicePolicy, OneSlowFrameDoesNotSwitch)
{
    ModeChoice c;
    auto call = [&](double serialMs, double parallelMs) {
        const bool all = c.next(3000, 3u) == 1;
        c.record(all ? parallelMs : serialMs);
        return all;
    };
    for (int i = 0; i < 2 * int(ModeChoice::BURST); ++i) call(1.0, 1.3);   // one thread the faster
    EXPECT_FALSE(call(10.0, 1.3));   // one frame ten times as slow
    EXPECT_FALSE(call(1.0, 1.3));
    EXPECT_LT(c.ms(3000, 0), 1.3);
}

TEST(CpuBinner, BuffersReusedAcrossFrames)
{
    const TileGrid g = TileGrid::make(1000, 563, 16);
    Scene s = test::randomScene(77, g, 2000);
    for (auto p : {OverflowPolicy::Drop, OverflowPolicy::Unbounded}) {
        CpuBinner b;
        b.setOptions(opts(BoundsMethod::Sphere, p, CpuTilerVariant::Fast, 32));
        TileLists l;
        b.bin(s.lights, s.view, s.proj, g, l);
        b.bin(s.lights, s.view, s.proj, g, l);
        const uint32_t* indices = l.indices.data();
        const uint32_t* counts = l.count.data();
        for (int frame = 0; frame < 5; ++frame) b.bin(s.lights, s.view, s.proj, g, l);
        EXPECT_EQ(l.indices.data(), indices);
        EXPECT_EQ(l.count.data(), counts);
        EXPECT_GE(b.lastMs(), 0.0);
    }
}

// The fast variant's plain-rect Drop path (SIMD bounds, band lists, 2D difference counts, full-tile
// skipping) against the thesis loop at equal options (refineRows = false: row refinement is a
// fast-variant extra the thesis did not have), on scenes big enough to saturate tiles and to run
// every SIMD lane and tail, for several thread counts and depths.
TEST(CpuBinnerDeterminism, FastPlainRectsMatchThesisSaturated)
{
    for (uint32_t tileSize : {16u, 7u}) {
        const TileGrid g = TileGrid::make(1000, 563, tileSize);
        for (uint32_t seed = 1; seed <= 3; ++seed) {
            const Scene s = test::randomScene(seed * 7919 + tileSize, g, 4003 + int(seed));  // odd: SIMD tail
            for (auto m : {BoundsMethod::Sphere, BoundsMethod::AabbCorners, BoundsMethod::NaiveCorners}) {
                for (uint32_t depth : {1u, 16u, 255u}) {
                    const TileLists a = binScene(s, g, opts(m, OverflowPolicy::Drop, CpuTilerVariant::Thesis, depth, false));
                    if (depth < 255) {
                        EXPECT_GT(a.droppedRefs(), 0u);
                    }
                    for (int threads : {1, 2, 3})
                        for (uint32_t bandRows : {4u, 8u}) {
                            const uint32_t setting = bandRowsSetting();
                            setBandRows(bandRows);
                            const TileLists b =
                                binScene(s, g, opts(m, OverflowPolicy::Drop, CpuTilerVariant::Fast, depth, false, threads));
                            setBandRows(setting);
                            ASSERT_TRUE(test::sameLists(a, b)) << toString(m) << " depth " << depth << " threads "
                                                               << threads << " seed " << seed << " S " << tileSize
                                                               << " band rows " << bandRows;
                            ASSERT_EQ(a.droppedRefs(), b.droppedRefs());
                            ASSERT_TRUE(test::compactPacked(b)) << "depth " << depth << " threads " << threads;
                        }
                }
            }
        }
    }
}

// Deep lists on dense scenes: the fast variant's rows (refineRows) and bands (plain rects) with no
// full tile go through its L1 scratch, rows or bands with one through the light-major walk; both
// against the thesis loop, lists identical in order, for several thread counts.
TEST(CpuBinnerDeterminism, FastScratchPathsMatchThesis)
{
    const TileGrid g = TileGrid::make(1000, 563, 16);
    for (uint32_t seed = 1; seed <= 3; ++seed) {
        const Scene s = test::randomScene(seed * 613, g, 6001);
        for (bool refine : {true, false}) {
            for (uint32_t depth : {2048u, 96u}) {
                const TileLists a = binScene(s, g, opts(BoundsMethod::Sphere, OverflowPolicy::Drop, CpuTilerVariant::Thesis, depth, refine));
                for (int threads : {1, 2}) {
                    const TileLists b = binScene(
                        s, g, opts(BoundsMethod::Sphere, OverflowPolicy::Drop, CpuTilerVariant::Fast, depth, refine, threads));
                    ASSERT_TRUE(test::sameLists(a, b)) << "refine " << refine << " depth " << depth << " seed " << seed;
                }
                if (depth == 2048) {
                    EXPECT_EQ(a.droppedRefs(), 0u);
                    EXPECT_GT(a.meanCount(), 16.0);  // dense enough for the scratch
                } else {
                    EXPECT_GT(a.droppedRefs(), 0u);
                }
            }
        }
    }
}

// The vector paths (the AVX-512 row sweep, bounds and counts, or the AVX2 bounds and counts, as the
// CPU has them) and the scalar appends / walks they replace (both append kernels)
// give the same lists as the thesis loop, in order: dense scenes with deep lists (no tile full,
// the sweep over wide rows) and shallow ones (every row saturated, the sweep stopping at depth),
// plain rects and rows, one and two threads.
TEST(CpuBinnerDeterminism, RowSweepAndScalarPathsMatchThesis)
{
    const bool haveSweep = setVectorRowSweep(true);
    if (!haveSweep) std::printf("note: no AVX-512 or AVX2 on this CPU: only the scalar paths run\n");
    const bool appendKernel = appendInSteps();
    const TileGrid g = TileGrid::make(1000, 563, 16);
    for (uint32_t seed = 1; seed <= 2; ++seed) {
        const Scene s = test::randomScene(seed * 977, g, 9001);
        for (bool refine : {false, true}) {
            for (uint32_t depth : {4096u, 200u, 7u, 1u}) {
                const TileLists a = binScene(s, g, opts(BoundsMethod::Sphere, OverflowPolicy::Drop, CpuTilerVariant::Thesis, depth, refine));
                for (bool sweep : {false, true}) {
                    if (sweep && !haveSweep) continue;
                    setVectorRowSweep(sweep);
                    for (int threads : {1, 2})
                        for (int k = 0; k < 4; ++k) {   // (the two append kernels x both band heights)
                            const bool steps = k & 1;
                            const uint32_t bandRows = k & 2 ? 8 : 4, setting = bandRowsSetting();
                            setAppendInSteps(steps);
                            setBandRows(bandRows);
                            const TileLists b = binScene(
                                s, g, opts(BoundsMethod::Sphere, OverflowPolicy::Drop, CpuTilerVariant::Fast, depth, refine, threads));
                            setBandRows(setting);
                            ASSERT_TRUE(test::sameLists(a, b)) << "sweep " << sweep << " refine " << refine << " depth " << depth
                                                               << " threads " << threads << " seed " << seed << " steps " << steps
                                                               << " band rows " << bandRows;
                            ASSERT_EQ(a.droppedRefs(), b.droppedRefs());
                            ASSERT_TRUE(test::compactPacked(b)) << "depth " << depth << " threads " << threads;
                        }
                }
                setVectorRowSweep(true);
                setAppendInSteps(appendKernel);
            }
        }
    }
}

// Plain rects without drops equal the Unbounded candidate counts: dropped = candidates - kept,
// tile by tile, also when whole rows saturate (depth 1 on a dense scene).
TEST(CpuBinnerPolicies, FastPlainRectsDroppedIsExact)
{
    const TileGrid g = TileGrid::make(1000, 563, 16);
    const Scene s = test::randomScene(4242, g, 5000);
    const TileLists all = binScene(s, g, opts(BoundsMethod::Sphere, OverflowPolicy::Unbounded, CpuTilerVariant::Fast, 1, false));
    for (uint32_t depth : {1u, 3u, 64u}) {
        const TileLists l = binScene(s, g, opts(BoundsMethod::Sphere, OverflowPolicy::Drop, CpuTilerVariant::Fast, depth, false));
        for (uint32_t t = 0; t < g.tileCount(); ++t) {
            ASSERT_EQ(l.count[t], std::min(all.count[t], depth)) << "tile " << t;
            ASSERT_EQ(l.dropped[t], all.count[t] - l.count[t]) << "tile " << t;
            const auto a = all.list(t), k = l.list(t);
            ASSERT_TRUE(std::equal(k.begin(), k.end(), a.begin())) << "tile " << t;
        }
    }
}
