// Overlays: the error overlay finds no wrong pixel where nothing drops and finds them
// exactly when tiles drop lights; heatmap overlays change the image only when asked.
#include <gtest/gtest.h>

#include <cmath>

#include "GlTestEnv.h"
#include "TileGrid.h"

#include <epoxy/gl.h>

using namespace tl;

namespace {
FrameStats renderWith(Settings s, std::vector<uint8_t>* img = nullptr) {
    test::TestLab t(s);
    t.lab.frame(0);
    t.lab.finishTimings();
    if (img) *img = t.lab.targets().readLdr();
    return t.lab.history().back().stats;
}
Settings base() {
    Settings s;
    s.scene = "atrium";
    s.width = 160;
    s.height = 96;
    s.lights = 128;
    s.renderer = "tiled-cpu";
    return s;
}
}  // namespace

TEST(Overlay, ErrorIsZeroWhenNothingDrops) {
    Settings s = base();
    s.tileDepth = 4096;
    s.overlay = "error";
    FrameStats st = renderWith(s);
    EXPECT_EQ(st.droppedRefs, 0);
    EXPECT_EQ(st.errorPixels, 0);
    EXPECT_LE(st.errorMax, 1);
    EXPECT_FALSE(std::isnan(st.errorMs));
}

TEST(Overlay, ErrorFindsTheSaturationArtefacts) {
    Settings s = base();
    s.lights = 512;
    s.lightDistribution = "clusters";
    s.tileDepth = 2;
    s.overlay = "error";
    FrameStats st = renderWith(s);
    EXPECT_GT(st.droppedRefs, 0);
    EXPECT_GT(st.errorPixels, 0);
    EXPECT_GT(st.errorMax, 1);
}

TEST(Overlay, CountOverlayChangesTheImageOnlyWhenOn) {
    Settings s = base();
    std::vector<uint8_t> plain, plain2, over;
    renderWith(s, &plain);
    renderWith(s, &plain2);
    s.overlay = "count";
    renderWith(s, &over);
    EXPECT_EQ(test::diffImages(plain, plain2, 0).differing, 0);
    EXPECT_GT(test::diffImages(plain, over, 1).differing, 0);
}

TEST(Overlay, WasteDropsWithDepthBounds) {
    Settings s = base();
    s.renderer = "tiled-gpu";
    s.overlay = "waste";
    s.lights = 256;
    FrameStats off = renderWith(s);
    s.depthBounds = "bitmask";
    FrameStats bits = renderWith(s);
    ASSERT_FALSE(std::isnan(off.wasteShare));
    EXPECT_GT(off.wasteShare, 0.0);
    EXPECT_LE(off.wasteShare, 1.0);
    EXPECT_LT(bits.wasteShare, off.wasteShare) << "2.5D culling must remove wasted entries";
}

// The heatmaps read the tile-header buffer; its counts and dropped numbers must be the
// ones the tile dump writes (TileLists), for the CPU and the GPU tiler.
TEST(Overlay, HeatmapNumbersEqualTheDump) {
    for (const char* r : {"tiled-cpu", "tiled-gpu"}) {
        test::glContext();
        Settings s = base();
        s.renderer = r;
        s.lights = 512;
        s.lightDistribution = "clusters";
        s.tileDepth = 8;
        s.overlay = "count";
        Lab lab;
        ASSERT_EQ(lab.apply(s), "");
        lab.frame(0);
        lab.finishTimings();
        const binning::TileLists* L = lab.renderer().tileLists();
        ASSERT_NE(L, nullptr);
        GLuint hb = lab.renderer().tileHeaderBuffer();
        ASSERT_NE(hb, 0u);
        std::vector<glm::uvec4> h(L->count.size());
        glGetNamedBufferSubData(hb, 0, GLsizeiptr(h.size() * 16), h.data());
        uint64_t dropped = 0;
        for (size_t t = 0; t < h.size(); ++t) {
            EXPECT_EQ(h[t].y, L->count[t]) << r << " tile " << t;
            EXPECT_EQ(h[t].z, L->dropped[t]) << r << " tile " << t;
            dropped += h[t].z;
        }
        EXPECT_GT(dropped, 0u) << r << ": the case should saturate";
    }
}
