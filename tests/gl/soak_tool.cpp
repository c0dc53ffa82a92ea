// tilelab-soak FRAMES [SEED]: the long soak (docs/RESULTS.md). Prints a sample every 500
// frames and a summary; exit 1 on GL errors or refused settings.
#include <cstdio>
#include <cstdlib>

#include "GlContext.h"
#include "Soak.h"

int main(int argc, char** argv) {
    int frames = argc > 1 ? std::atoi(argv[1]) : 10000;
    uint32_t seed = argc > 2 ? uint32_t(std::atoi(argv[2])) : 1;
    auto ctx = tl::gl::HeadlessContext::create(false);
    if (!ctx) { std::fprintf(stderr, "%s\n", ctx.error().c_str()); return 3; }
    auto r = tl::test::runSoak(frames, seed, 500, true);
    const auto& a = r.samples[std::min<size_t>(2, r.samples.size() - 1)];
    const auto& b = r.samples.back();
    std::printf("soak: %d frames, %d GL errors, %d refused settings%s%s\n", frames, r.glErrors, r.applyErrors,
                r.firstError.empty() ? "" : ": ", r.firstError.c_str());
    std::printf("after warm-up (frame %d): %d live GL objects, %ld kB; end (frame %d): %d live GL objects, %ld kB\n",
                a.frame, a.liveObjects, a.rssKb, b.frame, b.liveObjects, b.rssKb);
    return (r.glErrors || r.applyErrors) ? 1 : 0;
}
