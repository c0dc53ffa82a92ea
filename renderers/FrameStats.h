// FrameStats: one record per frame, the only source for the CSV, the graphs and the
// stats panel. NaN means "not applicable / not measured" and becomes an empty CSV cell.
// GPU times arrive a few frames late (timer queries are never waited on); the app
// fills them into the record of the frame they belong to.
#pragma once
#include <cmath>
#include <cstdint>
#include <limits>

namespace tl {

struct FrameStats {
    static constexpr double NA = std::numeric_limits<double>::quiet_NaN();
    uint64_t frame = 0;
    double cpuTilingMs = NA;      // CPU binning
    double cpuTilingThreads = NA; //   threads it ran on (cpu_threads 0: one or all, per frame)
    double uploadMs = NA;         // CPU time spent uploading tile lists (packing, copies, commands)
    double uploadWaitMs = NA;     //   time the uploads (tile lists; animated lights) waited for a staging
                                  //   slot the GPU still read (the GPU 3 frames behind; not in uploadMs,
                                  //   in cpuFrameMs)
    double gpuTilingMs = NA;      // compute culling dispatch
    double gpuTilingFineMs = NA;  //   of it, the per-tile list passes (tiled-gpu, tiled-deferred; the
                                  //   rest: light records, rect counts, coarse level, depth bounds)
    double depthPrepassMs = NA;
    double shadingMs = NA;        // opaque + transparent shading
    double gpuFrameMs = NA;       // whole frame on the GPU (all passes)
    double cpuFrameMs = NA;       // wall time of the frame on the CPU
    double visibleLights = NA;
    double maxTileLights = NA;
    double meanTileLights = NA;
    double saturatedTiles = NA;
    double droppedRefs = NA;
    double uploadBytes = NA;
    double tileMemoryBytes = NA;
    double errorPixels = NA;      // --overlay error: pixels differing from forward by > 1/255
    double errorMax = NA;         //   the worst channel difference (0..255)
    double errorMs = NA;          //   CPU wall time of the reference render + comparison
    double wasteShare = NA;       // --overlay waste: listed light refs reaching no visible pixel / all refs
    double activeTiler = NA;      // tiler comparison / tiled-auto: 0 = CPU lists shaded, 1 = GPU
};

}  // namespace tl
