// RendererFactory: name -> renderer. The names here are the "renderer" choices of
// Settings (app/Settings.cpp); tests check the two lists agree.
#include "ForwardRenderer.h"
#include "TiledCpuRenderer.h"
#include "TiledGpuRenderer.h"
#include "Renderer.h"

namespace tl {

std::vector<std::string> rendererNames() { return {"forward", "tiled-cpu", "tiled-gpu", "tiled-gpu-atomic"}; }

std::unique_ptr<Renderer> makeRenderer(const std::string& name, std::string& error) {
    if (name == "forward") return std::make_unique<ForwardRenderer>();
    if (name == "tiled-cpu") return std::make_unique<TiledCpuRenderer>();
    if (name == "tiled-gpu") return std::make_unique<TiledGpuRenderer>(TiledGpuRenderer::Mode::Ordered);
    if (name == "tiled-gpu-atomic") return std::make_unique<TiledGpuRenderer>(TiledGpuRenderer::Mode::Atomic);
    std::string all;
    for (const std::string& n : rendererNames()) all += (all.empty() ? "" : ", ") + n;
    error = "unknown renderer '" + name + "' (available: " + all + ")";
    return nullptr;
}

}  // namespace tl
