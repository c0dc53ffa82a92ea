// deferred and tiled-deferred against forward, the ground truth: every channel within 1/255
// on the test room (64 lights, transparency on) at MSAA 1 and 4, and on the atrium at MSAA 1.
// tiled-deferred at MSAA > 1 needs stores to multisample images; a driver without them must
// make it refuse with a message (tested instead of the image then).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>

#include "GlTestEnv.h"
#include "TiledDeferredRenderer.h"

using namespace tl;

namespace {

struct Frame {
    std::vector<uint8_t> image;
    std::string errors;
};

Frame render(Settings s, bool room) {
    test::TestLab t(s, room);
    if (room)
        t.lab.useLights(test::roomLights(uint32_t(s.lights), 11, 1.5f, 3.5f, parseLightDistribution(s.lightDistribution).value()));
    Frame f;
    f.image = t.renderImage();
    f.errors = t.lab.shaderErrors();
    return f;
}

Settings base(bool room) {
    Settings s;
    s.scene = "atrium";
    s.width = room ? 200 : 160;
    s.height = room ? 120 : 96;
    s.lights = room ? 64 : 128;
    s.transparency = true;
    return s;
}

int litPixels(const std::vector<uint8_t>& img) {
    int n = 0;
    for (size_t i = 0; i + 3 < img.size(); i += 4) n += (img[i] | img[i + 1] | img[i + 2]) != 0;
    return n;
}

bool msaaImagesSupported(int samples) {
    test::glContext();
    GLint n = 0;
    glGetIntegerv(GL_MAX_IMAGE_SAMPLES, &n);
    return n >= samples;
}

}  // namespace

// (renderer, msaa, room)
class DeferredMatchesForward : public ::testing::TestWithParam<std::tuple<std::string, int, bool>> {};

TEST_P(DeferredMatchesForward, EveryChannelWithinOne) {
    auto [renderer, msaa, room] = GetParam();
    Settings s = base(room);
    s.msaa = msaa;
    s.renderer = "forward";
    Frame ref = render(s, room);
    ASSERT_EQ(ref.errors, "");
    ASSERT_GT(litPixels(ref.image), int(ref.image.size() / 4 / 2)) << "the reference should be mostly lit";
    s.renderer = renderer;
    Frame f = render(s, room);
    if (renderer == "tiled-deferred" && msaa > 1 && !msaaImagesSupported(msaa)) {
        EXPECT_NE(f.errors.find("cannot render MSAA"), std::string::npos) << f.errors;
        GTEST_SKIP() << "driver has no multisample image stores; refusal checked";
    }
    ASSERT_EQ(f.errors, "");
    auto d = test::diffImages(ref.image, f.image, 1);
    EXPECT_EQ(d.differing, 0) << "max diff " << d.maxDiff;
    if (std::getenv("TL_DEBUG_DIFF"))   // lists the differing pixels (image rows top first)
        for (int y = 0; y < s.height; ++y)
            for (int x = 0; x < s.width; ++x) {
                size_t i = (size_t(y) * s.width + x) * 4;
                int m = 0;
                for (int c = 0; c < 3; ++c) m = std::max(m, std::abs(int(ref.image[i + c]) - int(f.image[i + c])));
                if (m > 1)
                    std::printf("(%d,%d) ref %d %d %d got %d %d %d\n", x, y, ref.image[i], ref.image[i + 1], ref.image[i + 2],
                                f.image[i], f.image[i + 1], f.image[i + 2]);
            }
}

INSTANTIATE_TEST_SUITE_P(Deferred, DeferredMatchesForward,
                         ::testing::Values(std::make_tuple("deferred", 1, true), std::make_tuple("deferred", 4, true),
                                           std::make_tuple("deferred", 1, false), std::make_tuple("tiled-deferred", 1, true),
                                           std::make_tuple("tiled-deferred", 4, true), std::make_tuple("tiled-deferred", 1, false)),
                         [](const auto& info) {
                             std::string n = std::get<0>(info.param) + "_msaa" + std::to_string(std::get<1>(info.param)) +
                                             (std::get<2>(info.param) ? "_room" : "_atrium");
                             for (char& c : n) if (c == '-') c = '_';
                             return n;
                         });

// Transparent fragments behind transparent fragments: with two overlapping banners every
// deferred renderer still gives forward's image, and the banner behind shows (the image differs
// from the one-banner room where they overlap).
TEST(Deferred, OverlappingBannersMatchForward) {
    Settings s = base(true);
    s.lights = 300;
    const auto lights = test::roomLights(300, 23, 1.0f, 3.0f);
    auto image = [&](const char* renderer, int banners) {
        s.renderer = renderer;
        test::TestLab t(s, false);
        t.lab.useScene(test::makeTestRoom(banners));
        t.lab.useLights(lights);
        std::vector<uint8_t> img = t.renderImage();
        EXPECT_EQ(t.lab.shaderErrors(), "") << renderer;
        return img;
    };
    const std::vector<uint8_t> want = image("forward", 2);
    for (const char* r : {"deferred", "tiled-deferred", "tiled-gpu", "clustered"}) {
        const auto d = test::diffImages(want, image(r, 2), 1);
        EXPECT_EQ(d.differing, 0) << r << ": max diff " << d.maxDiff;
    }
    EXPECT_GT(test::diffImages(image("forward", 1), want, 1).differing, 100);
}

// Transparency really goes through the forward pass: turning it off changes the image.
TEST(Deferred, TransparentPassDrawsBanner) {
    Settings s = base(true);
    s.renderer = "deferred";
    Frame with = render(s, true);
    s.transparency = false;
    Frame without = render(s, true);
    EXPECT_GT(test::diffImages(with.image, without.image, 1).differing, 100);
}

// Where the driver cannot store to multisample images, tiled-deferred at MSAA > 1 must refuse
// with a message (and render no lit pixel) instead of quietly rendering something else. Needs a
// sample count the driver renders but cannot store to images (llvmpipe: none, so it skips).
TEST(Deferred, TiledDeferredMsaaRefusedWithoutImageSamples) {
    test::glContext();
    GLint maxSamples = 0, maxImageSamples = 0;
    glGetIntegerv(GL_MAX_SAMPLES, &maxSamples);
    glGetIntegerv(GL_MAX_IMAGE_SAMPLES, &maxImageSamples);
    int msaa = 0;
    for (int n : {2, 4, 8})
        if (n <= maxSamples && n > maxImageSamples) { msaa = n; break; }
    if (msaa == 0) GTEST_SKIP() << "driver stores to images at every MSAA level it renders (max samples " << maxSamples
                                << ", max image samples " << maxImageSamples << ")";
    Settings s = base(true);
    s.msaa = msaa;
    s.renderer = "tiled-deferred";
    Frame f = render(s, true);
    EXPECT_NE(f.errors.find("cannot render MSAA " + std::to_string(msaa)), std::string::npos) << f.errors;
    EXPECT_EQ(litPixels(f.image), 0);
}

// tiled-deferred's candidate lists (tiled-gpu's culling) on every path: one level, two levels,
// and lists past their capacity (those tiles test all lights), with depth bounds off (from the
// rects, before the G-buffer) and minmax / bitmask (after it, from its depth; fewer candidates):
// always the forward image, also at MSAA 4 with depth bounds.
TEST(Deferred, TiledDeferredCandidatesOnEveryPathGiveForward) {
    Settings s = base(true);
    s.lights = 600;
    s.renderer = "forward";
    test::TestLab ref(s, true);
    auto lights = test::roomLights(600, 17, 1.0f, 3.0f);
    ref.lab.useLights(lights);
    const std::vector<uint8_t> want = ref.renderImage();
    s.renderer = "tiled-deferred";
    s.tileSize = 32;   // does not apply: tiled-deferred keeps its 16 px tiles (the frame block says so)
    s.overflow = "drop";
    s.tileDepth = 4;
    uint64_t offRefs = 0;
    for (const char* depthBounds : {"off", "minmax", "bitmask"}) {
        s.depthBounds = depthBounds;
        test::TestLab t(s, true);
        t.lab.useLights(lights);
        auto* r = dynamic_cast<TiledDeferredRenderer*>(&t.lab.renderer());
        ASSERT_NE(r, nullptr);
        struct Case { const char* what; uint32_t twoLevelAbove, capacity; bool overflows; };
        const Case cases[] = {{"one level", 0xffffffffu, 0, false}, {"two levels", 100, 0, false},
                              {"one level, capacity 300", 0xffffffffu, 300, true}, {"two levels, capacity 300", 100, 300, true}};
        for (const Case& c : cases) {
            const std::string what = std::string(c.what) + ", depth bounds " + depthBounds;
            r->candidates().setTwoLevelThreshold(c.twoLevelAbove);
            r->candidates().setCapacityLimit(c.capacity);
            const std::vector<uint8_t> got = t.renderImage();
            EXPECT_EQ(t.lab.shaderErrors(), "");
            auto d = test::diffImages(want, got, 1);
            EXPECT_EQ(d.differing, 0) << what << ": max diff " << d.maxDiff;
            const binning::TileLists* l = r->tileLists();
            ASSERT_NE(l, nullptr);
            EXPECT_EQ(l->droppedRefs() > 0, c.overflows) << what;
            EXPECT_EQ(r->candidates().usedTwoLevel(), c.twoLevelAbove == 100u) << what;
            if (c.capacity == 0 && c.twoLevelAbove != 100u) {
                if (std::string(depthBounds) == "off") offRefs = l->totalRefs();
                else EXPECT_LT(l->totalRefs(), offRefs) << what << ": depth bounds should remove candidates";
            }
        }
    }
    // MSAA 4 with depth-bounded candidates (the multisample G-buffer depth).
    s.msaa = 4;
    s.renderer = "forward";
    test::TestLab ref4(s, true);
    ref4.lab.useLights(lights);
    const std::vector<uint8_t> want4 = ref4.renderImage();
    s.renderer = "tiled-deferred";
    s.depthBounds = "bitmask";
    test::TestLab t4(s, true);
    t4.lab.useLights(lights);
    const std::vector<uint8_t> got4 = t4.renderImage();
    EXPECT_EQ(t4.lab.shaderErrors(), "");
    auto d4 = test::diffImages(want4, got4, 1);
    EXPECT_EQ(d4.differing, 0) << "MSAA 4, bitmask: max diff " << d4.maxDiff;
}
