// tiled-gpu and tiled-gpu-atomic (TiledGpuRenderer) against the CPU binner and forward:
//   - tiled-gpu lists equal the CPU's (refineRows off, same bounds method) as sets, with
//     the same dropped counts, over random light sets, cameras, tile sizes and depths;
//     the few entries allowed to differ must belong to lights whose pixel rect edge lies
//     within a hair of a tile edge (float maths on two processors)
//   - tiled-gpu lists are identical run to run (ascending ids, no atomics)
//   - tiled-gpu-atomic lists equal the CPU's as sets when nothing drops, and keep
//     min(total, D) per tile with the same dropped counts when lights drop
//   - images equal forward within 1/255 when nothing drops
//   - overflow=importance: tiled-gpu matches the CPU's selection; tiled-gpu-atomic falls
//     back to drop (its lists say Drop); stats arrive delayed
// Small sizes (160 x 96) and the test room keep llvmpipe fast.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "CpuBinner.h"
#include "GlTestEnv.h"
#include "ScreenBounds.h"
#include "TileGrid.h"
#include "TiledGpuRenderer.h"

using namespace tl;

namespace {

struct ListDiff {
    uint64_t refs = 0;        // CPU entries (kept + dropped)
    uint64_t differing = 0;   // entries in one kept set and not the other, plus dropped mismatch
    uint64_t notNearEdge = 0; // differing entries whose light is not near a tile edge
    std::string first;        // description of the first difference
};

// Compares as sets per tile. `keptAsSets`: the kept lists must match (ordered tiler, or
// nothing dropped); otherwise only counts and dropped counts are compared.
ListDiff compareLists(const binning::TileLists& gpu, const binning::TileLists& cpu, Lab& lab, const Settings& s,
                      bool keptAsSets = true) {
    ListDiff d;
    EXPECT_EQ(gpu.grid, cpu.grid);
    EXPECT_EQ(gpu.count.size(), cpu.count.size());
    if (gpu.count.size() != cpu.count.size()) return d;
    for (uint32_t t = 0; t < cpu.count.size(); ++t) {
        d.refs += cpu.count[t] + cpu.dropped[t];
        auto note = [&](const std::string& what) {
            if (d.first.empty()) d.first = "tile " + std::to_string(t) + ": " + what;
        };
        if (keptAsSets) {
            auto gl = gpu.list(t), cl = cpu.list(t);
            std::set<uint32_t> g(gl.begin(), gl.end()), c(cl.begin(), cl.end());
            EXPECT_EQ(g.size(), gl.size()) << "duplicate ids in GPU tile " << t;
            for (uint32_t id : g) {
                if (c.count(id)) continue;
                ++d.differing;
                if (!test::nearTileEdge(lab, s, id)) ++d.notNearEdge;
                note("GPU has extra light " + std::to_string(id));
            }
            for (uint32_t id : c) {
                if (g.count(id)) continue;
                ++d.differing;
                if (!test::nearTileEdge(lab, s, id)) ++d.notNearEdge;
                note("GPU misses light " + std::to_string(id));
            }
        } else if (gpu.count[t] != cpu.count[t]) {
            d.differing += uint64_t(std::abs(int64_t(gpu.count[t]) - int64_t(cpu.count[t])));
            note("count " + std::to_string(gpu.count[t]) + " vs " + std::to_string(cpu.count[t]));
        }
        if (gpu.dropped[t] != cpu.dropped[t]) {
            d.differing += uint64_t(std::abs(int64_t(gpu.dropped[t]) - int64_t(cpu.dropped[t])));
            note("dropped " + std::to_string(gpu.dropped[t]) + " vs " + std::to_string(cpu.dropped[t]));
        }
    }
    return d;
}

void expectAgree(const ListDiff& d, const std::string& what) {
    EXPECT_LE(double(d.differing), 0.001 * double(d.refs)) << what << ": " << d.differing << " of " << d.refs
                                                           << " entries differ; first: " << d.first;
    EXPECT_EQ(d.notNearEdge, 0u) << what << ": differences for lights not near a tile edge; first: " << d.first;
}

std::string describe(const Settings& s, int cam, uint32_t seed) {
    return "bounds=" + s.bounds + " overflow=" + s.overflow + " S=" + std::to_string(s.tileSize) +
           " D=" + std::to_string(s.tileDepth) + " lights=" + std::to_string(s.lights) + " seed=" + std::to_string(seed) +
           " camera#" + std::to_string(cam);
}

}  // namespace

// The ordered tiler against the CPU binner: sets and dropped counts, many configurations.
TEST(TiledGpu, ListsMatchCpuAsSets) {
    const int errorsBefore = gl::debugErrorCount();   // process-wide: other tests provoke errors
    Settings s = test::tilerSettings("tiled-gpu");
    test::TestLab room(s, true);
    const int sizes[] = {8, 16, 13};
    const char* bounds[] = {"sphere", "aabb-corners", "naive-corners"};
    int cases = 0;
    uint64_t anyDropped = 0;
    for (uint32_t seed = 1; seed <= 3; ++seed) {
        const uint32_t count = 60 + 90 * seed;   // 150, 240, 330: more than one shared-memory batch
        auto lights = test::roomLights(count, seed, 1.0f, 4.0f, seed == 2 ? LightDistribution::Clusters : LightDistribution::Uniform);
        auto cams = test::roomCameras(seed, 2);
        for (size_t ci = 0; ci < cams.size(); ++ci) {
            for (int bi = 0; bi < 3; ++bi) {
                s.bounds = bounds[bi];
                s.tileSize = sizes[(seed + ci + bi) % 3];
                // Depths: unlimited, tight (drops), and unbounded lists.
                const int variant = int(seed + ci * 2 + bi) % 3;
                s.overflow = variant == 2 ? "unbounded" : "drop";
                s.tileDepth = variant == 1 ? 5 + int(seed) * 3 : 4096;
                s.lights = int(count);
                room.set(s, lights, &cams[ci]);
                binning::TileLists gpu = room.renderLists();
                binning::TileLists cpu = test::cpuLists(room.lab, s);
                ASSERT_GT(cpu.totalRefs(), 0u) << describe(s, int(ci), seed);
                EXPECT_EQ(gpu.visibleLights, cpu.visibleLights) << describe(s, int(ci), seed);
                EXPECT_EQ(gpu.policy, cpu.policy);
                expectAgree(compareLists(gpu, cpu, room.lab, s), describe(s, int(ci), seed));
                // Ascending ids within each tile.
                for (uint32_t t = 0; t < gpu.count.size(); ++t) {
                    auto l = gpu.list(t);
                    EXPECT_TRUE(std::is_sorted(l.begin(), l.end())) << "tile " << t << " " << describe(s, int(ci), seed);
                }
                anyDropped += cpu.droppedRefs();
                ++cases;
            }
        }
    }
    EXPECT_GT(anyDropped, 0u) << "the tight depths should drop somewhere";
    EXPECT_EQ(cases, 27);
    EXPECT_EQ(gl::debugErrorCount(), errorsBefore) << "GL errors reported by KHR_debug";
}

TEST(TiledGpu, ListsIdenticalRunToRun) {
    Settings s = test::tilerSettings("tiled-gpu");
    s.tileSize = 13;
    s.tileDepth = 6;
    s.lights = 300;
    auto lights = test::roomLights(300, 11, 1.0f, 4.0f, LightDistribution::Clusters);
    for (const char* overflow : {"drop", "unbounded"}) {
        s.overflow = overflow;
        test::TestLab a(s, true), b(s, true);
        a.set(s, lights, nullptr);
        b.set(s, lights, nullptr);
        binning::TileLists l1 = a.renderLists(), l2 = a.renderLists(), l3 = b.renderLists();
        ASSERT_GT(l1.totalRefs(), 0u);
        if (s.overflow == "drop") {
            EXPECT_GT(l1.droppedRefs(), 0u);
        }
        for (const binning::TileLists* o : {&l2, &l3}) {
            EXPECT_EQ(l1.offset, o->offset) << overflow;
            EXPECT_EQ(l1.count, o->count) << overflow;
            EXPECT_EQ(l1.dropped, o->dropped) << overflow;
            EXPECT_EQ(l1.indices, o->indices) << overflow;
        }
    }
}

TEST(TiledGpuAtomic, ListsMatchCpuAsSetsWhenNothingDrops) {
    Settings s = test::tilerSettings("tiled-gpu-atomic");
    test::TestLab room(s, true);
    const int sizes[] = {8, 16, 13};
    int i = 0;
    for (uint32_t seed = 4; seed <= 5; ++seed) {
        auto lights = test::roomLights(200, seed, 1.0f, 4.0f);
        auto cams = test::roomCameras(seed, 1);
        for (size_t ci = 0; ci < cams.size(); ++ci) {
            for (const char* overflow : {"drop", "unbounded"}) {
                s.overflow = overflow;
                s.tileSize = sizes[i++ % 3];
                s.bounds = i % 2 ? "sphere" : "aabb-corners";
                s.tileDepth = 4096;
                s.lights = 200;
                room.set(s, lights, &cams[ci]);
                binning::TileLists gpu = room.renderLists();
                binning::TileLists cpu = test::cpuLists(room.lab, s);
                ASSERT_EQ(cpu.droppedRefs(), 0u);
                EXPECT_EQ(gpu.droppedRefs(), 0u);
                EXPECT_EQ(gpu.visibleLights, cpu.visibleLights);
                expectAgree(compareLists(gpu, cpu, room.lab, s), describe(s, int(ci), seed));
            }
        }
    }
}

// With drops the kept subset depends on thread timing; the counts must not.
TEST(TiledGpuAtomic, DropCountsMatchCpu) {
    Settings s = test::tilerSettings("tiled-gpu-atomic");
    s.tileSize = 16;
    s.tileDepth = 4;
    s.lights = 300;
    test::TestLab room(s, true);
    room.set(s, test::roomLights(300, 9, 1.5f, 4.0f, LightDistribution::Clusters), nullptr);
    binning::TileLists gpu = room.renderLists();
    binning::TileLists cpu = test::cpuLists(room.lab, s);
    ASSERT_GT(cpu.droppedRefs(), 0u);
    expectAgree(compareLists(gpu, cpu, room.lab, s, false), "atomic drop counts");
    for (uint32_t t = 0; t < gpu.count.size(); ++t) {
        EXPECT_LE(gpu.count[t], s.tileDepth);
        auto l = gpu.list(t);
        for (uint32_t id : l) EXPECT_LT(id, 300u);
    }
}

// Image equals forward within 1/255 when nothing drops: both GPU tilers, drop and unbounded,
// MSAA 1 and 4 (with the blended banner).
TEST(TiledGpu, ImageMatchesForwardWhenNothingDrops) {
    auto lights = test::roomLights(120, 7, 1.5f, 3.5f);
    auto renderImage = [&](Settings s) {
        test::TestLab room(s, lights);
        auto img = room.renderImage();
        if (const binning::TileLists* l = room.lab.renderer().tileLists()) {
            EXPECT_EQ(l->droppedRefs(), 0u) << s.renderer;
            EXPECT_GT(l->totalRefs(), 0u) << s.renderer;
        }
        return img;
    };
    for (int msaa : {1, 4}) {
        Settings s = test::tilerSettings("forward");
        s.msaa = msaa;
        s.lights = 120;
        auto ref = renderImage(s);
        for (const char* r : {"tiled-gpu", "tiled-gpu-atomic"}) {
            for (const char* overflow : {"drop", "unbounded"}) {
                if (msaa > 1 && std::string(overflow) == "unbounded") continue;
                s.renderer = r;
                s.overflow = overflow;
                s.tileSize = msaa > 1 ? 16 : 13;
                auto img = renderImage(s);
                auto d = test::diffImages(ref, img, 1);
                EXPECT_EQ(d.differing, 0) << r << " " << overflow << " msaa " << msaa << " max diff " << d.maxDiff;
            }
        }
    }
}

// Importance on the ordered tiler: the CPU's selection (refineRows off), as sets.
TEST(TiledGpu, ImportanceMatchesCpu) {
    Settings s = test::tilerSettings("tiled-gpu");
    s.overflow = "importance";
    s.transparency = false;   // (the opaque lists are compared; ranked by depth without the range programs too)
    s.lights = 300;
    test::TestLab room(s, true);
    const int sizes[] = {8, 16, 13};
    const char* bounds[] = {"sphere", "aabb-corners", "naive-corners"};
    auto lights = test::roomLights(300, 3, 1.5f, 4.0f, LightDistribution::Clusters);
    auto cams = test::roomCameras(21, 1);
    for (size_t ci = 0; ci < cams.size(); ++ci) {
        for (int bi = 0; bi < 3; ++bi) {
            s.bounds = bounds[bi];
            s.tileSize = sizes[(ci + bi) % 3];
            s.tileDepth = 3 + int(bi) * 4;
            room.set(s, lights, &cams[ci]);
            binning::TileLists gpu = room.renderLists();
            // (depth bounds off: the GPU ranks by this frame's tile depth ranges; the CPU by the same)
            const auto* r = dynamic_cast<const TiledGpuRenderer*>(&room.lab.renderer());
            ASSERT_NE(r, nullptr);
            const std::vector<glm::vec2> z = r->importanceTileDepth();
            ASSERT_EQ(z.size(), size_t(gpu.grid.tileCount()));
            binning::TileLists cpu = test::cpuLists(room.lab, s, z);
            EXPECT_EQ(gpu.policy, binning::OverflowPolicy::Importance);
            ASSERT_GT(cpu.droppedRefs(), 0u) << describe(s, int(ci), 3);
            ListDiff d = compareLists(gpu, cpu, room.lab, s);
            // Selection compares importances computed on two processors: near-ties may flip,
            // so only the 0.1% budget applies here (not the tile-edge rule).
            EXPECT_LE(double(d.differing), 0.001 * double(d.refs)) << describe(s, int(ci), 3) << ": " << d.differing
                                                                   << " of " << d.refs << "; first: " << d.first;
            for (uint32_t t = 0; t < gpu.count.size(); ++t) {
                auto l = gpu.list(t);
                EXPECT_TRUE(std::is_sorted(l.begin(), l.end()));
            }
        }
    }
}

TEST(TiledGpuAtomic, ImportanceFallsBackToDrop) {
    Settings s = test::tilerSettings("tiled-gpu-atomic");
    s.overflow = "importance";
    s.tileDepth = 3;
    s.lights = 200;
    test::TestLab room(s, true);
    room.set(s, test::roomLights(200, 3, 1.5f, 4.0f, LightDistribution::Clusters), nullptr);
    binning::TileLists gpu = room.renderLists();
    EXPECT_EQ(gpu.policy, binning::OverflowPolicy::Drop) << "the fallback must show in the lists";
    Settings d = s;
    d.overflow = "drop";
    binning::TileLists cpu = test::cpuLists(room.lab, d);
    ASSERT_GT(cpu.droppedRefs(), 0u);
    expectAgree(compareLists(gpu, cpu, room.lab, d, false), "importance -> drop (counts)");
}

// Stats come from a delayed readback: NaN at first, then the lists' numbers (static scene).
TEST(TiledGpu, StatsArriveDelayed) {
    Settings s = test::tilerSettings("tiled-gpu");
    s.tileDepth = 4;
    s.lights = 200;
    test::TestLab room(s, true);
    room.set(s, test::roomLights(200, 5, 1.5f, 4.0f, LightDistribution::Clusters), nullptr);
    int got = -1;
    for (int f = 0; f < 12 && got < 0; ++f) {
        room.lab.frame(0);
        if (!std::isnan(room.lab.history().back().stats.visibleLights)) got = f;
    }
    ASSERT_GE(got, 0) << "no stats readback arrived in 12 frames";
    EXPECT_GT(got, 0) << "stats of frame 0 cannot be known in frame 0 without a stall";
    const FrameStats& st = room.lab.history().back().stats;
    const binning::TileLists* l = room.lab.renderer().tileLists();
    ASSERT_NE(l, nullptr);
    EXPECT_EQ(st.visibleLights, double(l->visibleLights));
    EXPECT_EQ(st.maxTileLights, double(l->maxCount()));
    EXPECT_DOUBLE_EQ(st.meanTileLights, l->meanCount());
    EXPECT_EQ(st.saturatedTiles, double(l->saturatedTiles()));
    EXPECT_EQ(st.droppedRefs, double(l->droppedRefs()));
}

// Overflow safety: 100k lights crowding the view at depth 8 (every tile hit by thousands). Both
// GPU tilers, every policy they offer, one and two levels, with and without depth bounds: no
// tile holds more than 8, the kept + dropped counts equal the CPU's, and a guard region after each
// index list (opaque, transparent, coarse) is untouched.
TEST(TiledGpu, OverflowWritesNothingPastTheLists) {
    auto lights = test::roomLights(100000, 41, 0.8f, 2.5f, LightDistribution::Clusters);
    struct Case { const char* renderer; const char* overflow; const char* depthBounds; uint32_t twoLevelAbove; };
    const Case cases[] = {{"tiled-gpu", "drop", "off", 4096},        {"tiled-gpu", "drop", "off", 0xffffffffu},
                          {"tiled-gpu", "importance", "off", 4096},  {"tiled-gpu", "unbounded", "off", 4096},
                          {"tiled-gpu", "drop", "bitmask", 4096},    {"tiled-gpu-atomic", "drop", "off", 4096},
                          {"tiled-gpu-atomic", "unbounded", "minmax", 4096}};
    for (const Case& c : cases) {
        Settings s = test::tilerSettings(c.renderer);
        s.lights = int(lights.size());
        s.tileDepth = 8;
        s.overflow = c.overflow;
        s.depthBounds = c.depthBounds;
        test::TestLab room(s, true);
        room.set(s, lights, nullptr);
        auto* r = dynamic_cast<TiledGpuRenderer*>(&room.lab.renderer());
        ASSERT_NE(r, nullptr);
        r->setGuardWords(4096);
        r->setTwoLevelThreshold(c.twoLevelAbove);
        const std::string what = std::string(c.renderer) + " " + c.overflow + " depth bounds " + c.depthBounds +
                                 (c.twoLevelAbove == 4096 ? " two levels" : " one level");
        binning::TileLists gpu = room.renderLists();
        EXPECT_TRUE(r->guardIntact()) << what << ": a list was written past its end";
        uint64_t dropped = 0;
        for (uint32_t t = 0; t < gpu.count.size(); ++t) {
            if (std::string(c.overflow) != "unbounded") {
                EXPECT_LE(gpu.count[t], 8u) << what << " tile " << t;
            }
            for (uint32_t id : gpu.list(t)) ASSERT_LT(id, lights.size()) << what;
            dropped += gpu.dropped[t];
        }
        if (std::string(c.overflow) != "unbounded") {
            EXPECT_GT(dropped, 100000u) << what << ": should saturate";
        }
        if (std::string(c.depthBounds) == "off") {
            // Kept + dropped per tile = the CPU binner's (no depth bounds: the same candidates).
            binning::TileLists cpu = test::cpuLists(room.lab, s);
            expectAgree(compareLists(gpu, cpu, room.lab, s, false), what);
        }
    }
}

// Importance with depth bounds off: this frame's tile depth ranges rank the lights (culling stays
// off), so at tile depth 4 in the atrium full tiles keep the lights that reach their surfaces: the
// image is much closer to forward than drop's. With the transparent banners drawn, the opaque
// lists rank by the opaque tile depth and the banners get lists of their own, ranked by their
// fragments' range (before session 18 that case was not ranked: 47.8 against drop's 39.4).
TEST(TiledGpu, ImportanceRanksByTileDepthWithDepthBoundsOff) {
    for (bool transparency : {false, true}) {
        Settings s = test::tilerSettings("forward");
        s.width = 320, s.height = 180, s.lights = 512, s.tileDepth = 4;
        s.transparency = transparency;
        const std::vector<uint8_t> ref = test::TestLab(s).renderImage();
        s.renderer = "tiled-gpu";
        s.overflow = "drop";
        const std::vector<uint8_t> drop = test::TestLab(s).renderImage();
        s.overflow = "importance";
        const std::vector<uint8_t> imp = test::TestLab(s).renderImage();
        auto err = [&](const std::vector<uint8_t>& img) { return test::meanAbsDiff(img, ref); };
        EXPECT_LT(err(imp), 0.85 * err(drop)) << "transparency " << transparency << ": importance " << err(imp) << ", drop "
                                              << err(drop);
    }
}
