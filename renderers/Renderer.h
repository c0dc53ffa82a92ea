// Renderer: the interface every renderer implements (one file pair each), and the
// per-frame context the app hands it. A renderer owns its programs and GPU structures,
// reads Settings directly (it notices changes itself), and fills FrameStats.
//
//   App ──► FrameContext{settings, scene, lights, camera, targets, timers, stats}
//        ──► Renderer::render()  ──► targets.hdr  ──► resolve + tonemap ──► targets.ldr
#pragma once
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "FrameStats.h"
#include "GlUtil.h"
#include "GpuScene.h"
#include "RenderTargets.h"
#include "Settings.h"

namespace tl {

namespace binning { struct TileLists; struct ClusterLists; }

struct PassTimers {
    gl::GpuTimer frame, depth, tiling, shading;
    gl::GpuTimer tilingFine;   // inside `tiling`: the per-tile list passes of the ordered GPU tiler
};

struct FrameContext {
    const Settings& settings;
    const GpuScene& scene;
    RenderTargets& targets;
    glm::mat4 view, proj;
    glm::vec3 eye;
    GLuint frameUbo;                         // GpuFrame, bound at TL_UBO_FRAME
    GLuint lightSsbo;                        // GpuLight[lightCount], bound at TL_SSBO_LIGHTS
    uint32_t lightCount;
    std::span<const glm::vec4> lightsWorld;  // xyz, radius: the same lights, for CPU binning
    uint64_t frameIndex;
    FrameStats& stats;
    PassTimers& timers;
    std::span<const float> lightPower = {};   // per light: gpu::tl_lightPower (overflow=importance)
};

class Renderer {
public:
    virtual ~Renderer() = default;
    virtual const char* name() const = 0;
    virtual void render(FrameContext& ctx) = 0;
    // Rebuild programs whose files changed (force: all). Returns true if anything rebuilt.
    virtual bool reloadShaders(bool force) = 0;
    // Compile errors of the last build (file:line: message), empty when all good.
    virtual std::string shaderErrors() const = 0;
    // Tile lists of the last frame, for the dump and the overlays (tiled renderers only).
    virtual const binning::TileLists* tileLists() const { return nullptr; }
    // The GPU buffer of per-tile headers uvec4(offset, count, dropped, -) of the last frame
    // (overlays read it); 0 for renderers without tiles.
    virtual GLuint tileHeaderBuffer() const { return 0; }
    // The flat light-index list those headers' offsets address; 0 when the lists are not
    // in an SSBO (tiled-cpu's texture3d layout).
    virtual GLuint tileIndexBuffer() const { return 0; }
    // Per-tile (zmin, zmax) view distances the last frame culled against (--depth-bounds);
    // empty when the renderer uses no depth bounds. zmin > zmax: a tile without geometry.
    virtual std::vector<glm::vec2> tileDepthBounds() const { return {}; }
    // Cluster lists of the last frame, for --dump-clusters (the clustered renderer only).
    virtual const binning::ClusterLists* clusterLists() const { return nullptr; }
};

std::vector<std::string> rendererNames();

// What a renderer takes from Settings' tiling, known from its name alone (the frame block, the
// overlays and the sweep's row reuse need it before or without an instance).
struct RendererTiling {
    bool tiles = false;         // builds tile lists from the Tiling settings group
    bool clusters = false;      // reads the Clustered group (its clusters are its depth bounds)
    uint32_t fixedTileSize = 0; // nonzero: its lists use this tile size, whatever tile_size says
    bool unbounded = false;     // its lists never cap (tile_depth and overflow ignored)
    bool cpuTiler = false;      // reads cpu_tiler / cpu_layout / cpu_threads
    bool depthBounds = false;   // reads depth_bounds (its lists cull by tile depth ranges)
};
// Unknown names: all false (makeRenderer reports them).
RendererTiling rendererTiling(const std::string& name);
// nullptr + message for an unknown name.
std::unique_ptr<Renderer> makeRenderer(const std::string& name, std::string& error);
// compareTilers: tiled-cpu / tiled-gpu also build the lists with the other tiler each frame.
std::unique_ptr<Renderer> makeRenderer(const std::string& name, bool compareTilers, std::string& error);

}  // namespace tl
