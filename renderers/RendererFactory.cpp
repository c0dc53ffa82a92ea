// RendererFactory: name -> renderer. The names here are the "renderer" choices of
// Settings (app/Settings.cpp); tests check the two lists agree.
#include "ForwardRenderer.h"
#include "TiledCpuRenderer.h"
#include "Renderer.h"

namespace tl {

std::vector<std::string> rendererNames() { return {"forward", "tiled-cpu"}; }

std::unique_ptr<Renderer> makeRenderer(const std::string& name, std::string& error) {
    if (name == "forward") return std::make_unique<ForwardRenderer>();
    if (name == "tiled-cpu") return std::make_unique<TiledCpuRenderer>();
    std::string all;
    for (const std::string& n : rendererNames()) all += (all.empty() ? "" : ", ") + n;
    error = "unknown renderer '" + name + "' (available: " + all + ")";
    return nullptr;
}

}  // namespace tl
