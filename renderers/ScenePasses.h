// ScenePasses: the passes all forward-family renderers share —
//   depth pre-pass (opaque + alpha-masked, depth only),
//   opaque shading (depth test EQUAL against the pre-pass, no depth writes),
//   transparent shading (back to front, blended, depth test against opaque).
// A renderer supplies the shading program (its light-loop permutation) and binds its
// tile structures before calling shade().
#pragma once
#include <functional>

#include "Program.h"
#include "Renderer.h"

namespace tl {

class ScenePasses {
public:
    ScenePasses();
    void depthPrepass(FrameContext& ctx);
    // beforeTransparent (optional): called between the opaque and the transparent draws (a
    // renderer binds the transparent pass's tile lists there).
    void shade(FrameContext& ctx, const gl::Program& program, const std::function<void()>& beforeTransparent = {});
    bool reload(bool force);
    std::string errors() const { return mDepth.lastError(); }

private:
    gl::Program mDepth;
};

// Sets viewport, binds hdr FBO and frame/light blocks; clears colour and depth.
void beginScenePasses(FrameContext& ctx);

}  // namespace tl
