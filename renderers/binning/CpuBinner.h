// CpuBinner.h: bins point lights into the screen's tile lists on the CPU (no GL).
//
// Lifecycle (like filament's Froxelizer, minus the GPU commit):
//
//   CpuBinner binner;                 // thread pool starts lazily, buffers grow on demand
//   binner.setOptions(opts);          // bounds method, overflow policy, variant, depth, threads
//   binner.bin(lights, view, proj, grid, lists);   // every frame; no allocation once warm
//   lists.list(t), lists.dropped[t], binner.lastMs()   // read results (layout: TileGrid.h)
//
// Per frame, both variants do the same maths per light (so they give the same lists):
//
//   lights[i] (world xyz, r) --view--> centre c --cull (6 planes)--> visibleLights
//        --bounds method--> pixel rect --> tile rect [tx0..tx1] x [ty0..ty1]
//        --refineRows (sphere only)--> per tile row ty: x span of the sphere inside that row
//        --> insert light id i into tiles (tx, ty) of each row, policy decides what is kept
//
//   Thesis  one thread, lights in order, for each light a loop over x then y of its tile rect
//           (Drop: counters in the thesis's [X][Y] order). The thesis had plain rects only;
//           refineRows here is an extension, kept so both variants can be compared with it too.
//   Sphere bounds (both variants, bit-identical): world-space cull, then for spheres fully
//           beyond the near plane a closed form (one sqrt per axis, SphereSoa.h; the fast
//           variant runs it 4 lights per SSE op, or 8 per AVX2 / 16 per AVX-512 step with the
//           rects emitted by compressed stores (AVX2: a permute from a 256-entry table)), else
//           the exact near-clipped projection.
//   Fast, Drop (plain rects, or with refineRows each refined light cut into one rect per row,
//           that row's span -- see below): four phases of tasks that
//           whoever is there claims -- the caller alone until a worker wakes (a sleeping worker
//           takes tens of microseconds to, as long as a whole frame's binning at a few thousand
//           lights: the caller never waits for one to arrive). Lights in chunks, 1-4 per thread
//           (bounds, compacted tile rects, band lists of 4 or 8 tile rows: ModeChoice.h), then bands handed out
//           dynamically, twice: first per light O(1) on a 2D difference grid (exact candidate and
//           dropped counts, the band's kept total); after a prefix sum over the bands, each band
//           writes its tiles' offsets (compact lists: tile after tile, no fixed `depth` stride)
//           and its ids -- a band with no full tile straight into the lists row by row, else
//           each light walks only its rows / tiles that are not full yet (union-find skip,
//           stopping once the band is full) -- so a saturated scene costs O(lights + stored
//           refs), not O(light-tile pairs). The fast Drop lists are compact, the thesis loop's
//           fixed (offset = tile * depth); read them through TileLists::offset / list().
//           On CPUs with AVX-512 (or AVX2: 8 lights per step, the compress a permute from a
//           256-entry table, masked stores only at a list's end) a row may instead be swept
//           tile by tile (planRowSweep's cost
//           model decides per row, from its candidate counts): 16 lights per step tested
//           against the tile, the covering ids compressed in order into the tile's list, at
//           most `depth` of them (the first, as Drop keeps); for a whole row, or per 16-tile
//           segment after compressing out that segment's lights. A band none of whose rows
//           has more than `depth` lights ("direct": no tile can saturate; any CPU) needs no
//           saturation handling: its kept total is the sum of its rects' areas, and its tiles'
//           lists lie one after the other from each row's start (the widths of the rects covering
//           the rows above), filled by the vector sweep (offsets written as it goes) or by plain
//           appends at per-tile counts, whichever of the two cost models is cheaper for the band
//           (short spans in crowded rows: appends; without AVX-512 or AVX2: always appends); a heavy
//           direct band is filled in pieces of rows by several threads
//           (TILELAB_CPU_SPLIT_BANDS=0: whole bands). Appends go tile by tile or in branch-free
//           steps of 4 tiles (tiles past a span's end store to a sink; cursor rows have slack),
//           whichever appendInSteps() timed faster on this CPU. On one
//           thread, or on several with many lights (AVX-512, or AVX2 at 8 tiles per step), the
//           per-tile counts come instead from a difference grid of the whole screen (a copy per
//           thread, summed), four updates per rect as it is copied into its bands, then vector
//           prefix sums (no per-band pass);
//           a direct band counted per tile gets its offsets by an AVX-512 / AVX2 exclusive scan of
//           the counts (any thread count). Same lists either way
//           (TILELAB_CPU_AVX512=0, TILELAB_CPU_AVX2=0 / setVectorRowSweep(false) turn the
//           vector paths off).
//   Fast, Drop with refineRows: the bounds pass cuts every light that rowSpan refines (3+ x 3+
//           tiles) into one rect per row it reaches (the row's span from the thesis loop's own
//           record of the light); its spans on the rows' boundary lines (tl_sphereSpanOnLine)
//           are computed first, four lines of the light per SSE step (lineSpanVec4, the same
//           values bit for bit). The rest of the pipeline above runs on those rects unchanged.
//   Fast, otherwise (Importance, Unbounded):
//           the same phases of claimed tasks as above (the caller never waits for a worker):
//             A  lights in chunks (1-4 per thread): cull + bounds, records stored compacted,
//                per-chunk count of lights per tile row            | prefix sums
//             A2 each chunk writes its light slots into the row lists (rows x ascending ids);
//                Unbounded: with each light's id and tile span in that row (rowSpan
//                computed here while the light's record is hot, each tile-row boundary
//                line's span once per light, 8 bytes per entry)
//             B  rows handed out dynamically; a row owns its tiles, so no atomics: the
//                lists come out in ascending id whatever the thread count.
//             (Unbounded adds a prefix sum over tiles and a fill pass.)
//
// Importance of light L for tile T (Importance policy):
//   coverage of T by L's rect in that row (overlap area / tile area) * r / max(|c|, near) * L's
//   power (bin()'s lightPower),
//   times 0 where bin()'s tileDepth says L's depth interval misses T's surfaces.

#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string_view>

#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

#include "ScreenBounds.h"
#include "TileGrid.h"

namespace tl::binning {

// Padding of a light's depth interval against bin()'s tileDepth (relative to |d| + r): the GPU's
// TL_DEPTH_PAD (tile_cull_common.glsl).
constexpr float TILE_DEPTH_PAD = 2e-3f;

enum class CpuTilerVariant {
    Thesis,  // single-threaded, faithful loop order of the thesis
    Fast,    // multi-threaded row bands, deterministic
};
std::string_view toString(CpuTilerVariant v);  // "thesis", "fast"
std::optional<CpuTilerVariant> parseCpuTilerVariant(std::string_view s);
std::span<const std::string_view> cpuTilerVariantNames();

struct BinningOptions {
    BoundsMethod bounds = BoundsMethod::Sphere;
    OverflowPolicy overflow = OverflowPolicy::Drop;
    CpuTilerVariant variant = CpuTilerVariant::Fast;
    uint32_t tileDepth = 128;  // lights kept per tile (Drop/Importance), >= 1
    int threads = 0;           // Fast only; 0 = all cores, or one thread where that is faster
                               // on this machine, measured as it runs (ModeChoice.h)
    // Sphere method: per tile row, narrow the x range to the sphere's real extent in that row,
    // so round lights do not fill squares. Exact maths, stays conservative. Not in the thesis
    // (it binned plain rects): compare the variants with it off, as the goals do. With it on,
    // Drop costs O(rows) per light (exact dropped counts need every row's span).
    bool refineRows = true;
};

class CpuBinner {
public:
    CpuBinner();
    ~CpuBinner();
    CpuBinner(const CpuBinner&) = delete;
    CpuBinner& operator=(const CpuBinner&) = delete;

    void setOptions(const BinningOptions& options);
    const BinningOptions& options() const;

    // Fills `out` (its buffers are reused: keep the same TileLists across frames).
    // tileDepth (Importance only; ignored unless it has grid.tileCount() entries): each tile's
    // view-distance range [zmin, zmax] of the surfaces it shows (zmin > zmax: none), e.g. last
    // frame's; a light whose depth interval misses it scores 0, so full tiles keep the lights that
    // reach their surfaces first. It only reorders: which lights a tile may list is unchanged.
    // lightPower (Importance only; ignored unless one per light): each light's power
    // (gpu::tl_lightPower of its colour and intensity, as the GPU tilers rank them), else all 1.
    void bin(std::span<const glm::vec4> lightsWorld, const glm::mat4& view, const glm::mat4& proj,
             const TileGrid& grid, TileLists& out, std::span<const glm::vec2> tileDepth = {},
             std::span<const float> lightPower = {});

    double lastMs() const;       // wall time of the last bin() call
    int threadCount() const;     // threads the Fast variant may use (the pool's size)
    int lastThreads() const;     // threads the last bin() ran on (threads = 0: 1 or all)
    uint32_t lastBandRows() const;   // tile rows per band of the last fast Drop frame (4 or 8)

private:
    struct Impl;
    std::unique_ptr<Impl> mImpl;
};

// The fast variant's vector paths (x86-64: the AVX-512 row sweep, bounds and counts where the CPU
// has AVX-512F and TILELAB_CPU_AVX512 is not 0, else the AVX2 ones where it has AVX2
// and TILELAB_CPU_AVX2 is not 0; same lists either way): tests and A/B runs turn them all off or
// back on. Returns whether any is now in use.
bool setVectorRowSweep(bool allowed);

// The kernel of the fast variant's direct-band appends (the same lists either way): true =
// branch-free steps of 4 tiles, false = a loop per tile; which is faster depends on the CPU (on
// the 2-core AVX2 VM the steps, on the AVX-512 one the loop: docs/RESULTS.md, session 18). Chosen
// once per process by timing both on a synthetic band, or by TILELAB_CPU_APPEND=steps|scalar;
// setAppendInSteps overrides (tests, A/B runs).
bool appendInSteps();
void setAppendInSteps(bool steps);
double appendStepsRatio();   // the timing's steps / per-tile time ratio (0 when not timed)

// The fast variant's Drop path (plain rects or rows) bins in bands of 4 or 8 tile rows (the same lists
// either way): 0 = chosen per frame by what each took here (ModeChoice.h), else 4 or 8 always.
// Set by TILELAB_CPU_BAND_ROWS=4|8, or by setBandRows (tests, A/B runs; other values mean 0).
uint32_t bandRowsSetting();
void setBandRows(uint32_t rows);

}  // namespace tl::binning
