// ForwardRenderer (--renderer forward): brute force. Every fragment loops over every
// light. No culling structure at all, so it is the ground truth that every other
// renderer is tested against, and the thesis's baseline. Shares the depth pre-pass,
// the shading model and the transparent pass with the tiled renderers (ScenePasses).
#pragma once
#include "Renderer.h"
#include "ScenePasses.h"

namespace tl {

class ForwardRenderer final : public Renderer {
public:
    ForwardRenderer();
    const char* name() const override { return "forward"; }
    void render(FrameContext& ctx) override;
    bool reloadShaders(bool force) override;
    std::string shaderErrors() const override;

private:
    ScenePasses mPasses;
    gl::Program mShade;
};

}  // namespace tl
