// Soak: renders many frames headless while changing parameters at random every few frames
// (renderer, tile size, depth, light count, MSAA, overlay, scene). Records GL debug errors,
// live GL objects (gl::liveGlObjects) and resident memory, so tests and the long run can
// check that nothing leaks and nothing errs. Used by gl_soak_test (short) and tilelab-soak (long).
#pragma once
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>
#include <unistd.h>
#include <vector>

#include "GlContext.h"
#include "GlUtil.h"
#include "Lab.h"
#include "Renderer.h"

namespace tl::test {

struct SoakSample {
    int frame;
    int liveObjects;
    long rssKb;
    int glErrors;
};

struct SoakResult {
    std::vector<SoakSample> samples;   // one every sampleEvery frames
    int applyErrors = 0;
    int glErrors = 0;
    std::string firstError;
};

inline long residentKb() {
    std::ifstream f("/proc/self/statm");
    long pages = 0, rss = 0;
    f >> pages >> rss;
    return rss * (sysconf(_SC_PAGESIZE) / 1024);
}

inline SoakResult runSoak(int frames, uint32_t seed, int sampleEvery, bool verbose) {
    SoakResult r;
    uint64_t x = seed * 0x9E3779B97F4A7C15ull + 1;
    auto rnd = [&](uint32_t n) {
        x ^= x << 13; x ^= x >> 7; x ^= x << 17;
        return uint32_t(x % n);
    };
    Settings s;
    s.width = 64;
    s.height = 48;
    s.lights = 64;
    Lab lab;
    if (std::string e = lab.apply(s); !e.empty()) { r.firstError = e; ++r.applyErrors; return r; }
    int errors0 = gl::debugErrorCount();
    const auto renderers = rendererNames();
    const int tileSizes[] = {4, 7, 8, 13, 16, 32, 64, 128};
    const int depths[] = {1, 3, 16, 64, 255, 1024};
    const int lightCounts[] = {0, 1, 16, 256, 1000, 4000};
    const int msaa[] = {1, 1, 2, 4};
    const char* overlays[] = {"none", "none", "count", "saturation"};
    for (int f = 0; f < frames; ++f) {
        if (f % 3 == 0) {
            Settings n = lab.settings();
            switch (rnd(8)) {
                case 0: n.renderer = renderers[rnd(uint32_t(renderers.size()))]; break;
                case 1: n.tileSize = tileSizes[rnd(8)]; break;
                case 2: n.tileDepth = depths[rnd(6)]; break;
                case 3: n.lights = lightCounts[rnd(6)]; break;
                case 4: n.msaa = msaa[rnd(4)]; break;
                case 5: n.overlay = overlays[rnd(4)]; break;
                case 6: n.overflow = rnd(2) ? "drop" : "unbounded"; n.cpuLayout = rnd(2) ? "compact" : "texture3d"; break;
                case 7: if (rnd(8) == 0) n.scene = n.scene == "atrium" ? "landscape" : "atrium"; break;
            }
            if (std::string e = lab.apply(n); !e.empty()) {
                if (r.firstError.empty()) r.firstError = e;
                ++r.applyErrors;
            }
        }
        lab.frame(1.0 / 60.0);
        if (f % sampleEvery == 0 || f == frames - 1) {
            lab.finishTimings();
            SoakSample smp{f, gl::liveGlObjects(), residentKb(), gl::debugErrorCount() - errors0};
            r.samples.push_back(smp);
            if (verbose)
                std::fprintf(stderr, "soak frame %d: %d live GL objects, %ld kB resident, %d GL errors (%s, %d lights, %d px, msaa %d)\n",
                             f, smp.liveObjects, smp.rssKb, smp.glErrors, lab.settings().renderer.c_str(),
                             lab.settings().lights, lab.settings().tileSize, lab.settings().msaa);
        }
    }
    r.glErrors = gl::debugErrorCount() - errors0;
    return r;
}

}  // namespace tl::test
