#include "ScenePasses.h"

#include "gpu_shared.h"

namespace tl {

using namespace gpu;

ScenePasses::ScenePasses()
    : mDepth("depth pre-pass", {{GL_VERTEX_SHADER, "common/scene.vert"}, {GL_FRAGMENT_SHADER, "common/depth.frag"}}) {
    mDepth.build();
}

bool ScenePasses::reload(bool force) {
    if (force) { mDepth.build(); return true; }
    return mDepth.reloadIfChanged();
}

void beginScenePasses(FrameContext& ctx) {
    glBindFramebuffer(GL_FRAMEBUFFER, ctx.targets.hdrFbo());
    glViewport(0, 0, ctx.targets.width(), ctx.targets.height());
    glBindBufferBase(GL_UNIFORM_BUFFER, TL_UBO_FRAME, ctx.frameUbo);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, TL_SSBO_LIGHTS, ctx.lightSsbo);
    glDepthMask(GL_TRUE);
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    const float clear[4] = {0, 0, 0, 1};
    const float one = 1.0f;
    glClearNamedFramebufferfv(ctx.targets.hdrFbo(), GL_COLOR, 0, clear);
    glClearNamedFramebufferfv(ctx.targets.hdrFbo(), GL_DEPTH, 0, &one);
    if (ctx.targets.samples() > 1) glEnable(GL_MULTISAMPLE);
}

void ScenePasses::depthPrepass(FrameContext& ctx) {
    gl::DebugGroup g("depth pre-pass");
    ctx.timers.depth.begin(ctx.frameIndex);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);
    glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
    if (mDepth.valid()) {
        mDepth.use();
        ctx.scene.draw(DrawClass::Opaque, ctx.eye);
    }
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    ctx.timers.depth.end();
}

void ScenePasses::shade(FrameContext& ctx, const gl::Program& program, const std::function<void()>& beforeTransparent) {
    ctx.timers.shading.begin(ctx.frameIndex);
    if (program.valid()) {
        program.use();
        {
            gl::DebugGroup g("opaque shading");
            glEnable(GL_DEPTH_TEST);
            glDepthFunc(GL_EQUAL);
            glDepthMask(GL_FALSE);
            ctx.scene.draw(DrawClass::Opaque, ctx.eye);
        }
        if (ctx.settings.transparency && ctx.scene.hasTransparent()) {
            gl::DebugGroup g("transparent shading");
            if (beforeTransparent) beforeTransparent();
            glDepthFunc(GL_LESS);
            glEnable(GL_BLEND);
            glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ZERO, GL_ONE);
            ctx.scene.draw(DrawClass::Transparent, ctx.eye);
            glDisable(GL_BLEND);
        }
    }
    glDepthMask(GL_TRUE);
    glDepthFunc(GL_LESS);
    ctx.timers.shading.end();
}

}  // namespace tl
