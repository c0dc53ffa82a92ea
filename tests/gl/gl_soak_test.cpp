// Short soak (CI): random parameter changes every 3 frames. Zero GL errors, no refused
// settings, and after warm-up the live GL object count and resident memory stay flat.
#include <gtest/gtest.h>

#include "GlTestEnv.h"
#include "Soak.h"

using namespace tl;

TEST(Soak, RandomParameterChangesNoErrorsNoLeaks) {
    test::glContext();
    auto r = test::runSoak(150, 12345, 15, false);
    EXPECT_EQ(r.applyErrors, 0) << r.firstError;
    EXPECT_EQ(r.glErrors, 0);
    ASSERT_GE(r.samples.size(), 6u);
    // Live objects may vary with the renderer in use, but must not grow without bound:
    // the max over the second half is at most the max over the first half (warm-up) plus slack.
    int firstMax = 0, secondMax = 0;
    long firstRss = 0, secondRss = 0;
    size_t half = r.samples.size() / 2;
    for (size_t i = 1; i < r.samples.size(); ++i) {
        auto& m = i < half ? firstMax : secondMax;
        auto& rss = i < half ? firstRss : secondRss;
        m = std::max(m, r.samples[i].liveObjects);
        rss = std::max(rss, r.samples[i].rssKb);
    }
    EXPECT_LE(secondMax, firstMax + 64) << "GL objects grow";
    EXPECT_LE(secondRss, firstRss + 200 * 1024) << "resident memory grows by more than 200 MB";
}
