// clustered against forward (the ground truth) and the GPU cluster builder against the CPU one
// (binning::binClusters) on llvmpipe: images within 1/255 at MSAA 1 and 4 with transparency, GPU
// and CPU lists equal as sets over random cameras, GPU lists identical run to run, the drop
// policy's counts, and the --dump-clusters file.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <fstream>

#include <nlohmann/json.hpp>

#include "ClusterBinner.h"
#include "ClusteredRenderer.h"
#include "GlTestEnv.h"

using namespace tl;

namespace {

Settings clusteredSettings(const std::string& builder) {
    Settings s = test::tilerSettings("clustered");
    s.clusterBuilder = builder;
    s.width = 200;
    s.height = 120;
    s.lights = 64;
    return s;
}

binning::ClusterLists renderClusters(test::TestLab& t) {
    t.lab.frame(0);
    const binning::ClusterLists* l = t.lab.renderer().clusterLists();
    EXPECT_NE(l, nullptr);
    return l ? *l : binning::ClusterLists{};
}

}  // namespace

// (builder, msaa, room)
class ClusteredMatchesForward : public ::testing::TestWithParam<std::tuple<std::string, int, bool>> {};

TEST_P(ClusteredMatchesForward, EveryChannelWithinOne) {
    auto [builder, msaa, room] = GetParam();
    Settings s = clusteredSettings(builder);
    s.msaa = msaa;
    if (!room) { s.width = 160; s.height = 96; s.lights = 128; }
    auto lights = test::roomLights(uint32_t(s.lights), 11, 1.5f, 3.5f);
    s.renderer = "forward";
    test::TestLab ref(s, room);
    if (room) ref.lab.useLights(lights);
    auto a = ref.renderImage();
    s.renderer = "clustered";
    if (builder == "cpu") s.clusterNear = 2.0f;   // the special first slice (the GPU cases keep the plain spacing)
    test::TestLab t(s, room);
    if (room) t.lab.useLights(lights);
    auto b = t.renderImage();
    ASSERT_EQ(t.lab.shaderErrors(), "");
    auto d = test::diffImages(a, b, 1);
    EXPECT_EQ(d.differing, 0) << "max diff " << d.maxDiff;
    const binning::ClusterLists* L = t.lab.renderer().clusterLists();
    ASSERT_NE(L, nullptr);
    EXPECT_EQ(L->droppedRefs(), 0u);
    EXPECT_GT(L->totalRefs(), 0u);
    // Only clusters with geometry get lists, and there are far fewer of them than clusters.
    EXPECT_LT(L->occupiedClusters(), L->grid.clusterCount() / 2);
    for (uint32_t c = 0; c < L->grid.clusterCount(); ++c) {
        if (!((L->occupancy[c / L->grid.slices] >> (c % L->grid.slices)) & 1u)) {
            ASSERT_EQ(L->count[c], 0u) << c;
        }
    }
}

INSTANTIATE_TEST_SUITE_P(Builders, ClusteredMatchesForward,
                         ::testing::Values(std::make_tuple("gpu", 1, true), std::make_tuple("gpu", 4, true),
                                           std::make_tuple("cpu", 1, true), std::make_tuple("cpu", 4, true),
                                           std::make_tuple("gpu", 1, false)));

TEST(Clustered, GpuListsEqualCpuListsAsSets) {
    uint64_t entries = 0, mismatched = 0;
    int frames = 0;
    for (uint32_t slices : {24u, 64u})
        for (int tile : {16, 13}) {
            Settings s = clusteredSettings("gpu");
            s.clusterSlices = int(slices);
            s.clusterNear = tile == 13 ? 2.5f : 0.0f;   // the special first slice on half the configs
            s.tileSize = tile;
            s.lights = 200;
            test::TestLab t(s, true);
            for (const Camera& cam : test::roomCameras(slices + uint32_t(tile), 2)) {
                s.clusterBuilder = "gpu";
                t.set(s, test::roomLights(200, slices * 3 + uint32_t(tile), 0.5f, 4.0f), &cam);
                binning::ClusterLists g = renderClusters(t);
                s.clusterBuilder = "cpu";
                EXPECT_EQ(t.lab.apply(s), "");
                binning::ClusterLists c = renderClusters(t);
                ASSERT_EQ(g.count.size(), c.count.size());
                ASSERT_EQ(g.occupancy, c.occupancy);
                EXPECT_EQ(g.visibleLights, c.visibleLights);
                for (uint32_t k = 0; k < g.grid.clusterCount(); ++k) {
                    auto a = g.list(k), b = c.list(k);
                    ASSERT_TRUE(std::is_sorted(a.begin(), a.end())) << "GPU lists are in ascending id";
                    std::vector<uint32_t> x(a.begin(), a.end()), y(b.begin(), b.end()), diff;
                    std::set_symmetric_difference(x.begin(), x.end(), y.begin(), y.end(), std::back_inserter(diff));
                    entries += y.size();
                    mismatched += diff.size();
                }
                ++frames;
            }
        }
    EXPECT_EQ(frames, 12);
    EXPECT_GT(entries, 2000u);
    EXPECT_LE(double(mismatched), 0.001 * double(entries)) << mismatched << " of " << entries;
}

TEST(Clustered, GpuListsIdenticalRunToRunAndDropCounts) {
    Settings s = clusteredSettings("gpu");
    s.lights = 400;
    s.tileDepth = 3;   // saturates
    test::TestLab t(s, test::roomLights(400, 5, 2.0f, 5.0f));
    binning::ClusterLists a = renderClusters(t);
    binning::ClusterLists b = renderClusters(t);
    EXPECT_EQ(a.indices, b.indices);
    EXPECT_EQ(a.count, b.count);
    EXPECT_EQ(a.dropped, b.dropped);
    EXPECT_GT(a.droppedRefs(), 0u);
    for (uint32_t c = 0; c < a.grid.clusterCount(); ++c) ASSERT_LE(a.count[c], 3u);
    s.clusterBuilder = "cpu";
    EXPECT_EQ(t.lab.apply(s), "");
    binning::ClusterLists cpu = renderClusters(t);
    EXPECT_EQ(cpu.count, a.count);
    // Dropped counts agree up to lights at a hair from a tile edge (as the lists do).
    int64_t d = int64_t(cpu.droppedRefs()) - int64_t(a.droppedRefs());
    EXPECT_LE(std::abs(d), int64_t(cpu.droppedRefs() / 500 + 2));
}

TEST(Clustered, DumpClusters) {
    Settings s = clusteredSettings("gpu");
    test::TestLab t(s, test::roomLights(64, 11, 1.5f, 3.5f));
    t.lab.frame(0);
    const std::string path = ::testing::TempDir() + "clusters.json";
    ASSERT_EQ(t.lab.writeClusterDump(path), "");
    nlohmann::json j = nlohmann::json::parse(std::ifstream(path));
    EXPECT_EQ(j["format"], "tilelab-clusters/1");
    EXPECT_EQ(j["slices"], 24);
    EXPECT_EQ(j["slice_depths"].size(), 25u);
    ASSERT_EQ(j["clusters"].size(), size_t(13 * 8));
    EXPECT_EQ(j["clusters"][0].size(), 24u);
    EXPECT_EQ(j["lights"].size(), 64u);
    size_t refs = 0;
    for (auto& tile : j["clusters"]) for (auto& l : tile) refs += l.size();
    EXPECT_EQ(refs, t.lab.renderer().clusterLists()->totalRefs());
    std::remove(path.c_str());
    // Other renderers refuse with a message.
    s.renderer = "tiled-gpu";
    EXPECT_EQ(t.lab.apply(s), "");
    t.lab.frame(0);
    EXPECT_NE(t.lab.writeClusterDump(path).find("builds no cluster lists"), std::string::npos);
}

TEST(Clustered, ImportanceGpuEqualsCpu) {
    Settings s = clusteredSettings("gpu");
    s.lights = 400;
    s.tileDepth = 3;
    s.overflow = "importance";
    test::TestLab t(s, test::roomLights(400, 9, 2.0f, 5.0f));
    binning::ClusterLists g = renderClusters(t);
    s.clusterBuilder = "cpu";
    EXPECT_EQ(t.lab.apply(s), "");
    binning::ClusterLists c = renderClusters(t);
    s.overflow = "drop";
    EXPECT_EQ(t.lab.apply(s), "");
    binning::ClusterLists d = renderClusters(t);
    ASSERT_GT(c.droppedRefs(), 0u);
    EXPECT_EQ(g.count, c.count);
    uint64_t entries = 0, mismatched = 0, differsFromDrop = 0;
    for (uint32_t k = 0; k < g.grid.clusterCount(); ++k) {
        auto a = g.list(k), b = c.list(k), e = d.list(k);
        ASSERT_TRUE(std::is_sorted(a.begin(), a.end()));
        std::vector<uint32_t> x(a.begin(), a.end()), y(b.begin(), b.end()), diff;
        std::set_symmetric_difference(x.begin(), x.end(), y.begin(), y.end(), std::back_inserter(diff));
        entries += y.size();
        mismatched += diff.size();
        differsFromDrop += !std::equal(b.begin(), b.end(), e.begin(), e.end());
    }
    EXPECT_GT(differsFromDrop, 0u) << "importance should keep other lights than drop";
    // Float rounding of the importance (CPU vs GPU) may swap near-equal lights.
    EXPECT_LE(double(mismatched), 0.01 * double(entries)) << mismatched << " of " << entries;
}

// Two levels (coarse lists first) against one level: identical cluster lists (order, offsets,
// dropped counts) for drop, importance and unbounded; and a coarse list past its capacity (large
// lights, every light in every coarse tile) falls back to all lights, still identical.
TEST(Clustered, TwoLevelListsIdenticalToOneLevel) {
    struct Case { const char* overflow; int depth; int tile; float rmin, rmax; int lights; };
    // The last: ~100k coarse references, past the first frame's coarse capacity (64k).
    const Case cases[] = {{"drop", 6, 8, 0.3f, 1.5f, 3000}, {"importance", 4, 8, 0.3f, 1.5f, 3000},
                          {"unbounded", 1, 16, 0.3f, 1.5f, 3000}, {"unbounded", 1, 8, 6.0f, 12.0f, 12000}};
    for (const Case& c : cases) {
        Settings s = clusteredSettings("gpu");
        s.lights = c.lights;
        s.overflow = c.overflow;
        s.tileDepth = c.depth;
        s.tileSize = c.tile;
        test::TestLab t(s, test::roomLights(c.lights, 31, c.rmin, c.rmax));
        auto* r = dynamic_cast<ClusteredRenderer*>(&t.lab.renderer());
        ASSERT_NE(r, nullptr);
        const std::string what = std::string(c.overflow) + " D=" + std::to_string(c.depth) + " S=" + std::to_string(c.tile) +
                                 " r=" + std::to_string(c.rmax);
        r->setTwoLevelThreshold(0xffffffffu);
        binning::ClusterLists one = renderClusters(t);
        EXPECT_FALSE(r->usedTwoLevel());
        r->setTwoLevelThreshold(100);
        binning::ClusterLists two = renderClusters(t);
        EXPECT_TRUE(r->usedTwoLevel());
        ASSERT_GT(one.totalRefs(), 0u) << what;
        test::expectIdenticalLists(one, two, what);
        if (std::string(c.overflow) != "unbounded") {
            EXPECT_GT(one.droppedRefs(), 0u) << what << ": should overflow";
        }
    }
}

// A configuration's first frame waits for its scan totals and grows the cluster and coarse lists
// before filling them (first capacity guess forced down to 64 entries): its lists are those of
// a later frame, nothing lost to capacity, one and two levels.
TEST(Clustered, FirstFrameListsFitTheirTotals) {
    Settings s = clusteredSettings("gpu");
    s.lights = 3000;
    s.overflow = "drop";
    s.tileDepth = 6;
    s.tileSize = 8;
    const auto lights = test::roomLights(3000, 37, 0.3f, 1.5f);
    for (uint32_t threshold : {0xffffffffu, 100u}) {
        const std::string what = threshold == 100u ? "two levels" : "one level";
        test::TestLab t(s, lights);
        auto* r = dynamic_cast<ClusteredRenderer*>(&t.lab.renderer());
        ASSERT_NE(r, nullptr);
        r->setTwoLevelThreshold(threshold);
        r->setInitialCapacity(64);
        binning::ClusterLists first = renderClusters(t);
        EXPECT_EQ(r->usedTwoLevel(), threshold == 100u);
        ASSERT_GT(first.totalRefs(), 64u) << what << ": should need more than the first guess";
        binning::ClusterLists later;
        for (int f = 0; f < 4; ++f) later = renderClusters(t);
        test::expectIdenticalLists(first, later, what);
    }
}
