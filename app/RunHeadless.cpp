#include <cstdio>

#include "Autotune.h"
#include "GlContext.h"
#include "Lab.h"
#include "Run.h"
#include "Sweep.h"

namespace tl {

std::string writeOutputs(Lab& lab, const RunOptions& run) {
    lab.finishTimings();
    if (!run.screenshot.empty()) {
        auto px = lab.targets().readLdr();
        if (std::string e = writePng(run.screenshot, lab.targets().width(), lab.targets().height(), px); !e.empty()) return e;
    }
    if (!run.dumpTiles.empty())
        if (std::string e = lab.writeTileDump(run.dumpTiles); !e.empty()) return e;
    if (!run.dumpClusters.empty())
        if (std::string e = lab.writeClusterDump(run.dumpClusters); !e.empty()) return e;
    if (!run.timings.empty())
        if (std::string e = writeCsv(run.timings, lab.history()); !e.empty()) return e;
    return "";
}

int runHeadless(const CliResult& cli) {
    // Grids validate their input before they create a context (bad input exits 2 first).
    if (!cli.run.sweep.empty()) return runSweep(cli);
    if (cli.run.autotune) return runAutotune(cli);
    auto ctx = gl::HeadlessContext::create(cli.run.debugGl, cli.run.eglPlatform);
    if (!ctx) {
        std::fprintf(stderr, "tilelab: %s\n", ctx.error().c_str());
        return 3;
    }
    const gl::ContextInfo& info = ctx.value()->info();
    std::fprintf(stderr, "tilelab: %s, %s (%s)\n", info.platform.c_str(), info.renderer.c_str(), info.version.c_str());
    try {
        Lab lab;
        if (std::string e = lab.apply(cli.settings); !e.empty()) {
            std::fprintf(stderr, "tilelab: %s\n", e.c_str());
            return 2;
        }
        if (std::string e = lab.shaderErrors(); !e.empty()) {
            std::fprintf(stderr, "tilelab: shader build failed:\n%s", e.c_str());
            return 4;
        }
        // Dumps a renderer cannot write are refused before the frames, not after them.
        const RendererTiling tiling = rendererTiling(lab.settings().renderer);
        if (!cli.run.dumpTiles.empty() && !((tiling.tiles && !tiling.clusters) || lab.settings().renderer == "tiled-deferred")) {
            std::fprintf(stderr, "tilelab: --dump-tiles: renderer '%s' builds no tile lists\n", lab.settings().renderer.c_str());
            return 2;
        }
        if (!cli.run.dumpClusters.empty() && !tiling.clusters) {
            std::fprintf(stderr, "tilelab: --dump-clusters: renderer '%s' builds no cluster lists (use --renderer clustered)\n",
                         lab.settings().renderer.c_str());
            return 2;
        }
        int frames = std::max(1, cli.settings.frames);
        for (int i = 0; i < frames; ++i) lab.frame(1.0 / 60.0);   // fixed step: same frames every run
        if (std::string e = writeOutputs(lab, cli.run); !e.empty()) {
            std::fprintf(stderr, "tilelab: %s\n", e.c_str());
            return 2;
        }
        if (gl::debugErrorCount() > 0) {
            std::fprintf(stderr, "tilelab: %d OpenGL errors reported by KHR_debug\n", gl::debugErrorCount());
            return 5;
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "tilelab: %s\n", e.what());
        return 1;
    }
    return 0;
}

}  // namespace tl
