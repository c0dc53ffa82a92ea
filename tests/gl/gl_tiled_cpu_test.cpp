// tiled-cpu against forward, the ground truth: equal (every channel within 1/255)
// whenever no tile drops a light — both layouts, MSAA 1 and 4, with transparency —
// and, with a small tile depth, every differing pixel lies in a tile that dropped lights.
#include <gtest/gtest.h>

#include <algorithm>
#include <cfloat>

#include <glm/gtc/matrix_transform.hpp>

#include "GlTestEnv.h"
#include "TileGrid.h"
#include "TiledCpuRenderer.h"

using namespace tl;

namespace {

struct Frame {
    std::vector<uint8_t> image;
    binning::TileLists lists;
};

// Renders the test room with lights generated for it (atrium lights are too slow at
// MSAA 4 on llvmpipe; the real atrium runs in the single-sample cases).
Frame render(Settings s, bool room) {
    test::TestLab t(s, room);
    if (room)
        t.lab.useLights(test::roomLights(uint32_t(s.lights), 7, 1.5f, 3.5f, parseLightDistribution(s.lightDistribution).value()));
    Frame f;
    f.image = t.renderImage();
    if (const binning::TileLists* l = t.lab.renderer().tileLists()) f.lists = *l;
    return f;
}

Settings base() {
    Settings s = test::tilerSettings("forward");
    s.width = 200;
    s.height = 120;
    s.lights = 96;
    return s;
}

}  // namespace

class TiledMatchesForward : public ::testing::TestWithParam<std::tuple<std::string, int>> {};

TEST_P(TiledMatchesForward, WhenNothingDrops) {
    auto [layout, msaa] = GetParam();
    Settings s = base();
    s.msaa = msaa;
    bool room = msaa > 1;
    s.renderer = "forward";
    Frame ref = render(s, room);
    s.renderer = "tiled-cpu";
    s.cpuLayout = layout;
    Frame tiled = render(s, room);
    ASSERT_EQ(tiled.lists.droppedRefs(), 0u);
    ASSERT_GT(tiled.lists.totalRefs(), 0u);
    auto d = test::diffImages(ref.image, tiled.image, 1);
    EXPECT_EQ(d.differing, 0) << "max diff " << d.maxDiff;
}

INSTANTIATE_TEST_SUITE_P(Layouts, TiledMatchesForward,
                         ::testing::Combine(::testing::Values("compact", "texture3d"), ::testing::Values(1, 4)));

TEST(TiledCpu, DifferencesOnlyInTilesThatDropped) {
    Settings s = base();
    s.lights = 256;
    s.lightDistribution = "clusters";
    s.renderer = "forward";
    Frame ref = render(s, false);
    s.renderer = "tiled-cpu";
    s.tileDepth = 3;
    Frame tiled = render(s, false);
    ASSERT_GT(tiled.lists.droppedRefs(), 0u) << "the test needs saturated tiles";
    const auto& g = tiled.lists.grid;
    int differing = 0, outside = 0;
    for (int y = 0; y < s.height; ++y) {
        for (int x = 0; x < s.width; ++x) {
            size_t i = (size_t(y) * s.width + x) * 4;
            int m = 0;
            for (int c = 0; c < 3; ++c) m = std::max(m, std::abs(int(ref.image[i + c]) - int(tiled.image[i + c])));
            if (m <= 1) continue;
            ++differing;
            int wy = s.height - 1 - y;   // image rows are top first, tiles count from the bottom
            uint32_t t = g.index(uint32_t(x) / g.tileSize, uint32_t(wy) / g.tileSize);
            if (tiled.lists.dropped[t] == 0) ++outside;
        }
    }
    EXPECT_GT(differing, 0) << "saturation should be visible";
    EXPECT_EQ(outside, 0) << "pixels differ in tiles that dropped nothing";
}

// cpu_layout texture3d: the texture holds, per tile, the count in layer 0 and exactly the
// tile's list in layers 1..count (read back whole) -- also in a frame with fewer lights after one
// with more, whose longer lists stay in the slots past the counts and in the layers above the
// longest list, which are no longer zeroed or uploaded (the shader never reads past a count).
TEST(TiledCpu, Texture3dHoldsTheListsExactly) {
    Settings s = base();
    s.renderer = "tiled-cpu";
    s.cpuLayout = "texture3d";
    s.tileDepth = 24;
    test::TestLab t(s, test::roomLights(400, 11, 1.5f, 3.5f));
    t.renderLists();
    for (uint32_t lights : {400u, 60u}) {
        t.set(s, test::roomLights(lights, 11, 1.5f, 3.5f), nullptr);
        const binning::TileLists l = t.renderLists();
        const auto* r = dynamic_cast<const TiledCpuRenderer*>(&t.lab.renderer());
        ASSERT_NE(r, nullptr);
        ASSERT_NE(r->listTexture(), 0u);
        const uint32_t tx = l.grid.tilesX, ty = l.grid.tilesY, layers = uint32_t(r->listTextureLayers());
        ASSERT_EQ(layers, 25u);
        std::vector<uint16_t> tex(size_t(tx) * ty * layers);   // (fewer than 65536 lights: 16-bit)
        glPixelStorei(GL_PACK_ALIGNMENT, 1);   // (rows of 13 tiles: 26 bytes)
        glGetTextureImage(r->listTexture(), 0, GL_RED_INTEGER, GL_UNSIGNED_SHORT, GLsizei(tex.size() * 2), tex.data());
        ASSERT_EQ(glGetError(), GLenum(GL_NO_ERROR));
        for (uint32_t t0 = 0; t0 < tx * ty; ++t0) {
            const auto list = l.list(t0);
            ASSERT_EQ(tex[t0], list.size()) << lights << " lights, tile " << t0;
            for (size_t i = 0; i < list.size(); ++i)
                ASSERT_EQ(tex[(i + 1) * tx * ty + t0], list[i]) << lights << " lights, tile " << t0 << " slot " << i;
        }
        EXPECT_GE(l.maxCount(), 2u) << "the test needs lists";
    }
}

// row_spans: off, the renderer's lists are the whole-rect lists (the binner with refineRows off,
// as sets); on, a subset of them with fewer entries; the image is forward's either way.
TEST(TiledCpu, RowSpansSettingNarrowsTheLists) {
    Settings s = base();
    s.renderer = "forward";
    const Frame ref = render(s, true);
    s.renderer = "tiled-cpu";
    s.rowSpans = false;
    test::TestLab t(s, test::roomLights(uint32_t(s.lights), 7, 1.5f, 3.5f));
    const binning::TileLists rects = t.renderLists();
    const binning::TileLists expected = test::cpuLists(t.lab, s);
    ASSERT_EQ(rects.count.size(), expected.count.size());
    for (uint32_t i = 0; i < rects.count.size(); ++i) {
        auto a = rects.list(i), b = expected.list(i);
        EXPECT_EQ(std::vector<uint32_t>(a.begin(), a.end()), std::vector<uint32_t>(b.begin(), b.end())) << "tile " << i;
    }
    EXPECT_EQ(test::diffImages(ref.image, t.lab.targets().readLdr(), 1).differing, 0);
    s.rowSpans = true;
    t.set(s, test::roomLights(uint32_t(s.lights), 7, 1.5f, 3.5f), nullptr);
    const binning::TileLists rows = t.renderLists();
    ASSERT_EQ(rows.count.size(), rects.count.size());
    for (uint32_t i = 0; i < rows.count.size(); ++i) {
        auto a = rows.list(i), b = rects.list(i);
        for (uint32_t id : a) EXPECT_NE(std::find(b.begin(), b.end(), id), b.end()) << "tile " << i << " light " << id;
    }
    EXPECT_LT(rows.totalRefs(), rects.totalRefs()) << "the rows should narrow some lights in the room";
    EXPECT_EQ(test::diffImages(ref.image, t.lab.targets().readLdr(), 1).differing, 0);
}

// overflow importance learns the tiles' depth ranges from the frames before (read back without a
// stall): in the atrium at tile depth 4 the first frame, without them, keeps the near lights that
// light nothing (the image without lights); from the later frames on, full tiles keep the lights
// that reach their surfaces (opaque, and the banners in front of them): far closer to forward
// than drop's or the first frame's image, with transparency on and off.
TEST(TiledCpu, ImportanceUsesEarlierFramesTileDepth) {
    for (bool transparency : {true, false}) {
        Settings s = base();
        s.width = 320, s.height = 180, s.lights = 512;
        s.transparency = transparency;
        s.renderer = "forward";
        const std::vector<uint8_t> ref = test::TestLab(s).renderImage();
        s.renderer = "tiled-cpu";
        s.tileDepth = 4;
        s.overflow = "drop";
        const std::vector<uint8_t> drop = test::TestLab(s).renderImage();
        s.overflow = "importance";
        test::TestLab t(s);
        const std::vector<uint8_t> first = t.renderImage(1);
        const std::vector<uint8_t> later = t.renderImage(3);
        ASSERT_GT(t.lab.renderer().tileLists()->droppedRefs(), 0u) << "the test needs saturated tiles";
        auto err = [&](const std::vector<uint8_t>& img) { return test::meanAbsDiff(img, ref); };
        const double eFirst = err(first), eLater = err(later), eDrop = err(drop);
        EXPECT_LT(eLater, 0.7 * eFirst) << "transparency " << transparency << ": first " << eFirst << " later " << eLater;
        EXPECT_LT(eLater, 0.85 * eDrop) << "transparency " << transparency << ": drop " << eDrop << " later " << eLater;
    }
}

// The transparent widening of importance's tile depth ranges (TiledCpuRenderer::
// widenForTransparent): a pane 5 m ahead in the upper right of the view widens the ranges of the
// tiles it may show in (window rows count from the bottom) to reach forward to it, and no others;
// a pane behind the eye changes nothing; over no opaque surface the range becomes the pane's.
TEST(TiledCpu, TransparentPanesWidenTheirTilesDepthRanges) {
    const binning::TileGrid g = binning::TileGrid::make(160, 96, 16);   // 10 x 6 tiles
    const glm::mat4 view = glm::lookAt(glm::vec3(0.0f), glm::vec3(0, 0, -1), glm::vec3(0, 1, 0));
    const glm::mat4 proj = glm::perspective(glm::radians(60.0f), 160.0f / 96.0f, 0.1f, 100.0f);
    std::vector<glm::vec2> z(g.tileCount(), glm::vec2(10.0f, 11.0f));   // a wall 10-11 m away
    z[g.index(6, 4)] = glm::vec2(FLT_MAX, -FLT_MAX);                     // one tile over the sky
    Aabb pane;
    pane.extend(glm::vec3(1.0f, 1.0f, -5.0f));
    pane.extend(glm::vec3(2.0f, 2.0f, -5.0f));   // NDC x 0.21..0.42, y 0.35..0.69: tiles x 6-7, y 4-5
    Aabb behind;
    behind.extend(glm::vec3(-3.0f, -3.0f, 4.0f));
    behind.extend(glm::vec3(3.0f, 3.0f, 6.0f));
    const std::vector<Aabb> boxes{pane, behind};
    TiledCpuRenderer::widenForTransparent(z, boxes, view, proj, g);
    for (uint32_t ty = 0; ty < g.tilesY; ++ty)
        for (uint32_t tx = 0; tx < g.tilesX; ++tx) {
            const glm::vec2 r = z[g.index(tx, ty)];
            const bool covered = tx >= 6 && tx <= 7 && ty >= 4, nearIt = tx >= 5 && tx <= 8 && ty >= 3;
            if (covered) {
                EXPECT_NEAR(r.x, 5.0f, 1e-3f) << tx << "," << ty;
            }
            if (!nearIt) {
                EXPECT_EQ(r, glm::vec2(10.0f, 11.0f)) << tx << "," << ty;   // (a tile's margin may widen)
            }
            if (tx == 6 && ty == 4) {
                EXPECT_EQ(r, glm::vec2(5.0f, 5.0f)) << "the sky tile gets the pane's range";
            } else if (nearIt) {
                EXPECT_EQ(r.y, 11.0f) << tx << "," << ty;
            }
        }
}
