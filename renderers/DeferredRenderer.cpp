#include "DeferredRenderer.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include "gpu_shared.h"
#include "../shaders/deferred/deferred_shared.h"

namespace tl {

using namespace gpu;

namespace {

// Icosahedron subdivided once (42 vertices, 80 triangles, counter-clockwise seen from outside),
// on the unit sphere, then scaled so every face plane is at distance >= 1 from the centre: the
// proxy contains the unit sphere.
void buildProxy(std::vector<glm::vec3>& v, std::vector<uint32_t>& idx) {
    const float t = (1.0f + std::sqrt(5.0f)) * 0.5f;
    v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
         {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
    for (auto& p : v) p = glm::normalize(p);
    std::vector<uint32_t> f = {0, 11, 5, 0, 5, 1, 0, 1, 7, 0, 7, 10, 0, 10, 11, 1, 5, 9, 5, 11, 4, 11, 10, 2, 10, 7, 6, 7, 1, 8,
                               3, 9, 4, 3, 4, 2, 3, 2, 6, 3, 6, 8, 3, 8, 9, 4, 9, 5, 2, 4, 11, 6, 2, 10, 8, 6, 7, 9, 8, 1};
    std::map<std::pair<uint32_t, uint32_t>, uint32_t> mid;
    auto middle = [&](uint32_t a, uint32_t b) {
        auto key = std::minmax(a, b);
        auto it = mid.find(key);
        if (it != mid.end()) return it->second;
        v.push_back(glm::normalize(v[a] + v[b]));
        uint32_t i = uint32_t(v.size() - 1);
        mid[key] = i;
        return i;
    };
    idx.clear();
    for (size_t i = 0; i < f.size(); i += 3) {
        uint32_t a = f[i], b = f[i + 1], c = f[i + 2];
        uint32_t ab = middle(a, b), bc = middle(b, c), ca = middle(c, a);
        for (uint32_t k : {a, ab, ca, b, bc, ab, c, ca, bc, ab, bc, ca}) idx.push_back(k);
    }
    float minDist = 1.0f;
    for (size_t i = 0; i < idx.size(); i += 3) {
        glm::vec3 a = v[idx[i]], b = v[idx[i + 1]], c = v[idx[i + 2]];
        glm::vec3 n = glm::normalize(glm::cross(b - a, c - a));
        if (glm::dot(n, a) < 0.0f) std::swap(idx[i + 1], idx[i + 2]);   // outward = counter-clockwise
        minDist = std::min(minDist, std::abs(glm::dot(n, a)));
    }
    // 2% more: samples a fraction of a pixel off the pixel centre (MSAA), and rounding, stay inside.
    float scale = 1.0f / minDist * 1.02f;
    for (auto& p : v) p *= scale;
}

const char* variantName(int v) { return v == 0 ? "" : v == 1 ? " (msaa, per pixel)" : " (msaa, per sample)"; }

gl::Defines variantDefines(int v, bool ambient) {
    return {{"TL_AMBIENT", ambient ? "1" : "0"}, {"TL_GBUFFER_MS", v == 0 ? "0" : "1"}, {"TL_PER_SAMPLE", v == 2 ? "1" : "0"}};
}

}  // namespace

DeferredRenderer::DeferredRenderer() {
    for (int v = 0; v < VariantCount; ++v) {
        mAmbient.emplace_back(std::string("deferred: ambient") + variantName(v),
                              std::vector<gl::StageFile>{{GL_VERTEX_SHADER, "deferred/fullscreen.vert"},
                                                         {GL_FRAGMENT_SHADER, "deferred/deferred_light.frag"}},
                              variantDefines(v, true));
        mLight.emplace_back(std::string("deferred: light volumes") + variantName(v),
                            std::vector<gl::StageFile>{{GL_VERTEX_SHADER, "deferred/light_volume.vert"},
                                                       {GL_FRAGMENT_SHADER, "deferred/deferred_light.frag"}},
                            variantDefines(v, false));
    }
    std::vector<glm::vec3> verts;
    std::vector<uint32_t> idx;
    buildProxy(verts, idx);
    mProxyIndexCount = GLsizei(idx.size());
    mProxyVertices = gl::makeBuffer("light proxy icosphere vertices", verts.size() * sizeof(glm::vec3), verts.data(), 0);
    mProxyIndices = gl::makeBuffer("light proxy icosphere indices", idx.size() * 4, idx.data(), 0);
    mProxyVao = gl::makeVertexArray("light proxy VAO");
    glVertexArrayVertexBuffer(mProxyVao.id(), 0, mProxyVertices.id(), 0, sizeof(glm::vec3));
    glVertexArrayElementBuffer(mProxyVao.id(), mProxyIndices.id());
    glEnableVertexArrayAttrib(mProxyVao.id(), 0);
    glVertexArrayAttribFormat(mProxyVao.id(), 0, 3, GL_FLOAT, GL_FALSE, 0);
    glVertexArrayAttribBinding(mProxyVao.id(), 0, 0);
}

bool DeferredRenderer::reloadShaders(bool force) {
    bool r = mGBuffer.reload(force);
    for (auto& p : mAmbient) r |= p.reload(force);
    for (auto& p : mLight) r |= p.reload(force);
    return r;
}

std::string DeferredRenderer::shaderErrors() const {
    std::string e = mGBuffer.errors();
    for (const auto& p : mAmbient) e += p.error();
    for (const auto& p : mLight) e += p.error();
    return e;
}

void DeferredRenderer::lightingPass(FrameContext& ctx, Variant v, const glm::mat4& invViewProj) {
    if (v != Single) {
        // Per pixel where the edge mask is 0, per sample where it is 1.
        glEnable(GL_STENCIL_TEST);
        glStencilMask(0);
        glStencilFunc(GL_EQUAL, v == MsSample ? 1 : 0, 0xff);
        glStencilOp(GL_KEEP, GL_KEEP, GL_KEEP);
    } else {
        glDisable(GL_STENCIL_TEST);
    }
    const gl::Program& ambient = mAmbient[v].get();
    if (ambient.valid()) {
        gl::DebugGroup g(v == MsSample ? "ambient (per sample)" : "ambient");
        glDisable(GL_DEPTH_TEST);
        glDisable(GL_CULL_FACE);
        glDisable(GL_BLEND);
        ambient.use();
        glProgramUniformMatrix4fv(ambient.id(), TL_LOC_INV_VIEW_PROJ, 1, GL_FALSE, &invViewProj[0][0]);
        glBindVertexArray(mProxyVao.id());   // any VAO: the fullscreen triangle reads no attributes
        glDrawArrays(GL_TRIANGLES, 0, 3);
    }
    const gl::Program& light = mLight[v].get();
    if (light.valid() && ctx.lightCount > 0) {
        gl::DebugGroup g(v == MsSample ? "light volumes (per sample)" : "light volumes");
        glEnable(GL_DEPTH_TEST);
        // The volume's far side must lie behind the shaded point: GEQUAL against the lighting
        // depth, which holds the centre depths that the lighting shader rebuilds points from.
        glDepthFunc(GL_GEQUAL);
        glDepthMask(GL_FALSE);
        glEnable(GL_DEPTH_CLAMP);
        glEnable(GL_CULL_FACE);
        glCullFace(GL_FRONT);
        glEnable(GL_BLEND);
        glBlendFunc(GL_ONE, GL_ONE);
        light.use();
        glProgramUniformMatrix4fv(light.id(), TL_LOC_INV_VIEW_PROJ, 1, GL_FALSE, &invViewProj[0][0]);
        glBindVertexArray(mProxyVao.id());
        glDrawElementsInstanced(GL_TRIANGLES, mProxyIndexCount, GL_UNSIGNED_INT, nullptr, GLsizei(ctx.lightCount));
        glDisable(GL_BLEND);
        glDisable(GL_DEPTH_CLAMP);
        glCullFace(GL_BACK);
        glDepthFunc(GL_LESS);
        glDepthMask(GL_TRUE);
    }
    glBindVertexArray(0);
    glDisable(GL_STENCIL_TEST);
    glStencilMask(0xff);
}

void DeferredRenderer::render(FrameContext& ctx) {
    gl::DebugGroup g("deferred");
    mGBuffer.ensure(ctx.targets);
    beginScenePasses(ctx);
    mGBuffer.geometryPass(ctx);
    ctx.timers.shading.begin(ctx.frameIndex);
    glm::mat4 inv = inverseViewProj(ctx);
    bool ms = mGBuffer.samples() > 1;
    if (ms) mGBuffer.msaaPrepass(ctx);
    {
        gl::DebugGroup l("deferred lighting");
        glBindFramebuffer(GL_FRAMEBUFFER, mGBuffer.lightingFbo());
        mGBuffer.bindTextures();
        if (ms) {
            lightingPass(ctx, MsPixel, inv);
            lightingPass(ctx, MsSample, inv);
        } else {
            lightingPass(ctx, Single, inv);
        }
    }
    mGBuffer.transparentPass(ctx);
    restoreDefaultState();
    ctx.timers.shading.end();
}

}  // namespace tl
