// Depth bounds (--depth-bounds minmax|bitmask) and the two-level scheme of the GPU tilers:
//   - with depth bounds, every GPU list is a subset of the CPU's (depth bounds off), for
//     both tilers, MSAA 1 and 4, drop and unbounded; bitmask removes at least what minmax
//     removes; both remove something in the room (printed); tile ranges are sane and reach
//     the tile dump as "depth_bounds"
//   - the image equals forward within 1/255 when nothing drops (opaque and the blended
//     banner, whose lists are culled by the transparent fragments' depth range), MSAA 1 and 4
//   - the transparent lists by that range are subsets of the max-bound-only lists, with fewer
//     entries, and empty where no transparent fragment is, both tilers, MSAA 1 and 4
//   - tiled-cpu's lists refined on the GPU: per tile the CPU list ∩ tiled-gpu's depth-bounded
//     list, CPU dropped counts kept, image = forward, MSAA 1 and 4, both upload layouts
//   - two levels (threshold forced low) give lists identical to one level: 20k lights,
//     160 x 96, drop / unbounded / importance, with and without depth bounds
//   - the exact per-tile counts from the light rects (depth bounds off) give the lists, dropped
//     and visible counts of the tested counts, one and two levels
// Small sizes (160 x 96) and the test room keep llvmpipe fast.
#include <epoxy/gl.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>

#include <nlohmann/json.hpp>

#include "CpuBinner.h"
#include "GlTestEnv.h"
#include "ScreenBounds.h"
#include "TileGrid.h"
#include "TiledGpuRenderer.h"

using namespace tl;

namespace {

TiledGpuRenderer* gpuOf(Lab& lab) { return dynamic_cast<TiledGpuRenderer*>(&lab.renderer()); }

// Every tile's list in `sub` is a subset of its list in `super` (`superName` in the messages).
// Adds the entries to subRefs / superRefs; counts tiles `sub` emptied and tiles it reaches.
// A GPU tiler's settings for the transparent-list tests: depth bounds minmax, unbounded lists.
Settings transparentListSettings(const char* renderer, int msaa, int lights) {
    Settings s = test::tilerSettings(renderer);
    s.msaa = msaa;
    s.lights = lights;
    s.depthBounds = "minmax";
    s.overflow = "unbounded";
    return s;
}

struct SubsetCounts { uint64_t subRefs = 0, superRefs = 0, emptied = 0, reached = 0; };
void expectSubsetLists(const binning::TileLists& sub, const binning::TileLists& super, const char* superName,
                       const std::string& what, SubsetCounts& n) {
    ASSERT_EQ(sub.count.size(), super.count.size()) << what;
    for (uint32_t t = 0; t < sub.count.size(); ++t) {
        auto a = sub.list(t), b = super.list(t);
        std::set<uint32_t> bs(b.begin(), b.end());
        for (uint32_t id : a) EXPECT_TRUE(bs.count(id)) << what << " tile " << t << ": light " << id << " not in the " << superName << " list";
        n.subRefs += a.size();
        n.superRefs += b.size();
        if (a.empty() && !b.empty()) ++n.emptied;
        if (!a.empty()) ++n.reached;
    }
}

// Entries of `gpu` missing from `cpu` (per tile), ignoring lights near a tile edge; `removed`:
// CPU entries the GPU does not have.
struct SubsetCheck {
    uint64_t extra = 0, removed = 0, cpuRefs = 0;
    std::string first;
};
SubsetCheck checkSubset(const binning::TileLists& gpu, const binning::TileLists& cpu, Lab& lab, const Settings& s) {
    SubsetCheck c;
    EXPECT_EQ(gpu.count.size(), cpu.count.size());
    if (gpu.count.size() != cpu.count.size()) return c;
    for (uint32_t t = 0; t < cpu.count.size(); ++t) {
        auto gl = gpu.list(t), cl = cpu.list(t);
        std::set<uint32_t> cs(cl.begin(), cl.end()), gs(gl.begin(), gl.end());
        EXPECT_TRUE(std::is_sorted(gl.begin(), gl.end()) || s.renderer != "tiled-gpu") << "tile " << t;
        c.cpuRefs += cl.size();
        for (uint32_t id : gs)
            if (!cs.count(id) && !test::nearTileEdge(lab, s, id)) {
                ++c.extra;
                if (c.first.empty()) c.first = "tile " + std::to_string(t) + ": extra light " + std::to_string(id);
            }
        for (uint32_t id : cs) c.removed += gs.count(id) ? 0 : 1;
    }
    return c;
}

}  // namespace

TEST(DepthBounds, ListsAreSubsetsOfCpuAndRemoveSome) {
    const int errorsBefore = gl::debugErrorCount();
    auto lights = test::roomLights(250, 17, 0.8f, 3.0f);
    auto cams = test::roomCameras(17, 1);
    for (const char* renderer : {"tiled-gpu", "tiled-gpu-atomic"}) {
        Settings s = test::tilerSettings(renderer);
        s.lights = 250;
        test::TestLab room(s, true);
        for (int msaa : {1, 4}) {
            for (size_t ci = 0; ci < cams.size(); ++ci) {
                s.msaa = msaa;
                s.overflow = ci == 0 ? "drop" : "unbounded";
                s.tileSize = ci == 0 ? 16 : 13;
                s.depthBounds = "off";
                room.set(s, lights, &cams[ci]);
                binning::TileLists cpu = test::cpuLists(room.lab, s);
                ASSERT_EQ(cpu.droppedRefs(), 0u);
                uint64_t removedMinmax = 0;
                for (const char* mode : {"minmax", "bitmask"}) {
                    s.depthBounds = mode;
                    room.set(s, lights, &cams[ci]);
                    binning::TileLists gpu = room.renderLists();
                    const std::string what = std::string(renderer) + " " + mode + " msaa " + std::to_string(msaa) +
                                             " camera#" + std::to_string(ci) + " " + s.overflow;
                    EXPECT_EQ(gpu.droppedRefs(), 0u) << what;
                    EXPECT_EQ(gpu.visibleLights, cpu.visibleLights) << what;
                    SubsetCheck c = checkSubset(gpu, cpu, room.lab, s);
                    EXPECT_EQ(c.extra, 0u) << what << ": " << c.first;
                    std::printf("[ depth    ] %-16s %-7s msaa %d camera#%zu: removes %llu of %llu entries (%.1f%%)\n", renderer,
                                mode, msaa, ci, (unsigned long long)c.removed, (unsigned long long)c.cpuRefs,
                                c.cpuRefs ? 100.0 * double(c.removed) / double(c.cpuRefs) : 0.0);
                    EXPECT_GT(c.removed, 0u) << what << ": depth bounds should remove entries in the room";
                    if (std::string(mode) == "minmax") removedMinmax = c.removed;
                    else EXPECT_GE(c.removed, removedMinmax) << what << ": bitmask keeps a subset of minmax";
                    // The ranges: one per tile, inside [near, far] where there is geometry.
                    auto bounds = room.lab.renderer().tileDepthBounds();
                    ASSERT_EQ(bounds.size(), size_t(cpu.grid.tileCount())) << what;
                    int withGeometry = 0;
                    for (const glm::vec2& b : bounds) {
                        if (b.x > b.y) continue;
                        ++withGeometry;
                        EXPECT_GE(b.x, 0.099f) << what;
                        EXPECT_LE(b.y, 100.01f) << what;
                    }
                    EXPECT_GT(withGeometry, int(bounds.size()) / 2) << what;
                }
            }
        }
    }
    EXPECT_EQ(gl::debugErrorCount(), errorsBefore) << "GL errors reported by KHR_debug";
}

// Tiles looking past the room's walls have no geometry: an empty range, and no lights.
TEST(DepthBounds, EmptyTilesAndDump) {
    Settings s = test::tilerSettings("tiled-gpu");
    s.lights = 200;
    s.depthBounds = "minmax";
    test::TestLab room(s, true);
    Camera outside;
    outside.setBookmark(test::makeTestRoom()->bookmarks[0]);
    outside.position = {0.0f, 14.0f, 26.0f};   // outside the room, looking at it: sky around
    outside.pitchDeg = -20.0f;
    room.set(s, test::roomLights(200, 5, 1.0f, 3.0f), &outside);
    binning::TileLists gpu = room.renderLists();
    auto bounds = room.lab.renderer().tileDepthBounds();
    ASSERT_EQ(bounds.size(), size_t(gpu.grid.tileCount()));
    int empty = 0;
    for (uint32_t t = 0; t < bounds.size(); ++t) {
        if (bounds[t].x <= bounds[t].y) continue;
        ++empty;
        EXPECT_EQ(gpu.count[t], 0u) << "tile " << t << " has no geometry";
    }
    EXPECT_GT(empty, 0) << "the camera should see past the room somewhere";
    const std::string path = (std::filesystem::temp_directory_path() / "tilelab_depth_bounds_dump.json").string();
    ASSERT_EQ(room.lab.writeTileDump(path), "");
    std::ifstream in(path);
    nlohmann::json j = nlohmann::json::parse(in);
    ASSERT_TRUE(j.contains("depth_bounds"));
    ASSERT_EQ(j["depth_bounds"].size(), bounds.size());
    for (size_t t = 0; t < bounds.size(); ++t) {
        const auto& e = j["depth_bounds"][t];
        if (bounds[t].x > bounds[t].y) {
            EXPECT_TRUE(e.is_null());
        } else {
            ASSERT_EQ(e.size(), 2u);
            EXPECT_FLOAT_EQ(e[0].get<float>(), bounds[t].x);
            EXPECT_FLOAT_EQ(e[1].get<float>(), bounds[t].y);
        }
    }
    std::filesystem::remove(path);
    // Without depth bounds the key is absent.
    s.depthBounds = "off";
    room.set(s, test::roomLights(200, 5, 1.0f, 3.0f), &outside);
    room.renderLists();
    ASSERT_EQ(room.lab.writeTileDump(path), "");
    std::ifstream in2(path);
    EXPECT_FALSE(nlohmann::json::parse(in2).contains("depth_bounds"));
    std::filesystem::remove(path);
}

// The image equals forward within 1/255 with depth bounds (nothing drops), including the
// blended banner (lists by the transparent fragments' depth range), MSAA 1 and 4.
TEST(DepthBounds, ImageMatchesForward) {
    auto lights = test::roomLights(150, 7, 1.0f, 3.5f);
    auto cams = test::roomCameras(7, 1);
    for (int msaa : {1, 4}) {
        for (size_t ci = 0; ci < cams.size(); ++ci) {
            Settings s = test::tilerSettings("forward");
            s.msaa = msaa;
            s.lights = 150;
            test::TestLab ref(s, true);
            ref.set(s, lights, &cams[ci]);
            const auto refImg = ref.renderImage();
            for (const char* r : {"tiled-gpu", "tiled-gpu-atomic"}) {
                for (const char* mode : {"minmax", "bitmask"}) {
                    s.renderer = r;
                    s.depthBounds = mode;
                    s.tileSize = msaa > 1 ? 16 : 13;
                    test::TestLab room(s, true);
                    room.set(s, lights, &cams[ci]);
                    binning::TileLists l = room.renderLists();
                    EXPECT_EQ(l.droppedRefs(), 0u);
                    ASSERT_NE(gpuOf(room.lab), nullptr);
                    EXPECT_TRUE(gpuOf(room.lab)->usedTransparentRange()) << r << " " << mode << " msaa " << msaa;
                    auto d = test::diffImages(refImg, room.lab.targets().readLdr(), 1);
                    EXPECT_EQ(d.differing, 0) << r << " " << mode << " msaa " << msaa << " camera#" << ci << " max diff "
                                              << d.maxDiff;
                }
            }
        }
    }
}

// tiled-cpu with depth bounds: each CPU list (binned with refineRows) shortened on the GPU by the
// same depth test tiled-gpu applies, so per tile refined = CPU list ∩ tiled-gpu's depth-bounded
// list (up to lights near a tile edge, where the two rect maths may differ), in ascending id,
// with the CPU's dropped counts; something is removed; tileDepthBounds() is there; the image
// equals forward (opaque from the refined lists, the banner from the CPU lists), MSAA 1 and 4,
// both upload layouts (texture3d: the refinement reads the compact upload).
TEST(DepthBounds, TiledCpuRefinesItsListsOnTheGpu) {
    const int errorsBefore = gl::debugErrorCount();
    auto lights = test::roomLights(200, 23, 0.8f, 3.0f);
    auto cams = test::roomCameras(23, 1);
    for (int msaa : {1, 4}) {
        for (size_t ci = 0; ci < cams.size(); ++ci) {
            Settings s = test::tilerSettings("forward");
            s.msaa = msaa;
            s.lights = 200;
            s.tileSize = ci == 0 ? 16 : 13;
            test::TestLab ref(s, true);
            ref.set(s, lights, &cams[ci]);
            const auto refImg = ref.renderImage();
            s.renderer = "tiled-cpu";
            s.depthBounds = "off";
            test::TestLab cpu(s, true);
            cpu.set(s, lights, &cams[ci]);
            const binning::TileLists plain = cpu.renderLists();
            ASSERT_EQ(plain.droppedRefs(), 0u);
            for (const char* mode : {"minmax", "bitmask"}) {
                s.depthBounds = mode;
                s.renderer = "tiled-gpu";
                test::TestLab gpu(s, true);
                gpu.set(s, lights, &cams[ci]);
                const binning::TileLists g = gpu.renderLists();
                for (const char* layout : {"compact", "texture3d"}) {
                    s.renderer = "tiled-cpu";
                    s.cpuLayout = layout;
                    cpu.set(s, lights, &cams[ci]);
                    const binning::TileLists r = cpu.renderLists();
                    const std::string what = std::string(mode) + " " + layout + " msaa " + std::to_string(msaa) + " camera#" + std::to_string(ci);
                    ASSERT_EQ(r.count.size(), plain.count.size()) << what;
                    uint64_t kept = 0, removed = 0, mismatches = 0;
                    std::string first;
                    for (uint32_t t = 0; t < plain.count.size(); ++t) {
                        auto rl = r.list(t), pl = plain.list(t), gl = g.list(t);
                        EXPECT_TRUE(std::is_sorted(rl.begin(), rl.end())) << what << " tile " << t;
                        EXPECT_EQ(r.dropped[t], plain.dropped[t]) << what << " tile " << t;
                        std::set<uint32_t> rs(rl.begin(), rl.end()), gs(gl.begin(), gl.end());
                        for (uint32_t id : rl)
                            if (std::find(pl.begin(), pl.end(), id) == pl.end()) {
                                ++mismatches;
                                if (first.empty()) first = "tile " + std::to_string(t) + ": light " + std::to_string(id) + " not in the CPU list";
                            }
                        for (uint32_t id : pl) {
                            const bool inR = rs.count(id) != 0, inG = gs.count(id) != 0;
                            if (inR != inG && !test::nearTileEdge(cpu.lab, s, id)) {
                                ++mismatches;
                                if (first.empty())
                                    first = "tile " + std::to_string(t) + ": light " + std::to_string(id) + (inR ? " kept, tiled-gpu culls it" : " culled, tiled-gpu keeps it");
                            }
                            (inR ? kept : removed) += 1;
                        }
                    }
                    EXPECT_EQ(mismatches, 0u) << what << ": " << first;
                    EXPECT_GT(removed, 0u) << what << ": depth bounds should remove entries in the room";
                    std::printf("[ depth    ] tiled-cpu %-7s %-9s msaa %d camera#%zu: keeps %llu of %llu entries\n", mode, layout, msaa, ci,
                                (unsigned long long)kept, (unsigned long long)(kept + removed));
                    EXPECT_EQ(cpu.lab.renderer().tileDepthBounds().size(), size_t(plain.grid.tileCount())) << what;
                    auto d = test::diffImages(refImg, cpu.lab.targets().readLdr(), 1);
                    EXPECT_EQ(d.differing, 0) << what << " max diff " << d.maxDiff;
                }
            }
        }
    }
    EXPECT_EQ(gl::debugErrorCount(), errorsBefore) << "GL errors reported by KHR_debug";
}

// The transparent lists by the transparent fragments' depth range against the max-bound-only
// lists ([near, opaque zmax]): per tile a subset, fewer entries in all, and empty in the tiles
// no transparent fragment reaches (most of the room's tiles: the banner covers few).
TEST(DepthBounds, TransparentListsByTheirOwnRange) {
    auto lights = test::roomLights(150, 7, 1.0f, 3.5f);
    auto cams = test::roomCameras(7, 1);
    for (int msaa : {1, 4}) {
        for (const char* r : {"tiled-gpu", "tiled-gpu-atomic"}) {
            SubsetCounts n;
            for (size_t ci = 0; ci < cams.size(); ++ci) {
                const Settings s = transparentListSettings(r, msaa, 150);
                test::TestLab room(s, true);
                room.set(s, lights, &cams[ci]);
                TiledGpuRenderer* g = gpuOf(room.lab);
                ASSERT_NE(g, nullptr);
                const std::string what = std::string(r) + " msaa " + std::to_string(msaa) + " camera#" + std::to_string(ci);
                g->setTransparentRange(false);
                room.renderLists();
                EXPECT_FALSE(g->usedTransparentRange()) << what;
                ASSERT_NE(g->transparentTileLists(), nullptr) << what;
                const binning::TileLists maxOnly = *g->transparentTileLists();
                g->setTransparentRange(true);
                room.renderLists();
                EXPECT_TRUE(g->usedTransparentRange()) << what;
                ASSERT_NE(g->transparentTileLists(), nullptr) << what;
                const binning::TileLists range = *g->transparentTileLists();
                expectSubsetLists(range, maxOnly, "max-only", what, n);
            }
            std::printf("[ transp.  ] %-16s msaa %d: %llu of %llu max-only entries kept, %llu tiles emptied, %llu reached\n", r, msaa,
                        (unsigned long long)n.subRefs, (unsigned long long)n.superRefs, (unsigned long long)n.emptied,
                        (unsigned long long)n.reached);
            EXPECT_GT(n.reached, 0u) << r << " msaa " << msaa << ": the banner should reach some tiles";
            EXPECT_GT(n.emptied, 0u) << r << " msaa " << msaa;
            EXPECT_LT(n.subRefs, n.superRefs) << r << " msaa " << msaa;
        }
    }
}

// The transparent fragments' depth cells (log_cells.glsl): in the room with two overlapping
// banners, small lights between them are in the range of the tiles both cover but touch
// neither. With the cells the lists are per tile subsets of the range-only lists, strictly
// fewer in all, and the image still equals forward (MSAA 1 and 4, both tilers).
TEST(DepthBounds, TransparentCellsLeaveOutLightsBetweenBanners) {
    const auto lights = test::roomLights(400, 31, 0.2f, 0.6f);
    for (int msaa : {1, 4}) {
        Settings f = test::tilerSettings("forward");
        f.msaa = msaa;
        f.lights = 400;
        test::TestLab ref(f, false);
        ref.lab.useScene(test::makeTestRoom(2));
        ref.lab.useLights(lights);
        const std::vector<uint8_t> want = ref.renderImage();
        for (const char* r : {"tiled-gpu", "tiled-gpu-atomic"}) {
            const std::string what = std::string(r) + " msaa " + std::to_string(msaa);
            test::TestLab t(transparentListSettings(r, msaa, 400), false);
            t.lab.useScene(test::makeTestRoom(2));
            t.lab.useLights(lights);
            TiledGpuRenderer* g = gpuOf(t.lab);
            ASSERT_NE(g, nullptr);
            g->setTransparentCells(false);
            t.renderLists();
            ASSERT_TRUE(g->usedTransparentRange()) << what;
            ASSERT_NE(g->transparentTileLists(), nullptr) << what;
            const binning::TileLists rangeOnly = *g->transparentTileLists();
            g->setTransparentCells(true);
            const std::vector<uint8_t> got = t.renderImage();
            ASSERT_NE(g->transparentTileLists(), nullptr) << what;
            const binning::TileLists cells = *g->transparentTileLists();
            SubsetCounts n;
            expectSubsetLists(cells, rangeOnly, "range-only", what, n);
            std::printf("[ cells    ] %-16s msaa %d: %llu of %llu range-only entries kept\n", r, msaa,
                        (unsigned long long)n.subRefs, (unsigned long long)n.superRefs);
            EXPECT_LT(n.subRefs, n.superRefs) << what;
            const auto d = test::diffImages(want, got, 1);
            EXPECT_EQ(d.differing, 0) << what << ": max diff " << d.maxDiff;
        }
    }
}

// The rect counts only where they pay: drop lists whose tiles do not nearly all saturate go
// without them once a frame's stats are back (the lists are the same either way:
// RectCountsGiveTheTestedLists); drop lists saturating (almost) every tile and unbounded lists
// keep them.
TEST(TwoLevel, RectCountsOnlyWhereTheyPay) {
    Settings s = test::tilerSettings("tiled-gpu");
    s.lights = 3000;
    auto lights = test::roomLights(3000, 41, 0.3f, 1.0f);
    test::TestLab room(s, true);
    struct Case { const char* overflow; int depth; bool want; };
    for (const Case& c : {Case{"drop", 4096, false}, Case{"drop", 1, true}, Case{"unbounded", 4096, true}}) {
        s.overflow = c.overflow;
        s.tileDepth = c.depth;
        room.set(s, lights, nullptr);
        TiledGpuRenderer& g = *gpuOf(room.lab);
        // (the stats arrive a few frames late, read back without waiting: finish each frame so
        // they are back by the next on any GPU -- llvmpipe finishes them anyway)
        for (int f = 0; f < 6; ++f) room.lab.frame(0), glFinish();
        EXPECT_EQ(g.usedRectCounts(), c.want) << c.overflow << " D=" << c.depth << ", saturated tiles "
                                              << room.lab.history().back().stats.saturatedTiles;
    }
}

// Two levels against one level: identical lists (sets, order, offsets, dropped counts).
TEST(TwoLevel, ListsIdenticalToOneLevel) {
    Settings s = test::tilerSettings("tiled-gpu");
    s.lights = 20000;
    auto lights = test::roomLights(20000, 23, 0.3f, 1.2f);
    test::TestLab room(s, true);
    struct Case { const char* overflow; int depth; int tile; const char* depthBounds; };
    const Case cases[] = {{"drop", 48, 8, "off"}, {"importance", 24, 16, "off"}, {"unbounded", 4096, 16, "bitmask"}};
    for (const Case& c : cases) {
        const auto t0 = std::chrono::steady_clock::now();
        s.overflow = c.overflow;
        s.tileDepth = c.depth;
        s.tileSize = c.tile;
        s.depthBounds = c.depthBounds;
        room.set(s, lights, nullptr);
        const std::string what = std::string(c.overflow) + " D=" + std::to_string(c.depth) + " S=" + std::to_string(c.tile) +
                                 " depth bounds " + c.depthBounds;
        ASSERT_NE(gpuOf(room.lab), nullptr);
        gpuOf(room.lab)->setTwoLevelThreshold(0xffffffffu);
        binning::TileLists one = room.renderLists();
        EXPECT_FALSE(gpuOf(room.lab)->usedTwoLevel());
        gpuOf(room.lab)->setTwoLevelThreshold(1000);
        binning::TileLists two = room.renderLists();
        EXPECT_TRUE(gpuOf(room.lab)->usedTwoLevel());
        ASSERT_GT(one.totalRefs(), 0u) << what;
        test::expectIdenticalLists(one, two, what);
        if (std::string(c.overflow) != "unbounded") {
            EXPECT_GT(one.droppedRefs(), 0u) << what << ": should overflow";
        }
        EXPECT_EQ(gpuOf(room.lab)->coarseOverflowTiles(), 0u) << what;
        gpuOf(room.lab)->setTwoLevelThreshold(TiledGpuRenderer::TWO_LEVEL_THRESHOLD);
        std::printf("[ 2-level  ] %s: %llu entries identical (%.2f s)\n", what.c_str(), (unsigned long long)one.totalRefs(),
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
}

// Exact counts from the light rects (depth bounds off): the cull stops once a tile has found its
// hits and takes the dropped count from the rect sums. Against the tested counts (the hook turns
// them off): identical lists, dropped counts and visible-light counts, one and two levels, drop
// (saturating), importance and unbounded.
TEST(TwoLevel, RectCountsGiveTheTestedLists) {
    Settings s = test::tilerSettings("tiled-gpu");
    s.lights = 6000;
    auto lights = test::roomLights(6000, 31, 0.3f, 1.5f, LightDistribution::Clusters);
    test::TestLab room(s, true);
    struct Case { const char* overflow; int depth; int tile; };
    const Case cases[] = {{"drop", 24, 8}, {"importance", 16, 16}, {"unbounded", 4096, 13}};
    for (const Case& c : cases) {
        s.overflow = c.overflow;
        s.tileDepth = c.depth;
        s.tileSize = c.tile;
        room.set(s, lights, nullptr);
        ASSERT_NE(gpuOf(room.lab), nullptr);
        TiledGpuRenderer& g = *gpuOf(room.lab);
        for (uint32_t threshold : {0xffffffffu, 1000u}) {
            const std::string what = std::string(c.overflow) + " D=" + std::to_string(c.depth) + " S=" + std::to_string(c.tile) +
                                     (threshold == 1000u ? " two levels" : " one level");
            g.setTwoLevelThreshold(threshold);
            g.setRectCounts(false);
            binning::TileLists tested = room.renderLists();
            EXPECT_FALSE(g.usedRectCounts());
            g.setRectCounts(true);
            binning::TileLists summed = room.renderLists();
            EXPECT_TRUE(g.usedRectCounts());
            EXPECT_EQ(g.usedTwoLevel(), threshold == 1000u);
            ASSERT_GT(tested.totalRefs(), 0u) << what;
            if (std::string(c.overflow) != "unbounded") {
                EXPECT_GT(tested.droppedRefs(), 0u) << what << ": should overflow";
            }
            EXPECT_EQ(tested.visibleLights, summed.visibleLights) << what;
            test::expectIdenticalLists(tested, summed, what);
        }
        g.setTwoLevelThreshold(TiledGpuRenderer::TWO_LEVEL_THRESHOLD);
    }
    // With depth bounds on, the counts depend on the depth test: no rect counts.
    s.overflow = "drop";
    s.depthBounds = "minmax";
    room.set(s, lights, nullptr);
    room.renderLists();
    EXPECT_FALSE(gpuOf(room.lab)->usedRectCounts());
}

// Coarse lists past their capacity (large lights: every light in every coarse tile, more
// than the first frame's guess): the overflowing coarse tiles fall back to all lights, so
// the lists stay identical; the capacity then grows from the delayed readback.
TEST(TwoLevel, CoarseOverflowFallsBackToAllLights) {
    Settings s = test::tilerSettings("tiled-gpu");
    s.width = 136;   // 17 x 9 tiles of 8: 3 x 2 coarse tiles
    s.height = 72;
    s.lights = 16000;
    s.overflow = "drop";
    s.tileDepth = 32;
    s.tileSize = 8;
    test::TestLab room(s, true);
    room.set(s, test::roomLights(16000, 29, 8.0f, 14.0f), nullptr);
    ASSERT_NE(gpuOf(room.lab), nullptr);
    gpuOf(room.lab)->setTwoLevelThreshold(0xffffffffu);
    binning::TileLists one = room.renderLists();
    gpuOf(room.lab)->setTwoLevelThreshold(1000);
    binning::TileLists two = room.renderLists();
    EXPECT_EQ(gpuOf(room.lab)->coarseOverflowTiles(), 0u) << "a new configuration's first frame waits for its totals";
    EXPECT_TRUE(one.indices == two.indices);
    // Forced overflow (capacity hook): the fine tiles under an overflowed coarse tile test all lights.
    gpuOf(room.lab)->setCapacityLimit(2000);
    two = room.renderLists();
    const uint32_t overflowed = gpuOf(room.lab)->coarseOverflowTiles();
    EXPECT_GT(overflowed, 0u) << "2000 coarse entries should not hold 16000 lights";
    EXPECT_EQ(one.count, two.count);
    EXPECT_EQ(one.dropped, two.dropped);
    EXPECT_TRUE(one.indices == two.indices);
    gpuOf(room.lab)->setCapacityLimit(0);
    bool grown = false;
    for (int f = 0; f < 3 && !grown; ++f) {
        two = room.renderLists();
        grown = gpuOf(room.lab)->coarseOverflowTiles() == 0;
    }
    EXPECT_TRUE(grown) << "without the limit the lists should fit again";
    EXPECT_TRUE(one.indices == two.indices);
    EXPECT_EQ(one.dropped, two.dropped);
    std::printf("[ 2-level  ] coarse overflow: %u coarse tiles fell back, identical lists\n", overflowed);
}
