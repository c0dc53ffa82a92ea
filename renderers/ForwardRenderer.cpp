#include "ForwardRenderer.h"

namespace tl {

ForwardRenderer::ForwardRenderer()
    : mShade("forward shading", {{GL_VERTEX_SHADER, "common/scene.vert"}, {GL_FRAGMENT_SHADER, "forward/forward.frag"}}) {
    mShade.build();
}

bool ForwardRenderer::reloadShaders(bool force) {
    bool a = mPasses.reload(force);
    bool b = force ? (mShade.build(), true) : mShade.reloadIfChanged();
    return a || b;
}

std::string ForwardRenderer::shaderErrors() const { std::string e = mPasses.errors();
    if (!mShade.lastError().empty()) e += mShade.lastError() + "\n";
    return e; }

void ForwardRenderer::render(FrameContext& ctx) {
    gl::DebugGroup g("forward");
    beginScenePasses(ctx);
    mPasses.depthPrepass(ctx);
    mPasses.shade(ctx, mShade);
}

}  // namespace tl
