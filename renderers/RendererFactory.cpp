// RendererFactory: name -> renderer. The names here are the "renderer" choices of
// Settings (app/Settings.cpp); tests check the two lists agree.
#include "ClusteredRenderer.h"
#include "DeferredRenderer.h"
#include "ForwardRenderer.h"
#include "TiledAutoRenderer.h"
#include "TiledCpuRenderer.h"
#include "TiledDeferredRenderer.h"
#include "TiledGpuRenderer.h"
#include "Renderer.h"
#include "gpu_shared.h"
#include "../shaders/deferred/deferred_shared.h"

namespace tl {

std::vector<std::string> rendererNames() { return {"forward", "tiled-cpu", "tiled-gpu", "tiled-gpu-atomic", "tiled-auto", "deferred", "tiled-deferred", "clustered"}; }

RendererTiling rendererTiling(const std::string& name) {
    RendererTiling t;
    if (name == "tiled-cpu" || name == "tiled-gpu" || name == "tiled-gpu-atomic" || name == "tiled-auto") t.tiles = true;
    if (name == "tiled-cpu" || name == "tiled-auto") t.cpuTiler = true;
    if (name == "clustered") t.tiles = t.clusters = true;
    if (name == "tiled-deferred") {  // candidate lists of its own (TiledDeferredRenderer.h)
        t.fixedTileSize = gpu::TL_DEFERRED_TILE;
        t.unbounded = true;
    }
    // The GPU tilers' lists, and tiled-deferred's candidates (clusters are their own depth bounds).
    // (tiled-cpu: its GPU shadow tiler under compare_tilers reads them.)
    t.depthBounds = (t.tiles && !t.clusters) || name == "tiled-deferred";
    return t;
}

std::unique_ptr<Renderer> makeRenderer(const std::string& name, bool compareTilers, std::string& error) {
    if (compareTilers && name == "tiled-cpu") return std::make_unique<TiledAutoRenderer>(TiledAutoRenderer::Policy::FixedCpu);
    if (compareTilers && name == "tiled-gpu") return std::make_unique<TiledAutoRenderer>(TiledAutoRenderer::Policy::FixedGpu);
    return makeRenderer(name, error);
}

std::unique_ptr<Renderer> makeRenderer(const std::string& name, std::string& error) {
    if (name == "tiled-auto") return std::make_unique<TiledAutoRenderer>(TiledAutoRenderer::Policy::Auto);
    if (name == "forward") return std::make_unique<ForwardRenderer>();
    if (name == "tiled-cpu") return std::make_unique<TiledCpuRenderer>();
    if (name == "tiled-gpu") return std::make_unique<TiledGpuRenderer>(TiledGpuRenderer::Mode::Ordered);
    if (name == "tiled-gpu-atomic") return std::make_unique<TiledGpuRenderer>(TiledGpuRenderer::Mode::Atomic);
    if (name == "deferred") return std::make_unique<DeferredRenderer>();
    if (name == "tiled-deferred") return std::make_unique<TiledDeferredRenderer>();
    if (name == "clustered") return std::make_unique<ClusteredRenderer>();
    std::string all;
    for (const std::string& n : rendererNames()) all += (all.empty() ? "" : ", ") + n;
    error = "unknown renderer '" + name + "' (available: " + all + ")";
    return nullptr;
}

}  // namespace tl
