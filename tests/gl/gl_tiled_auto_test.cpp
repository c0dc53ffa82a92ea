// Tiler comparison and tiled-auto: both tilers are timed on the same frames, the image is
// still the forward image, and the active tiler is recorded per frame.
#include <gtest/gtest.h>

#include <cmath>

#include "GlTestEnv.h"

using namespace tl;

namespace {
// The test room, 48 lights, rendered `frames` frames 1/60 s apart; rows: the frame records.
std::vector<uint8_t> renderFrames(Settings s, int frames, std::vector<FrameRecord>* rows) {
    test::TestLab t(s, test::roomLights(uint32_t(s.lights), 3, 1.5f, 3.0f));
    auto img = t.renderImage(frames, 1.0 / 60.0);
    t.lab.finishTimings();
    if (rows) *rows = t.lab.history();
    return img;
}

Settings base() {
    Settings s;
    s.width = 128;
    s.height = 80;
    s.lights = 48;
    s.tileDepth = 1024;
    s.renderer = "forward";
    return s;
}
}  // namespace

TEST(TilerComparison, BothTilersTimedEveryFrameAndImageIsForward) {
    Settings s = base();
    auto ref = renderFrames(s, 1, nullptr);
    for (const char* r : {"tiled-cpu", "tiled-gpu"}) {
        s.renderer = r;
        s.compareTilers = true;
        std::vector<FrameRecord> rows;
        auto img = renderFrames(s, 4, &rows);
        ASSERT_EQ(rows.size(), 4u);
        for (const FrameRecord& f : rows) {
            EXPECT_FALSE(std::isnan(f.stats.cpuTilingMs)) << r << " frame " << f.stats.frame;
            EXPECT_FALSE(std::isnan(f.stats.gpuTilingMs)) << r << " frame " << f.stats.frame;
            EXPECT_EQ(f.stats.activeTiler, std::string(r) == "tiled-gpu" ? 1.0 : 0.0);
        }
        auto d = test::diffImages(ref, img, 1);
        EXPECT_EQ(d.differing, 0) << r << " max diff " << d.maxDiff;
    }
}

// The stats (lights per tile, saturation) are the shaded lists', not the shadow tiler's: tiled-cpu
// with depth bounds (its GPU shadow culls by depth, so its lists are shorter) records what
// tiled-cpu alone records.
TEST(TilerComparison, StatsAreTheActiveTilersLists) {
    Settings s = base();
    s.renderer = "tiled-cpu";
    s.depthBounds = "minmax";
    std::vector<FrameRecord> alone, compared;
    renderFrames(s, 5, &alone);
    s.compareTilers = true;
    renderFrames(s, 5, &compared);
    ASSERT_EQ(alone.size(), compared.size());
    for (size_t i = 0; i < alone.size(); ++i) {
        EXPECT_EQ(compared[i].stats.meanTileLights, alone[i].stats.meanTileLights) << "frame " << i;
        EXPECT_EQ(compared[i].stats.maxTileLights, alone[i].stats.maxTileLights) << "frame " << i;
        EXPECT_EQ(compared[i].stats.droppedRefs, alone[i].stats.droppedRefs) << "frame " << i;
    }
}

TEST(TiledAuto, RendersTheForwardImageAndRecordsTheActiveTiler) {
    Settings s = base();
    auto ref = renderFrames(s, 1, nullptr);
    s.renderer = "tiled-auto";
    std::vector<FrameRecord> rows;
    auto img = renderFrames(s, 3, &rows);
    for (const FrameRecord& f : rows) EXPECT_FALSE(std::isnan(f.stats.activeTiler));
    auto d = test::diffImages(ref, img, 1);
    EXPECT_EQ(d.differing, 0) << "max diff " << d.maxDiff;
}
