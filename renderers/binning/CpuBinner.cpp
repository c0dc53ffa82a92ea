// CpuBinner.cpp: the two CPU tilers (see CpuBinner.h for the picture).
//
// Sections: 1 worker pool | 2 per-light records and per-row spans | 3 selection (Importance)
//           4 thesis variant | 5 fast variant | 6 CpuBinner
#include "CpuBinner.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cassert>
#include <chrono>
#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <thread>
#include <type_traits>
#include <vector>

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>
#define TL_ROW_SWEEP_AVX512 1
#endif

#include "SphereSoa.h"
#include "ModeChoice.h"
#include "light_bounds.h"

namespace tl::binning {

namespace {
constexpr std::array<std::string_view, 2> VARIANT_NAMES = {"thesis", "fast"};
// Below this many lights the fast variant runs on the calling thread only: waking the pool
// costs more than binning them.
constexpr size_t PARALLEL_MIN_LIGHTS = 256;
// Fast Drop on plain rects: chunks of the bounds pass, one per thread at least, at most four,
// of this many lights or more.
constexpr size_t CHUNK_LIGHTS = 1024;
constexpr uint32_t CHUNKS_PER_THREAD = 4;
// Fast Drop: tile rows per band, 4 or 8 (a band's hot list lines stay in L1/L2;
// which is faster depends on the frame: ModeChoice.h, bandRowsSetting()).
constexpr uint32_t BAND_ROWS = 8;   // the most
constexpr uint32_t MODE_ALL_THREADS = 1, MODE_TALL_BANDS = 2;   // ModeChoice's mode bits
constexpr int SPIN_ITERATIONS = 1024;  // ~50 us of pause before sleeping on the futex

inline void cpuRelax()
{
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#else
    std::this_thread::yield();
#endif
}

// Spin a little (the next phase is usually microseconds away), then sleep on the futex.
inline void waitWhileEqual(const std::atomic<uint32_t>& a, uint32_t old)
{
    for (int i = 0; i < SPIN_ITERATIONS; ++i) {
        if (a.load(std::memory_order_acquire) != old) return;
        cpuRelax();
    }
    while (a.load(std::memory_order_acquire) == old) a.wait(old, std::memory_order_acquire);
}
}  // namespace

std::string_view toString(CpuTilerVariant v) { return VARIANT_NAMES[size_t(v)]; }

std::optional<CpuTilerVariant> parseCpuTilerVariant(std::string_view s)
{
    for (size_t i = 0; i < VARIANT_NAMES.size(); ++i)
        if (VARIANT_NAMES[i] == s) return CpuTilerVariant(i);
    return std::nullopt;
}

std::span<const std::string_view> cpuTilerVariantNames() { return VARIANT_NAMES; }

// ---- 1 Worker pool ----------------------------------------------------------------------
// `size` participants: the caller is participant 0, size-1 threads live as long as the pool.
// runOpen(fn) calls fn(0) on the caller at once and fn(tid) on each worker that wakes while
// the caller is still inside fn; it returns once the caller's fn has returned and no worker is
// inside fn any more. fn must therefore not count on any worker: its work is claimed from
// shared counters (see Phases), never split by tid. (A worker asleep on the futex takes tens
// of microseconds to wake -- on the 2-core VM of docs/RESULTS.md about 60 us, as long as a
// whole frame's binning at a few thousand lights: a pool whose jobs wait for every worker,
// as this one's did until session 8, makes each frame wait for that.)
//   State word: bits 0-7 workers inside the current job, bit 8 the job open to them, bits 9-31
//   the job's generation (a worker enters each generation at most once).
class WorkerPool {
public:
    explicit WorkerPool(int size) : mSize(size)
    {
        assert(size >= 1 && size <= int(COUNT_MASK));
        for (int t = 1; t < size; ++t) mThreads.emplace_back([this, t] { workerLoop(t); });
    }
    ~WorkerPool()
    {
        mStop.store(true, std::memory_order_release);
        mState.fetch_add(1u << GEN_SHIFT, std::memory_order_acq_rel);
        mState.notify_all();
        for (std::thread& t : mThreads) t.join();
    }
    int size() const { return mSize; }

    template <class F> void runOpen(F& fn)
    {
        mFn = [](void* ctx, int tid) { (*static_cast<F*>(ctx))(tid); };
        mCtx = &fn;
        mGen = (mGen + 1) & (~0u >> GEN_SHIFT);
        if (mGen == 0) mGen = 1;   // (0: the generation a new worker has "seen")
        mState.store(mGen << GEN_SHIFT | OPEN, std::memory_order_release);
        mState.notify_all();
        mFn(mCtx, 0);
        uint32_t st = mState.fetch_and(~OPEN, std::memory_order_acq_rel) & ~OPEN;   // no one enters now
        while ((st & COUNT_MASK) != 0) {
            waitWhileEqual(mState, st);
            st = mState.load(std::memory_order_acquire);
        }
    }

private:
    static constexpr uint32_t COUNT_MASK = 0xffu, OPEN = 0x100u, GEN_SHIFT = 9;

    void workerLoop(int tid)
    {
        uint32_t last = 0;   // the last generation this worker entered or found closed
        for (;;) {
            uint32_t st = mState.load(std::memory_order_acquire);
            if (mStop.load(std::memory_order_acquire)) return;
            const uint32_t gen = st >> GEN_SHIFT;
            if (gen == last) {
                waitWhileEqual(mState, st);
                continue;
            }
            if (!(st & OPEN)) {   // done before this worker woke
                last = gen;
                continue;
            }
            if (!mState.compare_exchange_weak(st, st + 1, std::memory_order_acq_rel, std::memory_order_acquire))
                continue;
            last = gen;
            mFn(mCtx, tid);
            mState.fetch_sub(1, std::memory_order_acq_rel);
            mState.notify_all();
        }
    }

    int mSize;
    std::vector<std::thread> mThreads;
    void (*mFn)(void*, int) = nullptr;
    void* mCtx = nullptr;
    uint32_t mGen = 0;   // (the caller's)
    std::atomic<uint32_t> mState{0};
    std::atomic<bool> mStop{false};
};

// The phases of a runOpen region, each a set of tasks claimed from a counter by whoever is
// there (the caller alone, until a worker wakes). The thread that completes a phase's last task
// runs the step between it and the next phase (`between`), then opens the next; a thread
// reaching a phase waits until it is open, and only then asks how many tasks it has (`tasks()`:
// a step may have just decided it). reset() once per region, before it starts.
class Phases {
public:
    static constexpr uint32_t MAX = 4;
    void reset()
    {
        mOpen.store(0, std::memory_order_relaxed);
        for (Counters& c : mPhase) c.claimed.store(0, std::memory_order_relaxed), c.done.store(0, std::memory_order_relaxed);
    }
    void waitOpen(uint32_t phase) const
    {
        for (uint32_t o; (o = mOpen.load(std::memory_order_acquire)) < phase;) waitWhileEqual(mOpen, o);
    }
    template <class Count, class Task, class Between>
    void run(uint32_t phase, Count&& taskCount, Task&& task, Between&& between)
    {
        assert(phase < MAX);
        waitOpen(phase);
        const uint32_t tasks = taskCount();
        Counters& c = mPhase[phase];
        if (tasks == 0) {   // the first thread here takes the step
            if (c.claimed.fetch_add(1, std::memory_order_relaxed) == 0) open(phase, between);
            return;
        }
        // (the tasks a thread did are counted once it finds none left: one more atomic per
        // thread and phase, not per task; whoever brings the count to `tasks` takes the step)
        uint32_t mine = 0;
        for (uint32_t t; (t = c.claimed.fetch_add(1, std::memory_order_relaxed)) < tasks; ++mine) task(t);
        if (mine && c.done.fetch_add(mine, std::memory_order_acq_rel) + mine == tasks) open(phase, between);
    }

private:
    template <class Between> void open(uint32_t phase, Between& between)
    {
        between();
        mOpen.store(phase + 1, std::memory_order_release);
        mOpen.notify_all();
    }
    struct alignas(64) Counters {   // (a line each: threads claiming do not disturb those waiting)
        std::atomic<uint32_t> claimed{0}, done{0};
    };
    alignas(64) std::atomic<uint32_t> mOpen{0};
    std::array<Counters, MAX> mPhase{};
};

namespace {

// ---- 2 Per-light records and per-row spans ----------------------------------------------
struct FrameCtx {
    ViewSetup view;
    TileGrid grid;
    BoundsMethod method = BoundsMethod::Sphere;
    bool refine = false;   // refineRows && method == Sphere
    uint32_t depth = 1;
    const glm::vec2* tileDepth = nullptr;   // Importance: per tile [zmin, zmax] view distance, or none
    const float* lightPower = nullptr;      // Importance: per light, or none (all 1)
    std::array<glm::vec4, 6> worldPlanes;  // unit normals, inside when dot(n, p) + w >= 0
    // refine: tl_screenLineSlope (k, q) of row boundary j (y = min(jS, H)), as arrays (4- / 8-line
    // vector loads), 7 padding lines past the last (k 0, q 1)
    const float* lineK = nullptr;
    const float* lineQ = nullptr;
    const float* lineInvQ = nullptr;   // 1 / q and nearZ * q, as tl_sphereSpanOnLine computes them
    const float* lineBMin = nullptr;
    float tileInv = 0.0f;                  // 1 / tile size where that is a power of two, else 0
    detail::SphereFrame sf;                // Sphere method: planes, view, proj terms (SphereSoa.h)
};

struct LightRec {          // 64 bytes: one visible light that touches at least one tile
    glm::vec4 rect;        // pixel rect, clipped
    glm::vec4 ext;         // tl_sphereExtremesX (only when refining)
    glm::vec3 center;      // view space
    float radius;
    float weight;          // r / max(|c|, near) * power: the light's half of the importance
    uint32_t id;
    int16_t tx0, ty0, tx1, ty1;
};

struct TileRect {          // 12 bytes: a visible light's tile rect (fast Drop, plain rects)
    uint32_t id;
    int16_t tx0, ty0, tx1, ty1;
};

struct RowEntry {         // 8 bytes: one light's tile span in one row (fast, Drop / Unbounded)
    uint32_t id;
    int16_t tx0, tx1;      // empty when tx0 > tx1
};

struct RowSpan {
    float x0, x1;          // pixels
    int tx0, tx1;          // tiles, empty when tx0 > tx1
};

enum class RecResult { Culled, Offscreen, Tiles };

// Which lights rowSpan refines: tile rects of 3+ x 3+ tiles (below that it buys little).
inline bool refinesRows(int tx0, int ty0, int tx1, int ty1) { return ty1 - ty0 >= 2 && tx1 - tx0 >= 2; }

// Pixel rect of a visible sphere: the closed form (clipped) when it is fully beyond the near
// plane, else the exact near-clipped projection.
inline glm::vec4 sphereRectFinish(detail::SphereStatus st, const glm::vec3& c, float r, const glm::vec4& rect,
                                  const FrameCtx& f)
{
    return st == detail::SphereSimple ? gpu::tl_clipRectToViewport(rect, f.view.viewport)
                                      : gpu::tl_boundsSphereUnculled(c, r, f.view.proj, f.view.viewport);
}

inline RecResult computeRec(uint32_t id, const glm::vec4& light, const FrameCtx& f, LightRec& out)
{
    const glm::vec3 world(light);
    const float r = light.w;
    glm::vec3 c;
    glm::vec4 rect;
    if (f.method == BoundsMethod::Sphere) {
        // Cull + view transform + closed-form rect, the very maths of the fast variant's SoA pass.
        const detail::SphereStatus st = detail::sphereScalar(f.sf, light, c, rect);
        if (st == detail::SphereCulled) return RecResult::Culled;
        rect = sphereRectFinish(st, c, r, rect, f);
    } else {
        // Cull in world space with planes normalized once per frame (tl_sphereInFrustum's test).
        for (const glm::vec4& p : f.worldPlanes)
            if (p.x * world.x + p.y * world.y + p.z * world.z + p.w < -r) return RecResult::Culled;
        c = glm::vec3(f.view.view * glm::vec4(world, 1.0f));
        rect = f.method == BoundsMethod::AabbCorners
                   ? gpu::tl_boundsAabbCorners(world, r, f.view.viewProj, f.view.viewport)
                   : gpu::tl_boundsNaiveCorners(world, r, f.view.viewProj, f.view.viewport);
    }
    const glm::ivec4 t = gpu::tl_pixelRectToTiles(rect, f.grid.tileSize, f.grid.tilesX, f.grid.tilesY);
    if (t.x > t.z) return RecResult::Offscreen;
    out.rect = rect;
    out.center = c;
    out.radius = r;
    out.weight = r / std::max(glm::length(c), f.view.nearZ);
    if (f.lightPower) out.weight *= f.lightPower[id];
    out.id = id;
    out.tx0 = int16_t(t.x);
    out.ty0 = int16_t(t.y);
    out.tx1 = int16_t(t.z);
    out.ty1 = int16_t(t.w);
    if (f.refine && refinesRows(t.x, t.y, t.z, t.w))
        out.ext = gpu::tl_sphereExtremesX(c, r, f.view.proj, f.view.viewport);
    return RecResult::Tiles;
}

// The light's x span inside tile row ty. Without refinement (or for lights under 3 x 3 tiles,
// where it buys little): the rect. With: the exact span of
// the near-clipped sphere inside the row band (tl_sphereRowSpan's reasoning, one line per side:
// the band edge nearer the side's extreme), intersected with the rect; a numerically empty
// refined span falls back to the rect (conservative).
// A light's spans on the tile-row boundary lines it needed last, one slot per line parity: rows
// in ascending order use line ty or ty + 1, so a new line only replaces one two rows back, and
// each line is computed once per light instead of once per row that uses it (the same function
// on the same inputs, so the same spans).
struct LineSpanCache {
    uint32_t line[2] = {UINT32_MAX, UINT32_MAX};
    glm::vec2 span[2];
};

inline glm::vec2 spanOnLine(const LightRec& l, uint32_t line, const FrameCtx& f, LineSpanCache* cache)
{
    if (cache && cache->line[line & 1u] == line) return cache->span[line & 1u];
    const glm::vec2 v = gpu::tl_sphereSpanOnLine(l.center, l.radius, glm::vec2(f.lineK[line], f.lineQ[line]), f.view.nearZ,
                                                 f.view.proj, f.view.viewport);
    if (cache) cache->line[line & 1u] = line, cache->span[line & 1u] = v;
    return v;
}

// tl_pixelSpanToTiles(x0, x1, tile size, tilesX), without its floor / ceil calls and divisions for
// the spans rowSpan makes (inside the clipped rect: 0 <= x0, x1 <= width): there floor is
// truncation, ceil(q) - 1 is trunc(q) - (trunc(q) == q), and dividing by a power-of-two tile size
// is multiplying by its reciprocal (the same correctly rounded quotient). Other inputs: the call.
inline glm::ivec2 pixelSpanToTiles(float x0, float x1, const FrameCtx& f)
{
    const TileGrid& g = f.grid;
    if (!(x0 >= 0.0f && x0 <= x1 && x1 <= float(g.width))) return gpu::tl_pixelSpanToTiles(x0, x1, g.tileSize, g.tilesX);
    const float q0 = f.tileInv > 0.0f ? x0 * f.tileInv : x0 / float(g.tileSize);
    const float q1 = f.tileInv > 0.0f ? x1 * f.tileInv : x1 / float(g.tileSize);
    const int lo = int(q0), t1 = int(q1);
    const int hi = t1 - int(float(t1) == q1), last = int(g.tilesX) - 1;
    if (hi < 0 || lo > last || lo > hi) return glm::ivec2(1, 0);
    return glm::ivec2(lo, std::min(hi, last));
}

// (lineSpan(line): the light's span on boundary line `line`, spanOnLine's value however it is found)
template <class LineSpan> inline RowSpan rowSpanWith(const LightRec& l, uint32_t ty, const FrameCtx& f, LineSpan&& lineSpan)
{
    if (!f.refine || !refinesRows(l.tx0, l.ty0, l.tx1, l.ty1)) return {l.rect.x, l.rect.z, l.tx0, l.tx1};
    glm::vec2 s(l.rect.x, l.rect.z);
    {
        const TileGrid& g = f.grid;
        const float y0 = float(ty * g.tileSize);
        const float y1 = float(std::min((ty + 1) * g.tileSize, g.height));
        const uint32_t lineLo = l.ext.y < y0 ? ty : ty + 1, lineHi = l.ext.w < y0 ? ty : ty + 1;
        const bool loInside = l.ext.y >= y0 && l.ext.y <= y1, hiInside = l.ext.w >= y0 && l.ext.w <= y1;
        glm::vec2 a(0.0f), b(0.0f);
        if (!loInside) a = lineSpan(lineLo);
        if (!hiInside) b = (!loInside && lineHi == lineLo) ? a : lineSpan(lineHi);
        glm::vec2 rs(loInside ? l.ext.x : a.x, hiInside ? l.ext.z : b.y);
        rs.x = std::max(rs.x, s.x);
        rs.y = std::min(rs.y, s.y);
        if (rs.x <= rs.y) s = rs;
    }
    const glm::ivec2 t = pixelSpanToTiles(s.x, s.y, f);
    return {s.x, s.y, std::max(t.x, int(l.tx0)), std::min(t.y, int(l.tx1))};
}

inline RowSpan rowSpan(const LightRec& l, uint32_t ty, const FrameCtx& f, LineSpanCache* cache = nullptr)
{
    return rowSpanWith(l, ty, f, [&](uint32_t line) { return spanOnLine(l, line, f, cache); });
}

// With the tiles' depth ranges (bin()'s tileDepth, e.g. last frame's opaque depth): a light whose
// view-depth interval (padded as the GPU's depth test) misses the tile's range scores 0, so where
// the tile overflows the lights that reach its surfaces are kept first (it is still kept if there
// is room: a stale range only reorders).
inline float tileImportance(const LightRec& l, const RowSpan& s, uint32_t tx, uint32_t ty, const FrameCtx& f)
{
    const TileGrid& g = f.grid;
    const glm::vec4 t = g.tilePixelRect(tx, ty);
    const float ox = std::max(0.0f, std::min(s.x1, t.z) - std::max(s.x0, t.x)) / (t.z - t.x);
    const float oy = std::max(0.0f, std::min(l.rect.w, t.w) - std::max(l.rect.y, t.y)) / (t.w - t.y);
    float reach = 1.0f;
    if (f.tileDepth) {
        const glm::vec2 z = f.tileDepth[g.index(tx, ty)];
        const float d = -l.center.z, pad = TILE_DEPTH_PAD * (std::fabs(d) + l.radius);
        reach = (z.x > z.y || d + l.radius + pad < z.x || d - l.radius - pad > z.y) ? 0.0f : 1.0f;
    }
    return ox * oy * l.weight * reach;
}

// ---- 3 Selection (Importance) -----------------------------------------------------------
struct Candidate {
    uint32_t id;
    float importance;
};

// Keeps the `depth` best of c[0..n) (importance desc, then id asc), writes them to `out` in
// ascending id. Returns the number kept.
inline uint32_t selectTop(Candidate* c, uint32_t n, uint32_t depth, uint32_t* out)
{
    if (n > depth) {
        std::nth_element(c, c + depth, c + n, [](const Candidate& a, const Candidate& b) {
            return a.importance > b.importance || (a.importance == b.importance && a.id < b.id);
        });
        std::sort(c, c + depth, [](const Candidate& a, const Candidate& b) { return a.id < b.id; });
        n = depth;
    }
    for (uint32_t i = 0; i < n; ++i) out[i] = c[i].id;
    return n;
}

// One tile row's candidates: their sum, the sum of min(candidates, depth) (the ids it keeps) and
// whether any tile has more than depth.
struct RowStats {
    uint64_t ids = 0, kept = 0;
    bool saturates = false;
};

// Per-thread scratch, grown on demand and kept across frames.
struct Scratch {
    std::vector<uint32_t> next;      // union-find "next non-full tile" of a row
    std::vector<int32_t> diff;       // difference array of candidate counts in a row
    std::vector<uint32_t> cnt, off, cur;
    std::vector<RowSpan> spans;
    std::vector<Candidate> cand;
    // Drop on plain rects (binFastRects): countBand's 2D difference grid; fillBandSaturated: per
    // band row, next non-full tile; rows with a non-full tile; full tiles. cur: list cursors of a
    // row (sweepBand).
    std::vector<int32_t> bandDiff, coarseDiff;   // coarseDiff: countBand's per-segment check
    std::vector<uint32_t> bandHist;  // rectsChunk: 4 interleaved per-band difference arrays
    std::vector<uint32_t> bandNext, rowNext, rowFull;
    // The vector row sweep's input (ids ascending; padded to whole steps with lights that cover
    // nothing): a band's rects (sweepBand, fillBandSaturated, fillBandDirect); seg*: the lights
    // one segment gathered from it (segY*: a direct band's); dir*: of those, a direct band's
    // lights covering one of its rows.
    std::vector<uint32_t> swId, segId, dirId;
    std::vector<int32_t> swX0, swX1, swY0, swY1, segX0, segX1, segY0, segY1, dirX0, dirX1;
    // refineChunk: one light's spans on its rows' boundary lines (x0, x1; whole 4-lane steps)
    std::vector<float> lnX0, lnX1;
    alignas(64) char pad[64];        // keep neighbouring threads' scratch headers apart
};

template <class T> inline void growTo(std::vector<T>& v, size_t n)
{
    if (v.size() < n) v.resize(n);
}

inline uint32_t findNonFull(uint32_t* next, uint32_t x)
{
    while (next[x] != x) {
        next[x] = next[next[x]];
        x = next[x];
    }
    return x;
}

// Drop, one light over tiles [x0, x1] of one row: stores its id into each tile that has room, in
// the tile's next slot (tile x's list starts at idx + off[x]). Walks x linearly while tiles have
// room (no load on the loop-carried path) and jumps over runs of full tiles with the union-find
// `next`; a tile that fills is linked past and reported to onFull().
template <class OnFull>
inline void dropIntoRow(uint32_t id, uint32_t x0, uint32_t x1, uint32_t depth, uint32_t* next, uint32_t* cnt,
                        uint32_t* idx, const uint32_t* off, OnFull&& onFull)
{
    for (uint32_t x = findNonFull(next, x0); x <= x1;) {
        const uint32_t c = cnt[x];
        if (c >= depth) {
            x = findNonFull(next, x);
            continue;
        }
        uint32_t* slot = idx + off[x] + c;
        *slot = id;
        // The tile's next cache line: fetched for writing before the store needs it, so line
        // misses do not stall the store buffer (the lists far exceed L2).
        if ((reinterpret_cast<uintptr_t>(slot) & 63) == 0) __builtin_prefetch(slot + 16, 1, 3);
        cnt[x] = c + 1;
        if (c + 1 == depth) {
            next[x] = x + 1;
            onFull();
        }
        ++x;
    }
}

// Appends id to the lists of tiles x0..x1 of a row whose list cursors are cur[] (positions in
// idx), no tile full. Four tiles per SSE step: one load / add / store of their cursors instead of
// four read-modify-writes (the store port is this loop's limit).
inline void appendSpan(uint32_t* __restrict idx, uint32_t* __restrict cur, uint32_t id, int x0, int x1)
{
    int x = x0;
#if defined(__SSE2__)
    const __m128i one = _mm_set1_epi32(1);
    for (; x + 3 <= x1; x += 4) {
        __m128i* p = reinterpret_cast<__m128i*>(cur + x);
        const __m128i c = _mm_loadu_si128(p);
        _mm_storeu_si128(p, _mm_add_epi32(c, one));
        const uint64_t lo = uint64_t(_mm_cvtsi128_si64(c)), hi = uint64_t(_mm_cvtsi128_si64(_mm_unpackhi_epi64(c, c)));
        idx[uint32_t(lo)] = id;
        idx[uint32_t(lo >> 32)] = id;
        idx[uint32_t(hi)] = id;
        idx[uint32_t(hi >> 32)] = id;
    }
#endif
    for (; x <= x1; ++x) idx[cur[x]++] = id;
}

// The vector row sweep (x86-64 with AVX-512F, or AVX2 at 8 lights per step, chosen at run time):
// a row's lists tile by tile instead of light by light. For each tile, the row's lights (ascending
// id) are tested 16 (8) per step against the tile and the ids of those covering it are
// compressed, in order, and stored
// with a mask straight into the tile's list: sequential writes, no branch per light, no list
// cursors (appendSpan's overlapping cursor loads and stores stall store forwarding), and a tile
// stops at `depth` ids, which are then the first `depth` in id order: Drop's first come, first
// kept, without the light-major walk over saturated rows. Optionally the row is first cut into
// segments of ROW_SWEEP_SEGMENT tiles and each segment's lights compressed out, so a tile tests
// only the lights overlapping its segment. planRowSweep picks per row whichever of appending,
// walking, the whole-row sweep and the segmented sweep its cost model says is cheapest; the
// lists are the same whichever runs.
constexpr uint32_t ROW_SWEEP_LANES = 16, ROW_SWEEP_SEGMENT = 16;
constexpr uint32_t APPEND_STEP = 4;   // fillBandDirectAppend: tiles per step of a span
constexpr uint32_t ROW_SWEEP_CHUNK = 1024;   // segment gathers: input lights per round (whole steps)
std::atomic<int> gRowSweep{-1};  // -1: not decided yet; 0: off; 1: on
std::atomic<int> gAvx2{-1};      // the AVX2 paths, as gRowSweep

// Whether a vector path is on: decided once (the CPU supports it and the environment variable
// `env` is not "0"), until setVectorRowSweep decides again.
[[maybe_unused]] bool vectorPathEnabled(std::atomic<int>& state, const char* env, bool (*supported)())
{
    int v = state.load(std::memory_order_relaxed);
    if (v >= 0) return v == 1;
    const char* e = std::getenv(env);
    v = !(e && std::strcmp(e, "0") == 0) && supported() ? 1 : 0;
    state.store(v, std::memory_order_relaxed);
    return v == 1;
}

bool rowSweepEnabled()
{
#if defined(TL_ROW_SWEEP_AVX512)
    return vectorPathEnabled(gRowSweep, "TILELAB_CPU_AVX512", [] { return bool(__builtin_cpu_supports("avx512f")); });
#else
    return false;
#endif
}

// The AVX2 paths, used where AVX-512's are not (the CPU has AVX2, TILELAB_CPU_AVX2 is not 0 and
// setVectorRowSweep allows vector paths): the same lists, only the time differs.
bool avx2Enabled()
{
#if defined(TL_ROW_SWEEP_AVX512)
    return vectorPathEnabled(gAvx2, "TILELAB_CPU_AVX2", [] { return bool(__builtin_cpu_supports("avx2")); });
#else
    return false;
#endif
}

// planFill may cut a heavy direct band into row pieces; TILELAB_CPU_SPLIT_BANDS=0 turns that
// off (the lists are the same either way: for benchmarks on machines with many cores).
bool splitBandsEnabled()
{
    static const bool on = [] {
        const char* env = std::getenv("TILELAB_CPU_SPLIT_BANDS");
        return !(env && std::strcmp(env, "0") == 0);
    }();
    return on;
}

// How one row's lists get built. segment: 0 = not by the sweep (the caller appends or walks);
// n or more = every tile tests all the input's lights; else the segment width.
struct RowPlan {
    uint32_t segment = 0;
};

// The cost model, in rough cycles (measured on the 2-core AVX-512 VM of docs/RESULTS.md):
// appendSpan 4 per id, the saturated walk 10 per id it keeps, a sweep step (16 lights against
// one tile) 5, a segment-gather step (16 lights against a segment, three compressed stores) 10.
// A row of n tiles whose candidate counts are cand[], covered by m of the `scanned` input
// lights, lists capped at `depth`.
inline RowPlan planRowSweep(uint32_t n, uint32_t m, uint32_t scanned, const uint32_t* cand, uint32_t depth,
                            const RowStats& row)
{
    RowPlan plan;
    const bool wide = rowSweepEnabled();
    if ((!wide && !avx2Enabled()) || m == 0) return plan;
    // (AVX2: the same costs per step of 8 lights; on the 2-core AVX2 VM of session 13 the
    // saturated rows sweep whatever the step costs between 3 and 12.)
    const uint64_t lanes = wide ? ROW_SWEEP_LANES : 8, step = 5, gather = 10;
    auto steps = [lanes](uint64_t lights) { return (lights + lanes - 1) / lanes; };
    const uint64_t segments = (n + ROW_SWEEP_SEGMENT - 1) / ROW_SWEEP_SEGMENT;
    const uint64_t perSegment = (row.ids + uint64_t(m) * (ROW_SWEEP_SEGMENT - 1)) / (ROW_SWEEP_SEGMENT * segments);
    uint64_t whole = step * n * steps(scanned), segmented = segments * steps(scanned) * gather + step * n * steps(perSegment);
    if (row.saturates) {
        // A tile with c > depth candidates stops after about depth / c of the lights it scans;
        // a segment gathers until its emptiest tile is full.
        whole = segmented = 0;
        for (uint32_t x0 = 0; x0 < n; x0 += ROW_SWEEP_SEGMENT) {
            uint64_t least = UINT64_MAX;
            for (uint32_t x = x0; x < std::min(n, x0 + ROW_SWEEP_SEGMENT); ++x) {
                const uint64_t c = cand[x];
                least = std::min(least, c);
                whole += step * steps(c > depth ? uint64_t(scanned) * depth / c : scanned);
                segmented += step * steps(c > depth ? perSegment * depth / c : perSegment);
            }
            const uint64_t gathered = least > depth ? std::min<uint64_t>(scanned, scanned * depth / least + ROW_SWEEP_CHUNK) : scanned;
            segmented += steps(gathered) * gather;
        }
    }
    const uint64_t other = row.saturates ? 10 * row.kept : 4 * row.ids;
    if (std::min(whole, segmented) < other) plan.segment = whole <= segmented ? n : ROW_SWEEP_SEGMENT;
    return plan;
}

inline void reserveSweep(Scratch& s, uint32_t lights)
{
    const size_t n = size_t(lights) + ROW_SWEEP_LANES;   // padding, or a whole step past the end
    for (auto* v : {&s.swX0, &s.swX1, &s.segX0, &s.segX1}) growTo(*v, n);
    growTo(s.swId, n);
    growTo(s.segId, n);
}
inline void padSweep(uint32_t* id, int32_t* x0, int32_t* x1, uint32_t m)
{
    for (uint32_t e = m; e % ROW_SWEEP_LANES; ++e) {
        id[e] = 0;
        x0[e] = INT32_MAX;
        x1[e] = -1;
    }
}
#if defined(TL_ROW_SWEEP_AVX512)
static_assert(sizeof(TileRect) == 12 && offsetof(TileRect, tx0) == 4 && offsetof(TileRect, tx1) == 8);
// Rects [0, e1) with e1 a multiple of 16, 16 per step: three loads of 48 dwords (id, tx0|ty0,
// tx1|ty1 per rect), each field gathered by two two-source permutes, the 16-bit halves
// sign-extended by shifts.
__attribute__((target("avx512f"))) void bandSweepInputAvx512(Scratch& s, const TileRect* br, uint32_t e1)
{
    alignas(64) int32_t first[3][16], second[3][16];
    for (int f = 0; f < 3; ++f)
        for (int k = 0; k < 16; ++k) {
            const int d = 3 * k + f;            // the dword lane k wants
            first[f][k] = d & 31;               // from (dwords 0-15, 16-31)
            second[f][k] = d < 32 ? k : 16 + (d - 32);   // keep it, or take it from dwords 32-47
        }
    __m512i i1[3], i2[3];
    for (int f = 0; f < 3; ++f) {
        i1[f] = _mm512_load_si512(first[f]);
        i2[f] = _mm512_load_si512(second[f]);
    }
    const int32_t* src = reinterpret_cast<const int32_t*>(br);
    for (uint32_t e = 0; e < e1; e += 16) {
        const __m512i a = _mm512_loadu_si512(src + 3 * e), b = _mm512_loadu_si512(src + 3 * e + 16),
                      c = _mm512_loadu_si512(src + 3 * e + 32);
        __m512i v[3];
        for (int f = 0; f < 3; ++f) v[f] = _mm512_permutex2var_epi32(_mm512_permutex2var_epi32(a, i1[f], b), i2[f], c);
        // (the maskz forms: the plain shift intrinsics trip GCC 12's -Wmaybe-uninitialized)
        const __mmask16 all = 0xffff;
        _mm512_storeu_si512(s.swId.data() + e, v[0]);
        _mm512_storeu_si512(s.swX0.data() + e, _mm512_maskz_srai_epi32(all, _mm512_maskz_slli_epi32(all, v[1], 16), 16));
        _mm512_storeu_si512(s.swY0.data() + e, _mm512_maskz_srai_epi32(all, v[1], 16));
        _mm512_storeu_si512(s.swX1.data() + e, _mm512_maskz_srai_epi32(all, _mm512_maskz_slli_epi32(all, v[2], 16), 16));
        _mm512_storeu_si512(s.swY1.data() + e, _mm512_maskz_srai_epi32(all, v[2], 16));
    }
}
#endif

#if defined(TL_ROW_SWEEP_AVX512)
// As bandSweepInputAvx512, 8 rects per step on AVX2: field f of rect k is dword 3k + f of the
// step's 24, taken from the three loads by one index vector ((3k + f) mod 8) and two blends.
__attribute__((target("avx2"))) void bandSweepInputAvx2(Scratch& s, const TileRect* br, uint32_t e1)
{
    const __m256i i0 = _mm256_setr_epi32(0, 3, 6, 1, 4, 7, 2, 5), i1 = _mm256_setr_epi32(1, 4, 7, 2, 5, 0, 3, 6),
                  i2 = _mm256_setr_epi32(2, 5, 0, 3, 6, 1, 4, 7);
    const int32_t* src = reinterpret_cast<const int32_t*>(br);
#define TL_LO16(v) _mm256_srai_epi32(_mm256_slli_epi32(v, 16), 16)
    for (uint32_t e = 0; e < e1; e += 8) {
        const __m256i a = _mm256_loadu_si256((const __m256i*)(src + 3 * e)), b = _mm256_loadu_si256((const __m256i*)(src + 3 * e + 8)),
                      c = _mm256_loadu_si256((const __m256i*)(src + 3 * e + 16));
        // (lanes from b / c: f = 0: 3-5 / 6-7; f = 1: 3-4 / 5-7; f = 2: 2-4 / 5-7)
        const __m256i id = _mm256_blend_epi32(
            _mm256_blend_epi32(_mm256_permutevar8x32_epi32(a, i0), _mm256_permutevar8x32_epi32(b, i0), 0x38),
            _mm256_permutevar8x32_epi32(c, i0), 0xC0);
        const __m256i v1 = _mm256_blend_epi32(
            _mm256_blend_epi32(_mm256_permutevar8x32_epi32(a, i1), _mm256_permutevar8x32_epi32(b, i1), 0x18),
            _mm256_permutevar8x32_epi32(c, i1), 0xE0);
        const __m256i v2 = _mm256_blend_epi32(
            _mm256_blend_epi32(_mm256_permutevar8x32_epi32(a, i2), _mm256_permutevar8x32_epi32(b, i2), 0x1C),
            _mm256_permutevar8x32_epi32(c, i2), 0xE0);
        _mm256_storeu_si256((__m256i*)(s.swId.data() + e), id);
        _mm256_storeu_si256((__m256i*)(s.swX0.data() + e), TL_LO16(v1));
        _mm256_storeu_si256((__m256i*)(s.swY0.data() + e), _mm256_srai_epi32(v1, 16));
        _mm256_storeu_si256((__m256i*)(s.swX1.data() + e), TL_LO16(v2));
        _mm256_storeu_si256((__m256i*)(s.swY1.data() + e), _mm256_srai_epi32(v2, 16));
    }
#undef TL_LO16
}
#endif

// A band's rects as the sweep input (rows tested per light).
inline void bandSweepInput(Scratch& s, const TileRect* br, uint32_t ne)
{
    reserveSweep(s, ne);
    growTo(s.swY0, size_t(ne) + ROW_SWEEP_LANES);
    growTo(s.swY1, size_t(ne) + ROW_SWEEP_LANES);
    uint32_t e = 0;
#if defined(TL_ROW_SWEEP_AVX512)
    if (rowSweepEnabled()) {
        e = ne & ~(ROW_SWEEP_LANES - 1);
        bandSweepInputAvx512(s, br, e);
    } else {   // (the sweep runs on AVX2)
        e = ne & ~7u;
        bandSweepInputAvx2(s, br, e);
    }
#endif
    for (; e < ne; ++e) {
        s.swId[e] = br[e].id;
        s.swX0[e] = br[e].tx0;
        s.swX1[e] = br[e].tx1;
        s.swY0[e] = br[e].ty0;
        s.swY1[e] = br[e].ty1;
    }
    padSweep(s.swId.data(), s.swX0.data(), s.swX1.data(), ne);
    for (uint32_t e = ne; e % ROW_SWEEP_LANES; ++e) s.swY0[e] = INT32_MAX, s.swY1[e] = -1;
}

// AVX2 has no compress: lane k of mask m's compressed vector comes from lane (gCompress8[m] >>
// 4k) & 7, the set lanes in order. And the TileRects of 8 lanes (24 dwords, dword 3k + f =
// field f of lane k) from the compressed id / lo / hi vectors: three permutes and two blends per
// 8 dwords.
struct Compress8 {
    uint32_t nibbles[256];
    alignas(32) int32_t perm[3][8], fromLo[3][8], fromHi[3][8];
    Compress8()
    {
        for (uint32_t m = 0; m < 256; ++m) {
            uint32_t v = 0, k = 0;
            for (uint32_t lane = 0; lane < 8; ++lane)
                if (m >> lane & 1u) v |= lane << (4 * k++);
            nibbles[m] = v;
        }
        for (int q = 0; q < 3; ++q)
            for (int j = 0; j < 8; ++j) {
                const int d = 8 * q + j;
                perm[q][j] = d / 3;
                fromLo[q][j] = d % 3 == 1 ? -1 : 0;
                fromHi[q][j] = d % 3 == 2 ? -1 : 0;
            }
    }
};
const Compress8 gCompress8;

#if defined(TL_ROW_SWEEP_AVX512)
// Tiles [x0, x1) of row y, each tested against lights [0, m) of (id, lo, hi) (and, RowTest, the
// rows [ylo, yhi]; padded to whole steps), appending to the count[x] ids it has (lights of
// earlier calls had lower ids), keeping at most `depth` per tile. Returns the tiles not full.
// Running (a direct band, see countBand: every tile starts empty and gets all its lights in this
// one call, no list reaches depth): tile x's list starts where tile x-1's ended, at `pos`, and
// offset[x] is written; steps are stored whole while they end before `end` (the row's extent:
// the slots past a tile's count are later tiles', written after), masked after -- the masked
// stores made the courtyard 2000's frame ~9 % slower on session 18's AVX-512 VM.
template <bool RowTest, bool Running>
__attribute__((target("avx512f,popcnt"))) inline uint32_t
sweepTilesAvx512(uint32_t x0, uint32_t x1, int32_t y, const uint32_t* id, const int32_t* lo, const int32_t* hi,
                 const int32_t* ylo, const int32_t* yhi, uint32_t m, uint32_t depth,
                 std::conditional_t<Running, uint32_t*, const uint32_t*> offset, uint32_t* count, uint32_t* idx,
                 uint32_t& pos, uint32_t end = 0)
{
#define TL_PUT(at, p, w)                                                                                       \
    do {                                                                                                       \
        if ((at) + ROW_SWEEP_LANES <= end) _mm512_storeu_si512(idx + (at), (w));                               \
        else _mm512_mask_storeu_epi32(idx + (at), __mmask16((1u << (p)) - 1u), (w));                           \
    } while (0)
    const __m512i vy = _mm512_set1_epi32(y);
#define TL_COVERS(c, vx)                                                                                       \
    (__mmask16(_mm512_cmple_epi32_mask(_mm512_loadu_si512(lo + (c)), vx) &                                     \
               _mm512_cmpge_epi32_mask(_mm512_loadu_si512(hi + (c)), vx)) &                                    \
     (RowTest ? __mmask16(_mm512_cmple_epi32_mask(_mm512_loadu_si512(ylo + (c)), vy) &                          \
                          _mm512_cmpge_epi32_mask(_mm512_loadu_si512(yhi + (c)), vy))                           \
              : __mmask16(0xffff)))
    uint32_t open = 0;
    if constexpr (Running && !RowTest) {
        // A direct band's row segment: no list can reach depth, and with at most two steps of
        // lights (the common case) they stay in registers across the segment's tiles.
        if (m == 0) {
            for (uint32_t x = x0; x < x1; ++x) offset[x] = pos, count[x] = 0;
            return x1 - x0;
        }
        if (m <= 2 * ROW_SWEEP_LANES) {   // (padding fills whole steps only: m > 0 here)
            const __m512i lo0 = _mm512_loadu_si512(lo), hi0 = _mm512_loadu_si512(hi), id0 = _mm512_loadu_si512(id);
            const bool two = m > ROW_SWEEP_LANES;   // (padded to whole steps: both are valid then)
            const __m512i lo1 = two ? _mm512_loadu_si512(lo + ROW_SWEEP_LANES) : lo0,
                          hi1 = two ? _mm512_loadu_si512(hi + ROW_SWEEP_LANES) : hi0,
                          id1 = two ? _mm512_loadu_si512(id + ROW_SWEEP_LANES) : id0;
            for (uint32_t x = x0; x < x1; ++x) {
                const __m512i vx = _mm512_set1_epi32(int32_t(x));
                offset[x] = pos;
                const __mmask16 in0 = _mm512_cmple_epi32_mask(lo0, vx) & _mm512_cmpge_epi32_mask(hi0, vx);
                const uint32_t p0 = uint32_t(__builtin_popcount(in0));
                TL_PUT(pos, p0, _mm512_maskz_compress_epi32(in0, id0));
                uint32_t k = p0;
                if (two) {
                    const __mmask16 in1 = _mm512_cmple_epi32_mask(lo1, vx) & _mm512_cmpge_epi32_mask(hi1, vx);
                    const uint32_t p1 = uint32_t(__builtin_popcount(in1));
                    TL_PUT(pos + k, p1, _mm512_maskz_compress_epi32(in1, id1));
                    k += p1;
                }
                count[x] = k;
                pos += k;
            }
            return x1 - x0;
        }
    }
    for (uint32_t x = x0; x < x1; ++x) {
        uint32_t k = Running ? 0 : count[x], c = 0;
        if (!Running && k >= depth) continue;
        const __m512i vx = _mm512_set1_epi32(int32_t(x));
        if constexpr (Running) offset[x] = pos;
        uint32_t* o = idx + offset[x];
        // Whole steps while a step cannot pass the depth (the running length is the only
        // loop-carried value), then steps clamped to the room left.
        if constexpr (Running) {
            for (; c < m; c += ROW_SWEEP_LANES) {   // (a direct band: no list reaches depth)
                const __mmask16 in = TL_COVERS(c, vx);
                const uint32_t p = uint32_t(__builtin_popcount(in));
                TL_PUT(pos + k, p, _mm512_maskz_compress_epi32(in, _mm512_loadu_si512(id + c)));
                k += p;
            }
        }
        for (; c < m && k + ROW_SWEEP_LANES <= depth; c += ROW_SWEEP_LANES) {
            const __mmask16 in = TL_COVERS(c, vx);
            const uint32_t p = uint32_t(__builtin_popcount(in));
            _mm512_mask_storeu_epi32(o + k, __mmask16((1u << p) - 1u),
                                     _mm512_maskz_compress_epi32(in, _mm512_loadu_si512(id + c)));
            k += p;
        }
        for (; c < m && k < depth; c += ROW_SWEEP_LANES) {
            const __mmask16 in = TL_COVERS(c, vx);
            const uint32_t p = std::min(uint32_t(__builtin_popcount(in)), depth - k);
            _mm512_mask_storeu_epi32(o + k, __mmask16((1u << p) - 1u),
                                     _mm512_maskz_compress_epi32(in, _mm512_loadu_si512(id + c)));
            k += p;
        }
        count[x] = k;
        if constexpr (Running) pos += k;
        open += k < depth;
    }
#undef TL_COVERS
#undef TL_PUT
    return open;
}

// sweepTilesAvx512<false, true> for a direct band's segment of at most 32 tiles from `base`: each
// light's tiles in the segment as a bit mask (bit x - base), so a step tests 16 lights against a
// tile with one load and one test instead of two loads and two compares. Lights [0, m), padded
// to whole steps with empty masks.
__attribute__((target("avx512f,popcnt"))) inline void
sweepTilesMaskedAvx512(uint32_t x0, uint32_t x1, uint32_t base, const uint32_t* id, const uint32_t* mask, uint32_t m,
                       uint32_t* offset, uint32_t* count, uint32_t* idx, uint32_t& pos, uint32_t end)
{
#define TL_PUT(at, p, w)                                                                                       \
    do {                                                                                                       \
        if ((at) + ROW_SWEEP_LANES <= end) _mm512_storeu_si512(idx + (at), (w));                               \
        else _mm512_mask_storeu_epi32(idx + (at), __mmask16((1u << (p)) - 1u), (w));                           \
    } while (0)
    if (m == 0) {   // (no padded step to test)
        for (uint32_t x = x0; x < x1; ++x) offset[x] = pos, count[x] = 0;
        return;
    }
    if (m <= 2 * ROW_SWEEP_LANES) {   // (at most two steps: the lights stay in registers)
        const __m512i mk0 = _mm512_loadu_si512(mask), id0 = _mm512_loadu_si512(id);
        const bool two = m > ROW_SWEEP_LANES;
        const __m512i mk1 = two ? _mm512_loadu_si512(mask + ROW_SWEEP_LANES) : _mm512_setzero_si512(),
                      id1 = two ? _mm512_loadu_si512(id + ROW_SWEEP_LANES) : id0;
        for (uint32_t x = x0; x < x1; ++x) {
            const __m512i bit = _mm512_set1_epi32(int32_t(1u << (x - base)));
            offset[x] = pos;
            const __mmask16 in0 = _mm512_test_epi32_mask(mk0, bit);
            const uint32_t p0 = uint32_t(__builtin_popcount(in0));
            TL_PUT(pos, p0, _mm512_maskz_compress_epi32(in0, id0));
            uint32_t k = p0;
            if (two) {
                const __mmask16 in1 = _mm512_test_epi32_mask(mk1, bit);
                const uint32_t p1 = uint32_t(__builtin_popcount(in1));
                TL_PUT(pos + k, p1, _mm512_maskz_compress_epi32(in1, id1));
                k += p1;
            }
            count[x] = k;
            pos += k;
        }
        return;
    }
    for (uint32_t x = x0; x < x1; ++x) {
        const __m512i bit = _mm512_set1_epi32(int32_t(1u << (x - base)));
        offset[x] = pos;
        uint32_t k = 0;
        for (uint32_t c = 0; c < m; c += ROW_SWEEP_LANES) {
            const __mmask16 in = _mm512_test_epi32_mask(_mm512_loadu_si512(mask + c), bit);
            const uint32_t p = uint32_t(__builtin_popcount(in));
            TL_PUT(pos + k, p, _mm512_maskz_compress_epi32(in, _mm512_loadu_si512(id + c)));
            k += p;
        }
        count[x] = k;
        pos += k;
    }
#undef TL_PUT
}

// Tiles 0..n-1 of row y from the sweep input's m lights (RowTest: a band's, else one row's), by
// `plan`.
template <bool RowTest>
__attribute__((target("avx512f,popcnt"))) void
sweepRowAvx512(Scratch& s, uint32_t m, int32_t y, uint32_t n, uint32_t depth, RowPlan plan, const uint32_t* offset,
               uint32_t* count, uint32_t* idx)
{
    uint32_t pos = 0;   // (not Running)
    const uint32_t* ids = s.swId.data();
    const int32_t *x0 = s.swX0.data(), *x1 = s.swX1.data();
    const int32_t *y0 = RowTest ? s.swY0.data() : nullptr, *y1 = RowTest ? s.swY1.data() : nullptr;
    std::fill(count, count + n, 0u);
    if (plan.segment >= n) {
        sweepTilesAvx512<RowTest, false>(0, n, y, ids, x0, x1, y0, y1, m, depth, offset, count, idx, pos);
        return;
    }
    uint32_t* sid = s.segId.data();   // the segment's lights
    int32_t *sx0 = s.segX0.data(), *sx1 = s.segX1.data();
    const __m512i vy = _mm512_set1_epi32(y);
    for (uint32_t seg = 0; seg < n; seg += plan.segment) {
        const uint32_t end = std::min(n, seg + plan.segment);
        const __m512i lo = _mm512_set1_epi32(int32_t(seg)), hi = _mm512_set1_epi32(int32_t(end - 1));
        // The input in chunks, in id order, until every tile of the segment is full: a
        // saturated segment gathers only the lights its lists can still take.
        for (uint32_t c0 = 0, open = end - seg; c0 < m && open; c0 += ROW_SWEEP_CHUNK) {
            const uint32_t c1 = std::min(m, c0 + ROW_SWEEP_CHUNK);
            uint32_t ms = 0;
            for (uint32_t c = c0; c < c1; c += ROW_SWEEP_LANES) {
                const __m512i a = _mm512_loadu_si512(x0 + c), b = _mm512_loadu_si512(x1 + c);
                __mmask16 in = _mm512_cmple_epi32_mask(a, hi) & _mm512_cmpge_epi32_mask(b, lo);
                if constexpr (RowTest)
                    in &= _mm512_cmple_epi32_mask(_mm512_loadu_si512(y0 + c), vy) &
                          _mm512_cmpge_epi32_mask(_mm512_loadu_si512(y1 + c), vy);
                // Compressed in registers and stored whole (the memory form of the compress is
                // microcoded and slow): the lanes past the segment's count are overwritten by the
                // next step or by padSweep; the buffers have a step of slack.
                _mm512_storeu_si512(sid + ms, _mm512_maskz_compress_epi32(in, _mm512_loadu_si512(ids + c)));
                _mm512_storeu_si512(sx0 + ms, _mm512_maskz_compress_epi32(in, a));
                _mm512_storeu_si512(sx1 + ms, _mm512_maskz_compress_epi32(in, b));
                ms += uint32_t(__builtin_popcount(in));
            }
            padSweep(sid, sx0, sx1, ms);
            open = sweepTilesAvx512<false, false>(seg, end, y, sid, sx0, sx1, nullptr, nullptr, ms, depth, offset, count,
                                                  idx, pos);
        }
    }
}
#endif

#if defined(TL_ROW_SWEEP_AVX512)
// The row sweep on AVX2 (CPUs without AVX-512): as sweepTilesAvx512 / sweepRowAvx512 (not Running),
// 8 lights per step, the compress a permute from gCompress8. A step's 8 lanes are stored whole
// while the tile's list has room for them (its capacity, min(candidates, depth), is what the
// packed layout gave it: lanes past the step's count land in slots later steps overwrite), the
// last steps with a mask. A tile that holds all its candidates (or depth) is done early, and the
// segment gathers no more chunks once every tile is.
struct SweepAvx2 {
    __m256i shifts, seven, iota;
    __attribute__((target("avx2"))) SweepAvx2()
        : shifts(_mm256_setr_epi32(0, 4, 8, 12, 16, 20, 24, 28)), seven(_mm256_set1_epi32(7)),
          iota(_mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7))
    {
    }
    // The permutation that moves mask's set lanes to the front, in order.
    __attribute__((target("avx2"))) __m256i perm(uint32_t mask) const
    {
        return _mm256_and_si256(_mm256_srlv_epi32(_mm256_set1_epi32(int32_t(gCompress8.nibbles[mask])), shifts), seven);
    }
    // Lanes 0..p-1 (a maskstore mask).
    __attribute__((target("avx2"))) __m256i first(uint32_t p) const { return _mm256_cmpgt_epi32(_mm256_set1_epi32(int32_t(p)), iota); }
};
__attribute__((target("avx2"))) inline __m256i ld8(const void* p) { return _mm256_loadu_si256(static_cast<const __m256i*>(p)); }
__attribute__((target("avx2"))) inline void st8(void* p, __m256i w) { _mm256_storeu_si256(static_cast<__m256i*>(p), w); }
// Lanes whose interval [aLo, aHi] misses [bLo, bHi] (all ones; AVX2 compares only ">").
__attribute__((target("avx2"))) inline __m256i disjoint8(__m256i aLo, __m256i aHi, __m256i bLo, __m256i bHi)
{
    return _mm256_or_si256(_mm256_cmpgt_epi32(aLo, bHi), _mm256_cmpgt_epi32(bLo, aHi));
}
// The 8-bit mask of the lanes `miss` leaves clear.
__attribute__((target("avx2"))) inline uint32_t hits8(__m256i miss)
{
    return ~uint32_t(_mm256_movemask_ps(_mm256_castsi256_ps(miss))) & 0xffu;
}

template <bool RowTest>
__attribute__((target("avx2,popcnt"))) inline uint32_t
sweepTilesAvx2(const SweepAvx2& v, uint32_t x0, uint32_t x1, int32_t y, const uint32_t* id, const int32_t* lo,
               const int32_t* hi, const int32_t* ylo, const int32_t* yhi, uint32_t m, uint32_t depth,
               const uint32_t* cand, const uint32_t* offset, uint32_t* count, uint32_t* idx)
{
    const __m256i vy = _mm256_set1_epi32(y);
    // The lights of step c covering tile vx (and, RowTest, row y).
    auto covering = [&](uint32_t c, __m256i vx) __attribute__((target("avx2"))) {
        __m256i miss = disjoint8(ld8(lo + c), ld8(hi + c), vx, vx);
        if constexpr (RowTest) miss = _mm256_or_si256(miss, disjoint8(ld8(ylo + c), ld8(yhi + c), vy, vy));
        return hits8(miss);
    };
    uint32_t open = 0;
    for (uint32_t x = x0; x < x1; ++x) {
        uint32_t k = count[x];
        const uint32_t cap = std::min(cand[x], depth);
        if (k >= cap) continue;
        const __m256i vx = _mm256_set1_epi32(int32_t(x));
        uint32_t* o = idx + offset[x];
        uint32_t c = 0;
        for (; c < m && k + 8 <= cap; c += 8) {
            const uint32_t in = covering(c, vx);
            st8(o + k, _mm256_permutevar8x32_epi32(ld8(id + c), v.perm(in)));
            k += uint32_t(__builtin_popcount(in));
        }
        for (; c < m && k < cap; c += 8) {
            const uint32_t in = covering(c, vx);
            const uint32_t p = std::min(uint32_t(__builtin_popcount(in)), cap - k);
            _mm256_maskstore_epi32(reinterpret_cast<int*>(o + k), v.first(p), _mm256_permutevar8x32_epi32(ld8(id + c), v.perm(in)));
            k += p;
        }
        count[x] = k;
        open += k < cap;
    }
    return open;
}

template <bool RowTest>
__attribute__((target("avx2,popcnt"))) void sweepRowAvx2(Scratch& s, uint32_t m, int32_t y, uint32_t n, uint32_t depth,
                                                         RowPlan plan, const uint32_t* cand, const uint32_t* offset,
                                                         uint32_t* count, uint32_t* idx)
{
    const SweepAvx2 v;
    const uint32_t* ids = s.swId.data();
    const int32_t *x0 = s.swX0.data(), *x1 = s.swX1.data();
    const int32_t *y0 = RowTest ? s.swY0.data() : nullptr, *y1 = RowTest ? s.swY1.data() : nullptr;
    std::fill(count, count + n, 0u);
    if (plan.segment >= n) {
        sweepTilesAvx2<RowTest>(v, 0, n, y, ids, x0, x1, y0, y1, m, depth, cand, offset, count, idx);
        return;
    }
    uint32_t* sid = s.segId.data();   // the segment's lights
    int32_t *sx0 = s.segX0.data(), *sx1 = s.segX1.data();
    const __m256i vy = _mm256_set1_epi32(y);
    for (uint32_t seg = 0; seg < n; seg += plan.segment) {
        const uint32_t end = std::min(n, seg + plan.segment);
        const __m256i lo = _mm256_set1_epi32(int32_t(seg)), hi = _mm256_set1_epi32(int32_t(end - 1));
        for (uint32_t c0 = 0, open = end - seg; c0 < m && open; c0 += ROW_SWEEP_CHUNK) {
            const uint32_t c1 = std::min(m, c0 + ROW_SWEEP_CHUNK);
            uint32_t ms = 0;
            for (uint32_t c = c0; c < c1; c += 8) {
                const __m256i a = ld8(x0 + c), b = ld8(x1 + c);
                __m256i miss = disjoint8(a, b, lo, hi);
                if constexpr (RowTest) miss = _mm256_or_si256(miss, disjoint8(ld8(y0 + c), ld8(y1 + c), vy, vy));
                const uint32_t in = hits8(miss);
                const __m256i q = v.perm(in);
                // (stored whole: lanes past the count are overwritten by the next step or padSweep)
                st8(sid + ms, _mm256_permutevar8x32_epi32(ld8(ids + c), q));
                st8(sx0 + ms, _mm256_permutevar8x32_epi32(a, q));
                st8(sx1 + ms, _mm256_permutevar8x32_epi32(b, q));
                ms += uint32_t(__builtin_popcount(in));
            }
            padSweep(sid, sx0, sx1, ms);
            open = sweepTilesAvx2<false>(v, seg, end, y, sid, sx0, sx1, nullptr, nullptr, ms, depth, cand, offset, count, idx);
        }
    }
}

// A direct band's tiles [x0, x1) of one row by the AVX2 sweep (as sweepTilesAvx512<false, true>):
// no list can reach depth, every tile starts empty and gets all its lights here, its list
// right after the previous tile's, from `pos` (advanced; offset[x] written). Steps are stored
// whole while they end inside the row's extent (before `end`: the slots past a tile's count are
// the next tiles', written later), masked after.
__attribute__((target("avx2,popcnt"))) inline void sweepTilesDirectAvx2(const SweepAvx2& v, uint32_t x0, uint32_t x1,
                                                                       const uint32_t* id, const int32_t* lo,
                                                                       const int32_t* hi, uint32_t m, uint32_t* offset,
                                                                       uint32_t* count, uint32_t* idx, uint32_t& pos,
                                                                       uint32_t end)
{
    for (uint32_t x = x0; x < x1; ++x) {
        const __m256i vx = _mm256_set1_epi32(int32_t(x));
        offset[x] = pos;
        uint32_t k = 0;
        for (uint32_t c = 0; c < m; c += 8) {
            const uint32_t in = hits8(disjoint8(ld8(lo + c), ld8(hi + c), vx, vx));
            const __m256i w = _mm256_permutevar8x32_epi32(ld8(id + c), v.perm(in));
            const uint32_t p = uint32_t(__builtin_popcount(in));
            if (pos + k + 8 <= end) st8(idx + pos + k, w);
            else _mm256_maskstore_epi32(reinterpret_cast<int*>(idx + pos + k), v.first(p), w);
            k += p;
        }
        count[x] = k;
        pos += k;
    }
}

// Rows ya..yb-1 of a direct band, as sweepBandDirectAvx512 (segments, their rects gathered once
// for the rows, then per row those covering it), 8 lights per step; rowEnd[y] bounds row y's lists.
__attribute__((target("avx2,popcnt"))) void sweepBandDirectAvx2(Scratch& s, uint32_t m, uint32_t r0, uint32_t ya, uint32_t yb,
                                                               bool piece, uint32_t n, uint32_t segment, uint32_t* offset,
                                                               uint32_t* count, uint32_t* idx, uint32_t* rowPos,
                                                               const uint32_t* rowEnd)
{
    const SweepAvx2 v;
    const uint32_t* ids = s.swId.data();
    const int32_t *x0 = s.swX0.data(), *x1 = s.swX1.data(), *y0 = s.swY0.data(), *y1 = s.swY1.data();
    uint32_t* sid = s.segId.data();
    int32_t *sx0 = s.segX0.data(), *sx1 = s.segX1.data(), *sy0 = s.segY0.data(), *sy1 = s.segY1.data();
    uint32_t* rid = s.dirId.data();
    int32_t *rx0 = s.dirX0.data(), *rx1 = s.dirX1.data();
    for (uint32_t seg = 0; seg < n; seg += segment) {
        const uint32_t end = std::min(n, seg + segment);
        uint32_t ms = m;
        const uint32_t* gi = ids;
        const int32_t *gx0 = x0, *gx1 = x1, *gy0 = y0, *gy1 = y1;
        if (end - seg < n) {
            const __m256i lo = _mm256_set1_epi32(int32_t(seg)), hi = _mm256_set1_epi32(int32_t(end - 1));
            const __m256i top = _mm256_set1_epi32(int32_t(r0 + yb - 1)), bottom = _mm256_set1_epi32(int32_t(r0 + ya));
            ms = 0;
            for (uint32_t c = 0; c < m; c += 8) {
                const __m256i a = ld8(x0 + c), b = ld8(x1 + c), ya8 = ld8(y0 + c), yb8 = ld8(y1 + c);
                __m256i miss = disjoint8(a, b, lo, hi);
                if (piece) miss = _mm256_or_si256(miss, disjoint8(ya8, yb8, bottom, top));
                const uint32_t in = hits8(miss);
                const __m256i q = v.perm(in);
                st8(sid + ms, _mm256_permutevar8x32_epi32(ld8(ids + c), q));
                st8(sx0 + ms, _mm256_permutevar8x32_epi32(a, q));
                st8(sx1 + ms, _mm256_permutevar8x32_epi32(b, q));
                st8(sy0 + ms, _mm256_permutevar8x32_epi32(ya8, q));
                st8(sy1 + ms, _mm256_permutevar8x32_epi32(yb8, q));
                ms += uint32_t(__builtin_popcount(in));
            }
            padSweep(sid, sx0, sx1, ms);
            for (uint32_t e = ms; e % ROW_SWEEP_LANES; ++e) sy0[e] = INT32_MAX, sy1[e] = -1;
            gi = sid, gx0 = sx0, gx1 = sx1, gy0 = sy0, gy1 = sy1;
        }
        for (uint32_t y = ya; y < yb; ++y) {
            const __m256i vy = _mm256_set1_epi32(int32_t(r0 + y));
            uint32_t mr = 0;
            for (uint32_t c = 0; c < ms; c += 8) {
                const uint32_t in = hits8(disjoint8(ld8(gy0 + c), ld8(gy1 + c), vy, vy));
                const __m256i q = v.perm(in);
                st8(rid + mr, _mm256_permutevar8x32_epi32(ld8(gi + c), q));
                st8(rx0 + mr, _mm256_permutevar8x32_epi32(ld8(gx0 + c), q));
                st8(rx1 + mr, _mm256_permutevar8x32_epi32(ld8(gx1 + c), q));
                mr += uint32_t(__builtin_popcount(in));
            }
            padSweep(rid, rx0, rx1, mr);
            uint32_t pos = rowPos[y];
            sweepTilesDirectAvx2(v, seg, end, rid, rx0, rx1, mr, offset + size_t(y) * n, count + size_t(y) * n, idx, pos, rowEnd[y]);
            rowPos[y] = pos;
        }
    }
}
#endif

// Row y's lists (tiles 0..n-1 at offset / count) from the sweep input's first m lights, a band's
// rects (planRowSweep chose a sweep; the rects' rows are tested too).
inline void sweepRowLists(Scratch& s, uint32_t m, int32_t y, uint32_t n, uint32_t depth, RowPlan plan,
                          const uint32_t* cand, const uint32_t* offset, uint32_t* count, uint32_t* idx)
{
#if defined(TL_ROW_SWEEP_AVX512)
    if (!rowSweepEnabled()) {   // (planRowSweep chose it: AVX2)
        sweepRowAvx2<true>(s, m, y, n, depth, plan, cand, offset, count, idx);
        return;
    }
    (void)cand;
    sweepRowAvx512<true>(s, m, y, n, depth, plan, offset, count, idx);
#else
    (void)s, (void)m, (void)y, (void)n, (void)depth, (void)plan, (void)cand, (void)offset, (void)count, (void)idx;
    assert(false && "planRowSweep never chooses the sweep without it");
#endif
}

#if defined(TL_ROW_SWEEP_AVX512)
// Rows ya..yb-1 of a direct band (see countBand) of rows from r0, from its rects (the sweep
// input, m of them): segment by segment (`segment` tiles; n = the whole row), the rects
// overlapping the segment (and, for a piece of the band, its rows) compressed out once for all
// those rows, then per row those covering it, and the row's tiles of the segment swept against
// them, each tile's list laid right after the previous one's from the row's position rowPos[y]
// (advanced). A row's lists thus lie tile by tile from where the row starts.
__attribute__((target("avx512f,popcnt"))) void sweepBandDirectAvx512(Scratch& s, uint32_t m, uint32_t r0, uint32_t ya,
                                                                  uint32_t yb, bool piece, uint32_t n, uint32_t depth,
                                                                  uint32_t segment, uint32_t* offset, uint32_t* count,
                                                                  uint32_t* idx, uint32_t* rowPos, const uint32_t* rowEnd)
{
    const uint32_t* ids = s.swId.data();
    const int32_t *x0 = s.swX0.data(), *x1 = s.swX1.data(), *y0 = s.swY0.data(), *y1 = s.swY1.data();
    uint32_t* sid = s.segId.data();
    int32_t *sx0 = s.segX0.data(), *sx1 = s.segX1.data(), *sy0 = s.segY0.data(), *sy1 = s.segY1.data();
    uint32_t* rid = s.dirId.data();
    int32_t *rx0 = s.dirX0.data(), *rx1 = s.dirX1.data();
    // Segments of at most 32 tiles: each gathered rect's tiles in the segment as a bit mask
    // (bits lo - seg .. hi - seg, clipped), which the rows gather and the tiles test
    // (sweepTilesMaskedAvx512) in place of its x range.
    if (segment < n && segment <= 32) {
        uint32_t* smk = reinterpret_cast<uint32_t*>(sx0);
        uint32_t* rmk = reinterpret_cast<uint32_t*>(rx0);
        const __m512i ones = _mm512_set1_epi32(-1), zero = _mm512_setzero_si512(), k31 = _mm512_set1_epi32(31);
        const __mmask16 all = 0xffff;
        const __m512i top = _mm512_set1_epi32(int32_t(r0 + yb - 1)), bottom = _mm512_set1_epi32(int32_t(r0 + ya));
        for (uint32_t seg = 0; seg < n; seg += segment) {
            const uint32_t end = std::min(n, seg + segment);
            const __m512i lo = _mm512_set1_epi32(int32_t(seg)), hi = _mm512_set1_epi32(int32_t(end - 1));
            const __m512i last = _mm512_set1_epi32(int32_t(end - 1 - seg));
            uint32_t ms = 0;
            for (uint32_t c = 0; c < m; c += ROW_SWEEP_LANES) {
                const __m512i a = _mm512_loadu_si512(x0 + c), b = _mm512_loadu_si512(x1 + c);
                __mmask16 in = _mm512_cmple_epi32_mask(a, hi) & _mm512_cmpge_epi32_mask(b, lo);
                if (piece)
                    in &= _mm512_cmple_epi32_mask(_mm512_loadu_si512(y0 + c), top) &
                          _mm512_cmpge_epi32_mask(_mm512_loadu_si512(y1 + c), bottom);
                // (lanes not `in` compute garbage, compressed out; the maskz forms with every lane
                // set: GCC 12 warns of its own undefined source operand in the unmasked ones)
                const __m512i from = _mm512_maskz_max_epi32(all, _mm512_sub_epi32(a, lo), zero);
                const __m512i to = _mm512_maskz_min_epi32(all, _mm512_sub_epi32(b, lo), last);
                const __m512i mk = _mm512_and_si512(_mm512_maskz_sllv_epi32(all, ones, from),
                                                    _mm512_maskz_srlv_epi32(all, ones, _mm512_sub_epi32(k31, to)));
                _mm512_storeu_si512(sid + ms, _mm512_maskz_compress_epi32(in, _mm512_loadu_si512(ids + c)));
                _mm512_storeu_si512(smk + ms, _mm512_maskz_compress_epi32(in, mk));
                _mm512_storeu_si512(sy0 + ms, _mm512_maskz_compress_epi32(in, _mm512_loadu_si512(y0 + c)));
                _mm512_storeu_si512(sy1 + ms, _mm512_maskz_compress_epi32(in, _mm512_loadu_si512(y1 + c)));
                ms += uint32_t(__builtin_popcount(in));
            }
            for (uint32_t e = ms; e % ROW_SWEEP_LANES; ++e) sid[e] = 0, smk[e] = 0, sy0[e] = INT32_MAX, sy1[e] = -1;
            for (uint32_t y = ya; y < yb; ++y) {
                const __m512i vy = _mm512_set1_epi32(int32_t(r0 + y));
                uint32_t mr = 0;
                for (uint32_t c = 0; c < ms; c += ROW_SWEEP_LANES) {
                    const __mmask16 in = _mm512_cmple_epi32_mask(_mm512_loadu_si512(sy0 + c), vy) &
                                         _mm512_cmpge_epi32_mask(_mm512_loadu_si512(sy1 + c), vy);
                    _mm512_storeu_si512(rid + mr, _mm512_maskz_compress_epi32(in, _mm512_loadu_si512(sid + c)));
                    _mm512_storeu_si512(rmk + mr, _mm512_maskz_compress_epi32(in, _mm512_loadu_si512(smk + c)));
                    mr += uint32_t(__builtin_popcount(in));
                }
                for (uint32_t e = mr; e % ROW_SWEEP_LANES; ++e) rid[e] = 0, rmk[e] = 0;
                uint32_t pos = rowPos[y];
                sweepTilesMaskedAvx512(seg, end, seg, rid, rmk, mr, offset + size_t(y) * n, count + size_t(y) * n, idx,
                                       pos, rowEnd[y]);
                rowPos[y] = pos;
            }
        }
        return;
    }
    for (uint32_t seg = 0; seg < n; seg += segment) {
        const uint32_t end = std::min(n, seg + segment);
        uint32_t ms = m;
        const uint32_t* gi = ids;
        const int32_t *gx0 = x0, *gx1 = x1, *gy0 = y0, *gy1 = y1;
        if (end - seg < n) {
            const __m512i lo = _mm512_set1_epi32(int32_t(seg)), hi = _mm512_set1_epi32(int32_t(end - 1));
            const __m512i top = _mm512_set1_epi32(int32_t(r0 + yb - 1)), bottom = _mm512_set1_epi32(int32_t(r0 + ya));
            ms = 0;
            for (uint32_t c = 0; c < m; c += ROW_SWEEP_LANES) {   // (see sweepRowAvx512's gather)
                const __m512i a = _mm512_loadu_si512(x0 + c), b = _mm512_loadu_si512(x1 + c);
                __mmask16 in = _mm512_cmple_epi32_mask(a, hi) & _mm512_cmpge_epi32_mask(b, lo);
                if (piece)
                    in &= _mm512_cmple_epi32_mask(_mm512_loadu_si512(y0 + c), top) &
                          _mm512_cmpge_epi32_mask(_mm512_loadu_si512(y1 + c), bottom);
                _mm512_storeu_si512(sid + ms, _mm512_maskz_compress_epi32(in, _mm512_loadu_si512(ids + c)));
                _mm512_storeu_si512(sx0 + ms, _mm512_maskz_compress_epi32(in, a));
                _mm512_storeu_si512(sx1 + ms, _mm512_maskz_compress_epi32(in, b));
                _mm512_storeu_si512(sy0 + ms, _mm512_maskz_compress_epi32(in, _mm512_loadu_si512(y0 + c)));
                _mm512_storeu_si512(sy1 + ms, _mm512_maskz_compress_epi32(in, _mm512_loadu_si512(y1 + c)));
                ms += uint32_t(__builtin_popcount(in));
            }
            padSweep(sid, sx0, sx1, ms);
            gi = sid, gx0 = sx0, gx1 = sx1, gy0 = sy0, gy1 = sy1;
        }
        // Per row, the segment's lights covering the row compressed out again (a few steps), so
        // that its tiles test neither other rows' lights nor rows.
        for (uint32_t y = ya; y < yb; ++y) {
            const __m512i vy = _mm512_set1_epi32(int32_t(r0 + y));
            uint32_t mr = 0;
            for (uint32_t c = 0; c < ms; c += ROW_SWEEP_LANES) {
                const __mmask16 in = _mm512_cmple_epi32_mask(_mm512_loadu_si512(gy0 + c), vy) &
                                     _mm512_cmpge_epi32_mask(_mm512_loadu_si512(gy1 + c), vy);
                _mm512_storeu_si512(rid + mr, _mm512_maskz_compress_epi32(in, _mm512_loadu_si512(gi + c)));
                _mm512_storeu_si512(rx0 + mr, _mm512_maskz_compress_epi32(in, _mm512_loadu_si512(gx0 + c)));
                _mm512_storeu_si512(rx1 + mr, _mm512_maskz_compress_epi32(in, _mm512_loadu_si512(gx1 + c)));
                mr += uint32_t(__builtin_popcount(in));
            }
            padSweep(rid, rx0, rx1, mr);
            uint32_t pos = rowPos[y];   // (in a register across the tiles, not through memory)
            sweepTilesAvx512<false, true>(seg, end, int32_t(r0 + y), rid, rx0, rx1, nullptr, nullptr, mr, depth,
                                          offset + size_t(y) * n, count + size_t(y) * n, idx, pos, rowEnd[y]);
            rowPos[y] = pos;
        }
    }
}
#endif

#if defined(TL_SPHERE_AVX512)
// The TileRects (12 bytes: id, tx0|ty0, tx1|ty1) of up to 16 lanes from three dword vectors:
// output dword d = 3k + f is field f of lane k, by two two-source permutes per 16 dwords.
struct RectInterleave {
    alignas(64) int32_t first[3][16], second[3][16];
    RectInterleave()
    {
        for (int o = 0; o < 3; ++o)
            for (int j = 0; j < 16; ++j) {
                const int d = 16 * o + j, k = d / 3, fld = d % 3;
                first[o][j] = fld == 0 ? k : (fld == 1 ? 16 + k : 0);
                second[o][j] = fld == 2 ? 16 + k : j;
            }
    }
};
const RectInterleave gRectInterleave;

// Lights [i, i1) 16 at a time while 16 remain (advances i): the visible ones counted, those
// touching a tile appended at dst[slot..] as rects in ascending id, by compress and masked
// stores; a group with a light reaching the near plane is emitted lane by lane by `general`
// (called with the group's first id, its Sphere16), which returns the new slot.
template <class General>
__attribute__((target("avx512f,popcnt"))) size_t rects16Avx512(const FrameCtx& f, const glm::vec4* lights, size_t& i,
                                                               size_t i1, TileRect* dst, size_t slot, uint32_t& visible,
                                                               General&& general)
{
    const TileGrid& g = f.grid;
    const __m512i iota = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
    const __m512i low16 = _mm512_set1_epi32(0xffff);
    __m512i first[3], second[3];
    for (int o = 0; o < 3; ++o) {
        first[o] = _mm512_load_si512(gRectInterleave.first[o]);
        second[o] = _mm512_load_si512(gRectInterleave.second[o]);
    }
    for (; i + 16 <= i1; i += 16) {
        detail::Sphere16 o;
        detail::sphereVec16(f.sf, lights + i, o, float(g.tileSize), int32_t(g.tilesX), int32_t(g.tilesY));
        visible += uint32_t(__builtin_popcount(~o.culled & 0xffffu));
        if (o.general) {
            slot = general(i, o, slot);
            continue;
        }
        const __mmask16 keep = __mmask16(~o.culled & ~o.none & 0xffffu);
        const uint32_t p = uint32_t(__builtin_popcount(keep));
        if (!p) continue;
        const __m512i id = _mm512_add_epi32(_mm512_set1_epi32(int32_t(i)), iota);
        // (the maskz shifts: the plain ones trip GCC 12's -Wmaybe-uninitialized)
        const __mmask16 all = 0xffff;
        const __m512i lo = _mm512_or_si512(_mm512_and_si512((__m512i)o.tx0, low16), _mm512_maskz_slli_epi32(all, (__m512i)o.ty0, 16));
        const __m512i hi = _mm512_or_si512(_mm512_and_si512((__m512i)o.tx1, low16), _mm512_maskz_slli_epi32(all, (__m512i)o.ty1, 16));
        const __m512i v0 = _mm512_maskz_compress_epi32(keep, id), v1 = _mm512_maskz_compress_epi32(keep, lo),
                      v2 = _mm512_maskz_compress_epi32(keep, hi);
        int32_t* out = reinterpret_cast<int32_t*>(dst + slot);
        for (uint32_t q = 0, words = 3 * p; q < 3 && 16 * q < words; ++q) {
            const uint32_t n = std::min(16u, words - 16 * q);
            const __m512i w = _mm512_permutex2var_epi32(_mm512_permutex2var_epi32(v0, first[q], v1), second[q], v2);
            _mm512_mask_storeu_epi32(out + 16 * q, __mmask16((1u << n) - 1u), w);
        }
        slot += p;
    }
    return slot;
}


// Lights [i, i1) 8 at a time while 8 remain (advances i), as rects16Avx512. Every step stores 8
// rects at dst[slot..] (those past the step's count are overwritten by the next step or never
// read): slot <= i, so they stay inside the caller's range [i0, i1).
template <class General>
__attribute__((target("avx2,popcnt"))) size_t rects8Avx2(const FrameCtx& f, const glm::vec4* lights, size_t& i, size_t i1,
                                                         TileRect* dst, size_t slot, uint32_t& visible, General&& general)
{
    const TileGrid& g = f.grid;
    const SweepAvx2 v;
    const __m256i low16 = _mm256_set1_epi32(0xffff);
    __m256i perm[3], fromLo[3], fromHi[3];
    for (int q = 0; q < 3; ++q) {
        perm[q] = _mm256_load_si256(reinterpret_cast<const __m256i*>(gCompress8.perm[q]));
        fromLo[q] = _mm256_load_si256(reinterpret_cast<const __m256i*>(gCompress8.fromLo[q]));
        fromHi[q] = _mm256_load_si256(reinterpret_cast<const __m256i*>(gCompress8.fromHi[q]));
    }
    for (; i + 8 <= i1; i += 8) {
        detail::Sphere8 o;
        detail::sphereVec8(f.sf, lights + i, o, float(g.tileSize), int32_t(g.tilesX), int32_t(g.tilesY));
        visible += uint32_t(__builtin_popcount(~o.culled & 0xffu));
        if (o.general) {
            slot = general(i, o, slot);
            continue;
        }
        const uint32_t keep = ~o.culled & ~o.none & 0xffu;
        if (!keep) continue;
        const __m256i c = v.perm(keep);
        const __m256i id = _mm256_permutevar8x32_epi32(_mm256_add_epi32(_mm256_set1_epi32(int32_t(i)), v.iota), c);
        const __m256i lo = _mm256_permutevar8x32_epi32(
            _mm256_or_si256(_mm256_and_si256((__m256i)o.tx0, low16), _mm256_slli_epi32((__m256i)o.ty0, 16)), c);
        const __m256i hi = _mm256_permutevar8x32_epi32(
            _mm256_or_si256(_mm256_and_si256((__m256i)o.tx1, low16), _mm256_slli_epi32((__m256i)o.ty1, 16)), c);
        __m256i* out = reinterpret_cast<__m256i*>(dst + slot);
        for (int q = 0; q < 3; ++q) {
            const __m256i w = _mm256_blendv_epi8(
                _mm256_blendv_epi8(_mm256_permutevar8x32_epi32(id, perm[q]), _mm256_permutevar8x32_epi32(lo, perm[q]), fromLo[q]),
                _mm256_permutevar8x32_epi32(hi, perm[q]), fromHi[q]);
            _mm256_storeu_si256(out + q, w);
        }
        slot += uint32_t(__builtin_popcount(keep));
    }
    return slot;
}
#endif

}  // namespace

bool setVectorRowSweep(bool allowed)
{
    gRowSweep.store(0, std::memory_order_relaxed);
    gAvx2.store(0, std::memory_order_relaxed);
    if (!allowed) return false;
    gRowSweep.store(-1, std::memory_order_relaxed);
    gAvx2.store(-1, std::memory_order_relaxed);
    return rowSweepEnabled() || avx2Enabled();
}

#if defined(TL_ROW_SWEEP_AVX512)
// countScreen's sums (binFastRects on one thread): d = the difference grid, (rows + 1) x stride
// (stride a multiple of 16); cand = rows x n tiles (16 slack at its end); per row the candidates'
// sum, the sum of min(candidates, depth) and whether one exceeds depth.
typedef int32_t VI16 __attribute__((vector_size(64)));
typedef int32_t VI16u __attribute__((vector_size(64), aligned(4)));

__attribute__((target("avx512f"))) inline VI16 scan16(VI16 v)   // inclusive prefix sum over the lanes
{
    const VI16 z = {};
    v += __builtin_shuffle(v, z, VI16{16, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14});
    v += __builtin_shuffle(v, z, VI16{16, 16, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13});
    v += __builtin_shuffle(v, z, VI16{16, 16, 16, 16, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11});
    v += __builtin_shuffle(v, z, VI16{16, 16, 16, 16, 16, 16, 16, 16, 0, 1, 2, 3, 4, 5, 6, 7});
    return v;
}

__attribute__((target("avx512f"))) inline int32_t hsum16(VI16 v)
{
    v += __builtin_shuffle(v, VI16{8, 9, 10, 11, 12, 13, 14, 15, 0, 1, 2, 3, 4, 5, 6, 7});
    v += __builtin_shuffle(v, VI16{4, 5, 6, 7, 0, 1, 2, 3, 4, 5, 6, 7, 0, 1, 2, 3});
    v += __builtin_shuffle(v, VI16{2, 3, 0, 1, 2, 3, 0, 1, 2, 3, 0, 1, 2, 3, 0, 1});
    v += __builtin_shuffle(v, VI16{1, 0, 1, 0, 1, 0, 1, 0, 1, 0, 1, 0, 1, 0, 1, 0});
    return v[0];
}

// A direct band's rows (`rows` of n tiles, their candidate counts cand, row after row): count =
// cand, offset = the exclusive prefix sum from start, and the same offsets into cur, whose rows
// are `stride` apart -- one pass, where a copy, the scan and a copy per row took three.
__attribute__((target("avx512f"))) void rowOffsetsAvx512(const uint32_t* cand, uint32_t n, uint32_t rows, uint32_t start,
                                                         uint32_t* offset, uint32_t* count, uint32_t* cur, uint32_t stride)
{
    const VI16 lastLane = {15, 15, 15, 15, 15, 15, 15, 15, 15, 15, 15, 15, 15, 15, 15, 15};
    VI16 carry = VI16{} + int32_t(start);
    for (uint32_t y = 0; y < rows; ++y, cand += n, offset += n, count += n, cur += stride)
        for (uint32_t x = 0; x < n; x += 16) {
            const __mmask16 m = n - x >= 16 ? __mmask16(0xffff) : __mmask16((1u << (n - x)) - 1u);
            const VI16 v = (VI16)_mm512_maskz_loadu_epi32(m, cand + x);
            const VI16 inc = scan16(v) + carry;
            _mm512_mask_storeu_epi32(count + x, m, (__m512i)v);
            _mm512_mask_storeu_epi32(offset + x, m, (__m512i)(inc - v));
            _mm512_mask_storeu_epi32(cur + x, m, (__m512i)(inc - v));
            carry = __builtin_shuffle(inc, lastLane);
        }
}

__attribute__((target("avx512f"))) void countScreenAvx512(int32_t* d, uint32_t stride, uint32_t n, uint32_t rows,
                                                          uint32_t depth, uint32_t* cand, RowStats* stats)
{
    for (uint32_t y = 1; y < rows; ++y) {
        VI16u* a = reinterpret_cast<VI16u*>(d + size_t(y) * stride);
        const VI16u* above = reinterpret_cast<const VI16u*>(d + size_t(y - 1) * stride);
        for (uint32_t k = 0; k < stride / 16; ++k) a[k] += above[k];
    }
    const VI16 lastLane = {15, 15, 15, 15, 15, 15, 15, 15, 15, 15, 15, 15, 15, 15, 15, 15};
    const VI16 vdepth = VI16{} + int32_t(std::min<uint32_t>(depth, 0x7fffffffu));
    for (uint32_t y = 0; y < rows; ++y) {
        const VI16u* row = reinterpret_cast<const VI16u*>(d + size_t(y) * stride);
        VI16u* out = reinterpret_cast<VI16u*>(cand + size_t(y) * n);
        VI16 carry = {}, sum = {}, kept = {}, over = {};
        for (uint32_t k = 0; k * 16 < n; ++k) {
            const VI16 v = scan16(row[k]) + carry;
            carry = __builtin_shuffle(v, lastLane);
            out[k] = v;   // (rows overrun into the next row, written after: lanes past n are 0)
            sum += v;
            kept += v < vdepth ? v : vdepth;
            over |= v > vdepth;
        }
        stats[y].ids = uint32_t(hsum16(sum));
        stats[y].kept = uint32_t(hsum16(kept));
        stats[y].saturates = hsum16(over) != 0;
    }
}
#endif

#if defined(TL_ROW_SWEEP_AVX512)
// countScreenAvx512 on AVX2 (8 tiles per step; stride a multiple of 8, cand 8 slack at its end).
typedef int32_t VI8 __attribute__((vector_size(32)));
typedef int32_t VI8u __attribute__((vector_size(32), aligned(4)));

__attribute__((target("avx2"))) inline VI8 scan8(VI8 v)   // inclusive prefix sum over the lanes
{
    const VI8 z = {};
    v += __builtin_shuffle(v, z, VI8{8, 0, 1, 2, 3, 4, 5, 6});
    v += __builtin_shuffle(v, z, VI8{8, 8, 0, 1, 2, 3, 4, 5});
    v += __builtin_shuffle(v, z, VI8{8, 8, 8, 8, 0, 1, 2, 3});
    return v;
}

__attribute__((target("avx2"))) inline int32_t hsum8(VI8 v)
{
    v += __builtin_shuffle(v, VI8{4, 5, 6, 7, 0, 1, 2, 3});
    v += __builtin_shuffle(v, VI8{2, 3, 0, 1, 2, 3, 0, 1});
    v += __builtin_shuffle(v, VI8{1, 0, 1, 0, 1, 0, 1, 0});
    return v[0];
}

// rowOffsetsAvx512 on AVX2, 8 tiles per step (the row's last tiles one by one).
__attribute__((target("avx2"))) void rowOffsetsAvx2(const uint32_t* cand, uint32_t n, uint32_t rows, uint32_t start,
                                                    uint32_t* offset, uint32_t* count, uint32_t* cur, uint32_t stride)
{
    const VI8 lastLane = {7, 7, 7, 7, 7, 7, 7, 7};
    VI8 carry = VI8{} + int32_t(start);
    for (uint32_t y = 0; y < rows; ++y, cand += n, offset += n, count += n, cur += stride) {
        uint32_t x = 0;
        for (; x + 8 <= n; x += 8) {
            const VI8 v = *reinterpret_cast<const VI8u*>(cand + x);
            const VI8 inc = scan8(v) + carry;
            *reinterpret_cast<VI8u*>(count + x) = v;
            *reinterpret_cast<VI8u*>(offset + x) = inc - v;
            *reinterpret_cast<VI8u*>(cur + x) = inc - v;
            carry = __builtin_shuffle(inc, lastLane);
        }
        uint32_t pos = uint32_t(carry[0]);
        for (; x < n; ++x) count[x] = cand[x], offset[x] = cur[x] = pos, pos += cand[x];
        carry = VI8{} + int32_t(pos);
    }
}

__attribute__((target("avx2"))) void countScreenAvx2(int32_t* d, uint32_t stride, uint32_t n, uint32_t rows,
                                                     uint32_t depth, uint32_t* cand, RowStats* stats)
{
    for (uint32_t y = 1; y < rows; ++y) {
        VI8u* a = reinterpret_cast<VI8u*>(d + size_t(y) * stride);
        const VI8u* above = reinterpret_cast<const VI8u*>(d + size_t(y - 1) * stride);
        for (uint32_t k = 0; k < stride / 8; ++k) a[k] += above[k];
    }
    const VI8 lastLane = {7, 7, 7, 7, 7, 7, 7, 7};
    const VI8 vdepth = VI8{} + int32_t(std::min<uint32_t>(depth, 0x7fffffffu));
    for (uint32_t y = 0; y < rows; ++y) {
        const VI8u* row = reinterpret_cast<const VI8u*>(d + size_t(y) * stride);
        VI8u* out = reinterpret_cast<VI8u*>(cand + size_t(y) * n);
        VI8 carry = {}, sum = {}, kept = {}, over = {};
        for (uint32_t k = 0; k * 8 < n; ++k) {
            const VI8 v = scan8(row[k]) + carry;
            carry = __builtin_shuffle(v, lastLane);
            out[k] = v;   // (as countScreenAvx512's: lanes past n are 0, overwritten by the next row)
            sum += v;
            kept += v < vdepth ? v : vdepth;
            over |= v > vdepth;
        }
        stats[y].ids = uint32_t(hsum8(sum));
        stats[y].kept = uint32_t(hsum8(kept));
        stats[y].saturates = hsum8(over) != 0;
    }
}
#endif

// ---- Impl -------------------------------------------------------------------------------
struct CpuBinner::Impl {
    BinningOptions options;
    double lastMs = 0.0;
    std::unique_ptr<WorkerPool> pool;
    std::vector<LightRec> recs;              // fast: slot s of chunk c lives in [c's first light, ...)
    std::vector<uint32_t> rowCount;          // fast: [chunk * rows + row]
    std::vector<uint32_t> rowCursor;         // fast: write cursors, same layout
    std::vector<uint32_t> rowStart;          // rows + 1
    std::vector<uint32_t> rowList;           // slots of the lights touching each row, ascending
    std::vector<RowEntry> rowSpans;          // Unbounded: id + tile span of each row-list entry
    std::vector<uint32_t> chunkEnd, chunkVisible;   // binFast: where a chunk's records end; both: its visible lights
    std::vector<TileRect> rects;             // fast Drop plain rects: chunk c from its first light
    // fast Drop with refineRows: chunk c's rects with every refined light cut into its rows (one
    // rect a row, its span in that row), in ascending id; else chunk c's part of `rects`
    std::vector<std::vector<TileRect>> chunkRows;
    std::vector<const TileRect*> chunkRectPtr;   // per chunk: its rects for the band copy ...
    std::vector<uint32_t> chunkRectCount;        // ... and how many
    uint32_t bandRows = 1, bandCount = 1;
    std::vector<uint32_t> bandStart;         // per band: where its rects start in bandRects
    std::vector<TileRect> bandRects;         // the rects touching each band, band after band, ascending id
    std::vector<uint32_t> bandOrder;         // the order bands are handed out in (dearest first)
    std::vector<uint8_t> bandDirect;         // per band: no tile can saturate (countBand; its rows'
                                             // rowLights are then not used, rowStats only for .kept);
                                             // 2: shown by counting every tile (lineCand holds them)
    std::vector<uint64_t> bandWidths;        // direct bands: the sum of their rects' widths in tiles
    // The fill pass's work: whole bands, or a heavy direct band's rows in a few pieces (its lists
    // lie row by row, so a piece's start is known from the rows' kept totals), dearest first.
    struct FillUnit {
        uint32_t band, y0, y1;   // rows y0..y1-1 of the band
        uint64_t cost;
    };
    std::vector<FillUnit> fillUnits;
    void planFill(int threads, uint32_t rows);
    template <class Cost> void orderBands(Cost&& cost)
    {
        bandOrder.resize(bandCount);
        for (uint32_t b = 0; b < bandCount; ++b) bandOrder[b] = b;
        std::stable_sort(bandOrder.begin(), bandOrder.end(), [&](uint32_t a, uint32_t b) { return cost(a) > cost(b); });
    }
    // Compact Drop lists, per "line" (a band of the plain-rects path, a row of the row path):
    std::vector<uint32_t> lineCand;          // per tile: candidates (stored + dropped), countBand / countScreen
    std::vector<uint64_t> lineKept, lineOffset;  // per line: ids it stores; where they start
    std::vector<uint32_t> rowLights;         // plain rects: per tile row, the lights covering it (countBand)
    std::vector<RowStats> rowStats;          // per tile row (countBand, countScreen)
    // binFastRects (one thread, or several with many rects): the whole screen's 2D difference
    // grid ((rows + 1) x screenStride, four updates per rect) and the rects per row (four
    // interleaved difference arrays of rows + 1), written by the copy phase, read by countScreen
    // (one copy of each per thread, and of bandWidths: screenCopies; a copy is zeroed by its thread
    // when it first copies a chunk of the frame, screenUsed)
    std::vector<int32_t> screenDiff, screenRowDiff;
    std::vector<uint8_t> screenUsed;
    Phases phases;                           // both fast paths
    std::vector<Scratch> scratch;            // one per thread
    // thesis
    std::vector<RowSpan> thesisRows;
    std::vector<uint32_t> thesisXY;          // Drop: count then dropped, [tx * tilesY + ty]
    std::vector<uint32_t> candOffset, candCursor;
    std::vector<Candidate> cand;
    std::vector<float> lineK, lineQ, lineInvQ, lineBMin;   // refine: per row boundary, see FrameCtx

    // Per frame, one thread or all (threads == 0) and, Drop, bands of 4 or 8 rows:
    // ModeChoice.h, one for each fast path (their times differ).
    ModeChoice rowsChoice, rectsChoice;
    ModeChoice* choiceMade = nullptr;   // the one startFast asked: bin() records the time there
    int lastThreads = 1;         // threads the last fast bin() ran on
    uint32_t bandShift = 2;      // Drop: log2 of the tile rows per band, this frame

    int resolvedThreads() const
    {
        if (options.threads > 0) return options.threads;
        // (once: glibc reads /sys/devices/system/cpu/online on every call, 6.4 us on the VM of
        // docs/RESULTS.md, session 10 -- under a tenth of a 2000-light frame's binning)
        static const int cores = std::max(1, int(std::thread::hardware_concurrency()));
        return cores;
    }

    void prepareOut(const FrameCtx& f, TileLists& out) const
    {
        const uint32_t tiles = f.grid.tileCount();
        out.grid = f.grid;
        out.depth = f.depth;
        out.policy = options.overflow;
        out.offset.resize(tiles);
        out.count.resize(tiles);
        out.dropped.resize(tiles);
        // Fixed layout (offset = tile * depth) except Unbounded and the fast Drop path on plain
        // rects, which size their compact lists themselves.
        if (options.overflow != OverflowPolicy::Unbounded && !compactDrop()) out.indices.resize(size_t(tiles) * f.depth);
    }

    // The fast Drop path (binFastRects, plain rects or refined rows): compact lists, tile after
    // tile.
    bool compactDrop() const
    {
        return options.variant == CpuTilerVariant::Fast && options.overflow == OverflowPolicy::Drop;
    }
    void binThesis(std::span<const glm::vec4> lights, const FrameCtx& f, TileLists& out);
    void binFast(std::span<const glm::vec4> lights, const FrameCtx& f, TileLists& out);
    void binFastRects(std::span<const glm::vec4> lights, const FrameCtx& f, TileLists& out);
    // Both fast paths: how many threads and chunks of lights a frame of `count` lights uses
    // (starts the pool at that size), chunk c's lights [begin(c), begin(c + 1)).
    struct FastSplit {
        size_t count;
        int threads;
        uint32_t chunks;
        size_t begin(uint32_t c) const { return count * c / chunks; }
    };
    FastSplit startFast(size_t count, bool rects);
    // Both fast paths, between the per-chunk counts and the copy (a counting sort by line --
    // band or row -- keyed by chunk): each line's start in the shared list (lineStart[lines] =
    // the total) and each chunk's write cursor per line (rowCursor), from rowCount.
    uint32_t chunkLineStarts(uint32_t chunks, uint32_t lines, uint32_t* lineStart);
    uint32_t visibleOfChunks(uint32_t chunks) const;
    uint32_t* chunkCursors(Scratch& s, uint32_t c, uint32_t lines) const;
    void rectsChunk(std::span<const glm::vec4> lights, size_t i0, size_t i1, const FrameCtx& f, uint32_t chunk, Scratch& s,
                    uint32_t* bandCounts);
    size_t refineChunk(std::span<const glm::vec4> lights, size_t i0, size_t i1, const FrameCtx& f, uint32_t chunk,
                       Scratch& s);
    void prepareLines(uint32_t lines, uint32_t tiles);
    void packLines(uint32_t lines, TileLists& out);
    void compactHeaders(uint32_t line, size_t firstTile, uint32_t tiles, uint32_t depth, TileLists& out) const;
    void countBand(uint32_t band, Scratch& s, const FrameCtx& f);
    uint32_t screenStride = 0;   // screenDiff's row stride: tilesX + 1 rounded up to 16
    size_t screenCells = 0;      // one copy of screenDiff: (tilesY + 1) * screenStride
    uint32_t screenCopies = 1;   // copies of screenDiff / screenRowDiff / bandWidths (the threads')
    template <bool Count> void copyChunk(uint32_t c, int tid, Scratch& s, const FrameCtx& f);
    void countScreen(const FrameCtx& f);
    void fillBand(uint32_t band, Scratch& s, const FrameCtx& f, TileLists& out);
    void sweepBand(uint32_t band, Scratch& s, const FrameCtx& f, TileLists& out);
    void fillBandSaturated(uint32_t band, Scratch& s, const FrameCtx& f, TileLists& out);
    void fillBandDirect(uint32_t band, uint32_t y0, uint32_t y1, Scratch& s, const FrameCtx& f, TileLists& out);
    void fillBandDirectAppend(uint32_t band, uint32_t y0, uint32_t y1, Scratch& s, const FrameCtx& f, TileLists& out);
    void processRow(uint32_t row, Scratch& s, const FrameCtx& f, TileLists& out);
    void fillRowUnbounded(uint32_t row, Scratch& s, const FrameCtx& f, TileLists& out);
};

// ---- 4 Thesis variant -------------------------------------------------------------------
// (A function of its own, starting on a 64-byte line: inlined into bin(), where its loops landed
// depended on all the code before it, its time moved by up to 1.3x between builds of the same
// source (courtyard 2000: 850 against 1,100 us on session 19's AVX-512 VM; its inner loop spanning
// two or three 64-byte lines); so pinned, it measures the same in every build that leaves it
// unchanged, and at the faster of those times. Aligning its loops to 64 bytes too read slower.)
__attribute__((noinline, aligned(64))) void CpuBinner::Impl::binThesis(std::span<const glm::vec4> lights, const FrameCtx& f, TileLists& out)
{
    const TileGrid& g = f.grid;
    const uint32_t tiles = g.tileCount(), depth = f.depth;
    const OverflowPolicy policy = options.overflow;
    std::fill(out.count.begin(), out.count.end(), 0u);
    std::fill(out.dropped.begin(), out.dropped.end(), 0u);
    growTo(thesisRows, g.tilesY);
    uint32_t visible = 0;
    // Drop: the thesis loop, its counters in the thesis's [X][Y] order (x outer, y inner walks
    // them contiguously). Others: pass 0 counts candidates, pass 1 stores them.
    const int passes = policy == OverflowPolicy::Drop ? 1 : 2;
    uint32_t *xyCount = nullptr, *xyDropped = nullptr;
    if (policy == OverflowPolicy::Drop) {
        growTo(thesisXY, size_t(tiles) * 2);
        std::fill(thesisXY.begin(), thesisXY.begin() + size_t(tiles) * 2, 0u);
        xyCount = thesisXY.data();
        xyDropped = thesisXY.data() + tiles;
    }
    if (passes == 2) {
        growTo(candOffset, tiles + 1);
        growTo(candCursor, tiles);
        std::fill(candCursor.begin(), candCursor.begin() + tiles, 0u);
    }
    for (int pass = 0; pass < passes; ++pass) {
        visible = 0;
        for (uint32_t id = 0; id < lights.size(); ++id) {
            LightRec l;
            const RecResult res = computeRec(id, lights[id], f, l);
            if (res == RecResult::Culled) continue;
            ++visible;
            if (res != RecResult::Tiles) continue;
            for (int ty = l.ty0; ty <= l.ty1; ++ty) thesisRows[ty] = rowSpan(l, uint32_t(ty), f);
            for (int tx = l.tx0; tx <= l.tx1; ++tx) {      // the thesis: x outer, y inner
                for (int ty = l.ty0; ty <= l.ty1; ++ty) {
                    const RowSpan& rs = thesisRows[ty];
                    if (tx < rs.tx0 || tx > rs.tx1) continue;
                    const uint32_t t = g.index(uint32_t(tx), uint32_t(ty));
                    if (policy == OverflowPolicy::Drop) {
                        const uint32_t k = uint32_t(tx) * g.tilesY + uint32_t(ty);  // [X][Y] counters
                        if (xyCount[k] < depth) out.indices[size_t(t) * depth + xyCount[k]++] = id;
                        else ++xyDropped[k];
                    } else if (pass == 0) {
                        ++out.count[t];
                    } else {
                        const float imp = policy == OverflowPolicy::Importance
                                              ? tileImportance(l, rs, uint32_t(tx), uint32_t(ty), f) : 0.0f;
                        cand[candOffset[t] + candCursor[t]++] = {id, imp};
                    }
                }
            }
        }
        if (pass == 0 && passes == 2) {
            uint32_t sum = 0;
            for (uint32_t t = 0; t < tiles; ++t) {
                candOffset[t] = sum;
                sum += out.count[t];
            }
            candOffset[tiles] = sum;
            growTo(cand, sum);
        }
    }
    if (policy == OverflowPolicy::Drop) {
        for (uint32_t ty = 0; ty < g.tilesY; ++ty)
            for (uint32_t tx = 0; tx < g.tilesX; ++tx) {
                const uint32_t t = g.index(tx, ty), k = tx * g.tilesY + ty;
                out.offset[t] = t * depth;
                out.count[t] = xyCount[k];
                out.dropped[t] = xyDropped[k];
            }
    } else if (policy == OverflowPolicy::Unbounded) {
        out.indices.resize(candOffset[tiles]);
        for (uint32_t t = 0; t < tiles; ++t) {
            out.offset[t] = candOffset[t];
            for (uint32_t k = 0; k < out.count[t]; ++k) out.indices[candOffset[t] + k] = cand[candOffset[t] + k].id;
        }
    } else {
        for (uint32_t t = 0; t < tiles; ++t) {
            const uint32_t n = out.count[t];
            out.offset[t] = t * depth;
            out.count[t] = selectTop(cand.data() + candOffset[t], n, depth, out.indices.data() + size_t(t) * depth);
            out.dropped[t] = n - out.count[t];
        }
    }
    out.visibleLights = visible;
}

// ---- 5 Fast variant ---------------------------------------------------------------------
void CpuBinner::Impl::processRow(uint32_t row, Scratch& s, const FrameCtx& f, TileLists& out)
{
    const uint32_t n = f.grid.tilesX, base = row * n, depth = f.depth;
    const uint32_t e0 = rowStart[row], e1 = rowStart[row + 1];
    uint32_t* count = out.count.data() + base;
    uint32_t* dropped = out.dropped.data() + base;
    growTo(s.diff, n + 1);
    std::fill(s.diff.begin(), s.diff.begin() + n + 1, 0);
    switch (options.overflow) {
    case OverflowPolicy::Drop:   // (binFastRects)
        break;
    case OverflowPolicy::Unbounded: {
        for (uint32_t e = e0; e < e1; ++e) {
            const RowEntry& r = rowSpans[e];
            if (r.tx0 > r.tx1) continue;
            ++s.diff[r.tx0];
            --s.diff[r.tx1 + 1];
        }
        int32_t run = 0;
        for (uint32_t x = 0; x < n; ++x) {
            run += s.diff[x];
            count[x] = uint32_t(run);
            dropped[x] = 0;
        }
        break;
    }
    case OverflowPolicy::Importance: {
        growTo(s.spans, e1 - e0);
        for (uint32_t e = e0; e < e1; ++e) {
            const RowSpan rs = rowSpan(recs[rowList[e]], row, f);
            s.spans[e - e0] = rs;
            if (rs.tx0 > rs.tx1) continue;
            ++s.diff[rs.tx0];
            --s.diff[rs.tx1 + 1];
        }
        growTo(s.off, n + 1);
        growTo(s.cur, n);
        int32_t run = 0;
        uint32_t total = 0;
        for (uint32_t x = 0; x < n; ++x) {
            run += s.diff[x];
            s.off[x] = total;
            s.cur[x] = 0;
            total += uint32_t(run);
        }
        s.off[n] = total;
        growTo(s.cand, total);
        for (uint32_t e = e0; e < e1; ++e) {
            const RowSpan& rs = s.spans[e - e0];
            const LightRec& l = recs[rowList[e]];
            for (int x = rs.tx0; x <= rs.tx1; ++x)
                s.cand[s.off[x] + s.cur[x]++] = {l.id, tileImportance(l, rs, uint32_t(x), row, f)};
        }
        uint32_t* indices = out.indices.data() + size_t(base) * depth;
        for (uint32_t x = 0; x < n; ++x) {
            const uint32_t cands = s.off[x + 1] - s.off[x];
            count[x] = selectTop(s.cand.data() + s.off[x], cands, depth, indices + size_t(x) * depth);
            dropped[x] = cands - count[x];
            out.offset[base + x] = (base + x) * depth;
        }
        break;
    }
    }
}

void CpuBinner::Impl::prepareLines(uint32_t lines, uint32_t tiles)
{
    growTo(lineCand, tiles);
    growTo(lineKept, lines);
    growTo(lineOffset, lines);
}

// Between the two passes (one thread): each line's lists start where the previous line's end;
// the index list is sized to the total.
void CpuBinner::Impl::packLines(uint32_t lines, TileLists& out)
{
    uint64_t pos = 0;
    for (uint32_t l = 0; l < lines; ++l) {
        lineOffset[l] = pos;
        pos += lineKept[l];
    }
    assert(pos <= 0xffffffffu);
    out.indices.resize(size_t(pos));
}

// Pass 2 of a line: its tiles [firstTile, firstTile + tiles) get consecutive offsets from the
// line's start, and dropped = candidates - min(candidates, depth).
void CpuBinner::Impl::compactHeaders(uint32_t line, size_t firstTile, uint32_t tiles, uint32_t depth, TileLists& out) const
{
    const uint32_t* cand = lineCand.data() + firstTile;
    uint32_t* offset = out.offset.data() + firstTile;
    uint32_t* dropped = out.dropped.data() + firstTile;
    uint32_t off = uint32_t(lineOffset[line]);
    for (uint32_t t = 0; t < tiles; ++t) {
        offset[t] = off;
        const uint32_t kept = std::min(cand[t], depth);
        dropped[t] = cand[t] - kept;
        off += kept;
    }
}

void CpuBinner::Impl::fillRowUnbounded(uint32_t row, Scratch& s, const FrameCtx& f, TileLists& out)
{
    const uint32_t n = f.grid.tilesX, base = row * n;
    growTo(s.cur, n);
    for (uint32_t x = 0; x < n; ++x) s.cur[x] = out.offset[base + x];
    for (uint32_t e = rowStart[row]; e < rowStart[row + 1]; ++e) {
        const RowEntry r = rowSpans[e];
        for (int x = r.tx0; x <= r.tx1; ++x) out.indices[s.cur[x]++] = r.id;
    }
}

// Row refinement of a chunk's rects rects[i0, i1) (binFastRects, refineRows), into
// chunkRows[chunk] in the same order; returns how many. A light of 3+ x 3+ tiles (rowSpan refines
// only those) becomes one rect per row it reaches, that row's span; the others stay whole. The
// spans are rowSpan's, from the thesis loop's own record of the light, with the spans on the rows'
// boundary lines (tl_sphereSpanOnLine) computed four lines at a time beforehand
// (lineSpanVec4: the same values), so both variants list the same tiles.
#if defined(TL_SPHERE_AVX512)
// A refined light's spans on its boundary lines line0 .. line0 + lines - 1, eight per AVX2 step
// (lineSpanVec8; past the last line: f's padding lines, results unused). Returns the lines done.
__attribute__((target("avx2"))) static uint32_t lineSpans8(const FrameCtx& f, glm::vec3 c, float r, uint32_t line0, uint32_t lines,
                                                    float* x0s, float* x1s)
{
    using detail::V8;
    const V8 zero = {}, cx = zero + c.x, cy = zero + c.y, cz = zero + c.z, rv = zero + r;
    uint32_t j = 0;
    for (; j < lines; j += 8) {
        V8 kv, qv, iv, bv, x0, x1;
        std::memcpy(&kv, f.lineK + line0 + j, sizeof kv);
        std::memcpy(&qv, f.lineQ + line0 + j, sizeof qv);
        std::memcpy(&iv, f.lineInvQ + line0 + j, sizeof iv);
        std::memcpy(&bv, f.lineBMin + line0 + j, sizeof bv);
        detail::lineSpanVec8(cx, cy, cz, rv, kv, qv, iv, bv, f.view.proj[0][0], f.view.proj[2][0], f.view.viewport.x, x0, x1);
        std::memcpy(x0s + j, &x0, sizeof x0);
        std::memcpy(x1s + j, &x1, sizeof x1);
    }
    return j;
}
#endif

#if defined(__SSE2__)
// rowSpanWith for a refined light's rows ty, ty + 1, ... four per step, from its spans on the
// boundary lines (x0s / x1s[line - ty0]): each lane the scalar function's comparisons, selections
// and conversions in the same order (with a power-of-two tile size, f.tileInv > 0), so the same
// tiles. A step stores its 4 rows and advances k by the non-empty ones (branch free); a step with
// a lane outside pixelSpanToTiles's fast range (or past the light's last row) is left to the
// scalar loop: returns k, and ty at the first row not done.
inline size_t rowChoice4(const LightRec& l, const FrameCtx& f, const float* x0s, const float* x1s, int& ty,
                         TileRect* rows, size_t k)
{
    using detail::V4;
    using detail::M4;
    const TileGrid& g = f.grid;
    const V4 zero = {}, extX = zero + l.ext.x, extY = zero + l.ext.y, extZ = zero + l.ext.z, extW = zero + l.ext.w;
    const V4 rx = zero + l.rect.x, rz = zero + l.rect.z, width = zero + float(g.width), inv = zero + f.tileInv;
    const M4 lane = {0, 1, 2, 3}, izero = {}, tx0 = izero + int32_t(l.tx0), tx1 = izero + int32_t(l.tx1);
    const M4 S = izero + int32_t(g.tileSize), H = izero + int32_t(g.height), last = izero + (int32_t(g.tilesX) - 1);
    for (; ty + 3 <= l.ty1; ty += 4) {
        const int j = ty - l.ty0;
        const M4 t = izero + ty + lane;
        const V4 y0 = __builtin_convertvector(t * S, V4);
        const M4 top = (t + 1) * S;
        const V4 y1 = __builtin_convertvector(top < H ? top : H, V4);
        V4 a0, a1, b0, b1;   // x0s / x1s on lines ty + lane and ty + lane + 1
        std::memcpy(&a0, x0s + j, sizeof a0);
        std::memcpy(&a1, x0s + j + 1, sizeof a1);
        std::memcpy(&b0, x1s + j, sizeof b0);
        std::memcpy(&b1, x1s + j + 1, sizeof b1);
        const V4 spanLo = extY < y0 ? a0 : a1;   // lineLo = ext.y < y0 ? ty : ty + 1
        const V4 spanHi = extW < y0 ? b0 : b1;
        const M4 loInside = (extY >= y0) & (extY <= y1), hiInside = (extW >= y0) & (extW <= y1);
        V4 sx = loInside ? extX : spanLo, sy = hiInside ? extZ : spanHi;
        sx = sx < rx ? rx : sx;   // std::max(rs.x, s.x)
        sy = rz < sy ? rz : sy;   // std::min(rs.y, s.y)
        const M4 use = sx <= sy;
        sx = use ? sx : rx;
        sy = use ? sy : rz;
        const M4 fast = (sx >= zero) & (sx <= sy) & (sy <= width);
        if (_mm_movemask_ps((__m128)fast) != 0xf) break;
        const V4 q0 = sx * inv, q1 = sy * inv;
        const M4 lo = __builtin_convertvector(q0, M4), t1 = __builtin_convertvector(q1, M4);
        const M4 hi = t1 + (__builtin_convertvector(t1, V4) == q1);   // (true lanes are -1)
        const M4 none = (hi < izero) | (lo > last) | (lo > hi);
        const M4 tX = none ? izero + 1 : lo, tY = none ? izero : (hi < last ? hi : last);   // pixelSpanToTiles
        const M4 a = tX < tx0 ? tx0 : tX, b = tx1 < tY ? tx1 : tY;   // std::max(t.x, tx0), std::min(t.y, tx1)
        for (int e = 0; e < 4; ++e) {
            rows[k] = {l.id, int16_t(a[e]), int16_t(ty + e), int16_t(b[e]), int16_t(ty + e)};
            k += a[e] <= b[e];
        }
    }
    return k;
}
#endif

size_t CpuBinner::Impl::refineChunk(std::span<const glm::vec4> lights, size_t i0, size_t i1, const FrameCtx& f,
                                    uint32_t chunk, Scratch& s)
{
    [[maybe_unused]] const TileGrid& g = f.grid;   // (the assert)
    const TileRect* dst = rects.data();
    auto refined = [](const TileRect& r) { return refinesRows(r.tx0, r.ty0, r.tx1, r.ty1); };
    size_t need = 0;
    for (size_t e = i0; e < i1; ++e) need += refined(dst[e]) ? size_t(dst[e].ty1 - dst[e].ty0 + 1) : 1;
    std::vector<TileRect>& rows = chunkRows[chunk];
    growTo(rows, need + 4);   // (rowChoice4 stores 4 rows a step, then counts the non-empty ones)
    growTo(s.lnX0, f.grid.tilesY + 8);
    growTo(s.lnX1, f.grid.tilesY + 8);
#if defined(TL_SPHERE_AVX512)
    const bool lines8 = avx2Enabled();
#endif
    float* x0s = s.lnX0.data();
    float* x1s = s.lnX1.data();
    size_t k = 0;
    for (size_t e = i0; e < i1; ++e) {
        const TileRect r = dst[e];
        if (!refined(r)) {
            rows[k++] = r;
            continue;
        }
        // (computeRec's record, without what rowSpan does not read: the tiles are r's, no weight)
        LightRec l;
        glm::vec3 c;
        glm::vec4 rect;
        const detail::SphereStatus st = detail::sphereScalar(f.sf, lights[r.id], c, rect);
        l.rect = sphereRectFinish(st, c, lights[r.id].w, rect, f);
        l.center = c;
        l.radius = lights[r.id].w;
        l.id = r.id;
        l.tx0 = r.tx0, l.ty0 = r.ty0, l.tx1 = r.tx1, l.ty1 = r.ty1;
        l.ext = gpu::tl_sphereExtremesX(c, l.radius, f.view.proj, f.view.viewport);
        assert(st != detail::SphereCulled &&
               gpu::tl_pixelRectToTiles(l.rect, g.tileSize, g.tilesX, g.tilesY) == glm::ivec4(r.tx0, r.ty0, r.tx1, r.ty1));
        // Its spans on the boundary lines ty0 .. ty1 + 1, four lines per step (past ty1 + 1: the
        // padding lines of f.lineK / f.lineQ, results unused).
        const uint32_t line0 = uint32_t(r.ty0), lines = uint32_t(r.ty1 - r.ty0 + 2);
        uint32_t j = 0;
#if defined(TL_SPHERE_AVX512)
        if (lines8) j = lineSpans8(f, c, l.radius, line0, lines, x0s, x1s);
#endif
#if defined(__SSE2__)
        const detail::V4 zero = {}, cx = zero + c.x, cy = zero + c.y, cz = zero + c.z, rv = zero + l.radius;
        for (; j < lines; j += 4) {
            detail::V4 kv, qv, iv, bv, x0, x1;
            std::memcpy(&kv, f.lineK + line0 + j, sizeof kv);
            std::memcpy(&qv, f.lineQ + line0 + j, sizeof qv);
            std::memcpy(&iv, f.lineInvQ + line0 + j, sizeof iv);
            std::memcpy(&bv, f.lineBMin + line0 + j, sizeof bv);
            detail::lineSpanVec4(cx, cy, cz, rv, kv, qv, iv, bv, f.view.proj[0][0], f.view.proj[2][0],
                                 f.view.viewport.x, x0, x1);
            std::memcpy(x0s + j, &x0, sizeof x0);
            std::memcpy(x1s + j, &x1, sizeof x1);
        }
#endif
        for (; j < lines; ++j) {
            const glm::vec2 v = gpu::tl_sphereSpanOnLine(c, l.radius, glm::vec2(f.lineK[line0 + j], f.lineQ[line0 + j]),
                                                         f.view.nearZ, f.view.proj, f.view.viewport);
            x0s[j] = v.x, x1s[j] = v.y;
        }
        auto lineSpan = [x0s, x1s, line0](uint32_t line) { return glm::vec2(x0s[line - line0], x1s[line - line0]); };
        int ty = r.ty0;
#if defined(__SSE2__)
        if (f.tileInv > 0.0f) k = rowChoice4(l, f, x0s, x1s, ty, rows.data(), k);
#endif
        for (; ty <= r.ty1; ++ty) {
            const RowSpan sp = rowSpanWith(l, uint32_t(ty), f, lineSpan);
            if (sp.tx0 <= sp.tx1) rows[k++] = {r.id, int16_t(sp.tx0), int16_t(ty), int16_t(sp.tx1), int16_t(ty)};
        }
    }
    return k;
}

// Fast, Drop policy (plain rects, or refineRows' rects per row: refineChunk), in the phases of
// binFastRects (tasks claimed by whichever threads are there, steps between phases):
//   0  per chunk of lights (1-4 per thread): cull + bounds (sphere: 4 or 16 lights per SIMD op,
//      closed form, SphereSoa.h), tile rects stored compacted from the chunk's first light
//      (refineRows: then cut into rows, refineChunk), the chunk's count of rects per band of
//      bandRows (4 or 8) tile rows  | prefix sums
//   1  per chunk: its rects copied into the band lists (chunk order + ascending slots =
//      ascending id)
//   2  per band (dearest first; a band owns its tiles): per light O(1) on a 2D difference grid
//      (candidates = stored + dropped, so dropped stays exact per tile), or the coarse check
//      that makes it a direct band  | prefix sum over the bands, planFill (heavy direct bands
//      cut into pieces of rows)
//   3  per fill unit, per row as planRowSweep chooses: appends, the AVX-512 / AVX2 row sweep, or
//      (saturated rows) only the rows of the band that still have a non-full tile, in each only
//      its non-full tiles (linear walk, union-find "next non-full" over full runs): saturated
//      tiles and rows cost nothing.
void CpuBinner::Impl::rectsChunk(std::span<const glm::vec4> lights, size_t i0, size_t i1, const FrameCtx& f,
                                 uint32_t chunk, Scratch& s, uint32_t* bandCounts)
{
    const TileGrid& g = f.grid;
    TileRect* dst = rects.data();
    size_t slot = i0;
    uint32_t visible = 0;
    auto emit = [&](uint32_t id, const glm::vec4& rect) {
        const glm::ivec4 t = gpu::tl_pixelRectToTiles(rect, g.tileSize, g.tilesX, g.tilesY);
        if (t.x > t.z) return;
        dst[slot++] = {id, int16_t(t.x), int16_t(t.y), int16_t(t.z), int16_t(t.w)};
    };
    size_t i = i0;
    if (f.method == BoundsMethod::Sphere) {
#if defined(TL_SPHERE_AVX512)
        // The AVX-512 paths (TILELAB_CPU_AVX512), else the AVX2 ones (TILELAB_CPU_AVX2): a group
        // with a light reaching the near plane goes lane by lane.
        auto general = [&](size_t base, const auto& o, size_t at) {
            slot = at;
            for (uint32_t k = 0; k < sizeof(o.cx) / sizeof(float); ++k) {
                if (o.culled >> k & 1u) continue;
                const uint32_t id = uint32_t(base + k);
                if (o.general >> k & 1u) {
                    const glm::vec3 ck(o.cx[k], o.cy[k], o.cz[k]);
                    emit(id, gpu::tl_boundsSphereUnculled(ck, lights[id].w, f.view.proj, f.view.viewport));
                } else if (!(o.none >> k & 1u)) {
                    dst[slot++] = {id, int16_t(o.tx0[k]), int16_t(o.ty0[k]), int16_t(o.tx1[k]), int16_t(o.ty1[k])};
                }
            }
            return slot;
        };
        if (rowSweepEnabled()) slot = rects16Avx512(f, lights.data(), i, i1, dst, slot, visible, general);
        else if (avx2Enabled()) slot = rects8Avx2(f, lights.data(), i, i1, dst, slot, visible, general);
#endif
#if defined(__SSE2__)
        for (; i + 4 <= i1; i += 4) {
            uint8_t st[4];
            float c[4][3];
            int32_t t4[4][4];
            detail::sphereVec4(f.sf, lights.data() + i, st, c, t4, float(g.tileSize), int32_t(g.tilesX),
                               int32_t(g.tilesY));
            for (int k = 0; k < 4; ++k) {
                if (st[k] == detail::SphereCulled) continue;
                ++visible;
                if (st[k] == detail::SphereSimple) {
                    if (t4[k][0] <= t4[k][2])
                        dst[slot++] = {uint32_t(i + k), int16_t(t4[k][0]), int16_t(t4[k][1]), int16_t(t4[k][2]),
                                       int16_t(t4[k][3])};
                    continue;
                }
                const glm::vec3 ck(c[k][0], c[k][1], c[k][2]);
                emit(uint32_t(i + k), gpu::tl_boundsSphereUnculled(ck, lights[i + k].w, f.view.proj, f.view.viewport));
            }
        }
#endif
        for (; i < i1; ++i) {
            glm::vec3 c;
            glm::vec4 rect;
            const detail::SphereStatus st = detail::sphereScalar(f.sf, lights[i], c, rect);
            if (st == detail::SphereCulled) continue;
            ++visible;
            emit(uint32_t(i), sphereRectFinish(st, c, lights[i].w, rect, f));
        }
    } else {
        for (; i < i1; ++i) {
            LightRec l;
            const RecResult res = computeRec(uint32_t(i), lights[i], f, l);
            if (res == RecResult::Culled) continue;
            ++visible;
            if (res == RecResult::Tiles) dst[slot++] = {uint32_t(i), l.tx0, l.ty0, l.tx1, l.ty1};
        }
    }
    chunkVisible[chunk] = visible;
    const TileRect* out = dst + i0;
    size_t nOut = slot - i0;
    if (f.refine) {
        nOut = refineChunk(lights, i0, slot, f, chunk, s);
        out = chunkRows[chunk].data();
    }
    chunkRectPtr[chunk] = out;
    chunkRectCount[chunk] = uint32_t(nOut);
    // Rects of this chunk per band (still in L1/L2): +1 at a rect's first band and -1 past its
    // last on a difference array (two updates per light, no loop over its bands), in four
    // interleaved copies (consecutive lights mostly hit the same bands, and one array would
    // chain every update through memory), then one prefix sum.
    const uint32_t bands = bandCount, stride = bands + 1, shift = bandShift;
    std::vector<uint32_t>& hist = s.bandHist;
    growTo(hist, size_t(4) * stride);
    std::fill(hist.begin(), hist.begin() + 4 * stride, 0u);
    for (size_t e = 0; e < nOut; ++e) {
        uint32_t* h = hist.data() + (e & 3) * stride;
        ++h[uint32_t(out[e].ty0) >> shift];
        --h[(uint32_t(out[e].ty1) >> shift) + 1];
    }
    uint32_t run = 0;
    for (uint32_t b = 0; b < bands; ++b)
        bandCounts[b] = run += hist[b] + hist[stride + b] + hist[2 * stride + b] + hist[3 * stride + b];
}

// Pass 1 of a band: candidates per tile, O(1) per light on a 2D difference grid, summed into
// lineCand before any list is written; the band's kept total (sum of min(candidates, depth): the
// compact layout's extent) and whether any of its tiles saturates.
void CpuBinner::Impl::countBand(uint32_t band, Scratch& s, const FrameCtx& f)
{
    const TileGrid& g = f.grid;
    const uint32_t n = g.tilesX, depth = f.depth, stride = n + 1;
    const uint32_t r0 = band * bandRows, r1 = std::min(g.tilesY, r0 + bandRows), nr = r1 - r0;
    const uint32_t e0 = bandStart[band], e1 = bandStart[band + 1];
    const int br0 = int(r0), br1 = int(r1) - 1;
    // Direct band: no tile can saturate, so the per-tile counts are not needed: the AVX-512 /
    // AVX2 sweep writes offsets as it goes, the appends count for themselves (fillBandDirect;
    // with neither always the appends), and the band's kept total is
    // the sum of its rects' areas (a row's: the widths of the rects covering it, in
    // rowStats[].kept, where each row's lists start). Shown on a coarse grid first: per row and segment of
    // ROW_SWEEP_SEGMENT tiles, the lights overlapping it (a bound on each of its tiles'
    // candidates; a 2D difference grid of n / 16 columns). A band of more than nr * depth rects
    // has a row of more than depth (every rect covers one of its rows), so it is not tried; a
    // band the coarse grid does not clear is counted per tile, and is direct still if no tile
    // turns out to saturate.
    bandDirect[band] = 0;
    if (e1 - e0 <= uint64_t(nr) * depth) {
        // (four interleaved copies of the small grid: consecutive rects mostly hit the same
        // cells, and one copy would chain every update through memory)
        const uint32_t cols = (n + ROW_SWEEP_SEGMENT - 1) / ROW_SWEEP_SEGMENT, cstride = cols + 1;
        const size_t cells = size_t(nr + 1) * cstride;
        growTo(s.coarseDiff, 4 * cells);
        int32_t* cd = s.coarseDiff.data();
        std::fill(cd, cd + 4 * cells, 0);
        uint64_t widths = 0, area = 0;
        int64_t rowW[4][BAND_ROWS + 1] = {};   // the rects' widths per row (their lists' extent)
        for (uint32_t e = e0; e < e1; ++e) {
            const TileRect& l = bandRects[e];
            const uint32_t y0 = uint32_t(std::max(int(l.ty0), br0) - br0), y1 = uint32_t(std::min(int(l.ty1), br1) - br0);
            const uint32_t x0 = uint32_t(l.tx0) / ROW_SWEEP_SEGMENT, x1 = uint32_t(l.tx1) / ROW_SWEEP_SEGMENT;
            const uint64_t w = uint64_t(l.tx1 - l.tx0 + 1);
            int32_t* c = cd + (e & 3) * cells;
            c[y0 * cstride + x0] += 1;
            c[y0 * cstride + x1 + 1] -= 1;
            c[(y1 + 1) * cstride + x0] -= 1;
            c[(y1 + 1) * cstride + x1 + 1] += 1;
            rowW[e & 3][y0] += int64_t(w);
            rowW[e & 3][y1 + 1] -= int64_t(w);
            widths += w;
            area += w * (y1 - y0 + 1);
        }
        int32_t most = 0;
        for (uint32_t y = 0; y < nr; ++y) {
            int32_t* d = cd + size_t(y) * cstride;
            const int32_t* above = y ? d - cstride : nullptr;
            for (uint32_t x = 0, run = 0; x < cols; ++x) {
                run += uint32_t(d[x] + d[x + cells] + d[x + 2 * cells] + d[x + 3 * cells]);
                d[x] = int32_t(run) + (above ? above[x] : 0);
                most = std::max(most, d[x]);
            }
        }
        if (uint32_t(most) <= depth) {
            for (uint32_t y = 0, run = 0; y < nr; ++y) {
                run += uint32_t(rowW[0][y] + rowW[1][y] + rowW[2][y] + rowW[3][y]);
                rowStats[r0 + y] = {run, run, false};
            }
            lineKept[band] = area;
            bandWidths[band] = widths;
            bandDirect[band] = 1;
            return;
        }
    }
    growTo(s.bandDiff, size_t(nr + 1) * stride);
    int32_t* diff = s.bandDiff.data();
    std::fill(diff, diff + size_t(nr + 1) * stride, 0);
    // Lights per row of the band, in four interleaved copies as above: every rect updates one of
    // a handful of rows, and one copy would chain the updates through memory (the grid's cells
    // differ from rect to rect; a second copy of it measured slower).
    int32_t rowDiff[4][BAND_ROWS + 1] = {};
    uint64_t widths = 0;
    for (uint32_t e = e0; e < e1; ++e) {
        const TileRect& l = bandRects[e];
        const uint32_t y0 = uint32_t(std::max(int(l.ty0), br0) - br0), y1 = uint32_t(std::min(int(l.ty1), br1) - br0);
        const uint32_t x0 = uint32_t(l.tx0), x1 = uint32_t(l.tx1);
        diff[y0 * stride + x0] += 1;
        diff[y0 * stride + x1 + 1] -= 1;
        diff[(y1 + 1) * stride + x0] -= 1;
        diff[(y1 + 1) * stride + x1 + 1] += 1;
        ++rowDiff[e & 3][y0];
        --rowDiff[e & 3][y1 + 1];
        widths += x1 - x0 + 1;
    }
    for (uint32_t y = 0, run = 0; y < nr; ++y)
        rowLights[r0 + y] = run += uint32_t(rowDiff[0][y] + rowDiff[1][y] + rowDiff[2][y] + rowDiff[3][y]);
    // Prefix sums along each row (the serial part: one add per tile), then down the band
    // (vectorizable, with the per-row statistics).
    uint64_t kept = 0;
    bool saturates = false;
    uint32_t* cand = lineCand.data() + size_t(r0) * n;
    for (uint32_t y = 0; y < nr; ++y) {
        int32_t* d = diff + size_t(y) * stride;
        int32_t run = 0;
        for (uint32_t x = 0; x < n; ++x) d[x] = run += d[x];
        const uint32_t* above = y ? cand + size_t(y - 1) * n : nullptr;
        uint32_t* c = cand + size_t(y) * n;
        uint32_t rowMax = 0;
        uint64_t rowIds = 0, rowKept = 0;
        for (uint32_t x = 0; x < n; ++x) {
            const uint32_t v = (above ? above[x] : 0u) + uint32_t(d[x]);
            c[x] = v;
            rowMax = std::max(rowMax, v);
            rowIds += v;
            rowKept += std::min(v, depth);
        }
        rowStats[r0 + y] = {rowIds, rowKept, rowMax > depth};
        kept += rowKept;
        saturates |= rowMax > depth;
    }
    lineKept[band] = kept;
    if (!saturates) {
        bandWidths[band] = widths;
        bandDirect[band] = 2;   // (its per-tile counts are in lineCand: fillBandDirectAppend reads them)
    }
}

// binFastRects, the copy phase of chunk c (rects e0..e1-1): each rect copied into the band lists
// of the bands it spans (chunk order + ascending slots = ascending id). Count (one thread,
// countScreen next): also its four corners added to the whole screen's difference grid, its rows
// to the per-row one and its width to each band's.
template <bool Count>
void CpuBinner::Impl::copyChunk(uint32_t c, int tid, Scratch& s, const FrameCtx& f)
{
    const uint32_t bands = bandCount, stride = screenStride, rstride = f.grid.tilesY + 1, shift = bandShift;
    uint32_t* cur = chunkCursors(s, c, bands);
    // (counting: into this thread's copy of the grids, summed by countScreen)
    int32_t* __restrict d = nullptr;
    int32_t* __restrict rd = nullptr;
    uint64_t* __restrict widths = nullptr;
    if constexpr (Count) {
        d = screenDiff.data() + size_t(tid) * screenCells;
        rd = screenRowDiff.data() + size_t(tid) * 4 * rstride;
        widths = bandWidths.data() + size_t(tid) * bands;
        if (!screenUsed[size_t(tid)]) {
            std::fill(d, d + screenCells, 0);
            std::fill(rd, rd + 4 * size_t(rstride), 0);
            std::fill(widths, widths + bands, 0);
            screenUsed[size_t(tid)] = 1;
        }
    }
    TileRect* __restrict dst = bandRects.data();
    const TileRect* __restrict src = chunkRectPtr[c];
    for (size_t e = 0, e1 = chunkRectCount[c]; e < e1; ++e) {
        const TileRect r = src[e];
        const uint32_t x0 = uint32_t(r.tx0), x1 = uint32_t(r.tx1) + 1, y0 = uint32_t(r.ty0), y1 = uint32_t(r.ty1) + 1;
        if constexpr (Count) {
            d[size_t(y0) * stride + x0] += 1;
            d[size_t(y0) * stride + x1] -= 1;
            d[size_t(y1) * stride + x0] -= 1;
            d[size_t(y1) * stride + x1] += 1;
            int32_t* q = rd + (e & 3) * rstride;   // (four copies: consecutive rects mostly share rows)
            ++q[y0];
            --q[y1];
        }
        for (uint32_t b = y0 >> shift, b1 = uint32_t(r.ty1) >> shift; b <= b1; ++b) {
            dst[cur[b]++] = r;
            if constexpr (Count) widths[b] += x1 - x0;
        }
    }
}

// binFastRects on one thread, the count phase: every tile's candidates (lineCand) from the
// whole-screen difference grid -- down the columns, then a prefix sum along each row, 16 tiles per
// AVX-512 step (in-register scan, the carry broadcast from the last lane) -- and what countBand gives
// per row and band: rowLights, rowStats, lineKept, bandDirect (2 where no tile saturates; the
// direct bands' widths were summed by copyChunk). Padding lanes (x >= tilesX) hold 0: every
// row of the grid sums to 0.
void CpuBinner::Impl::countScreen(const FrameCtx& f)
{
    const uint32_t rows = f.grid.tilesY, rstride = rows + 1;
    // The copies of the threads that copied chunks, summed into the first (thread 0's, zeroed here
    // if thread 0 copied none).
    int32_t* __restrict d = screenDiff.data();
    int32_t* __restrict rd = screenRowDiff.data();
    if (!screenUsed[0]) {
        std::fill(d, d + screenCells, 0);
        std::fill(rd, rd + 4 * size_t(rstride), 0);
        std::fill(bandWidths.begin(), bandWidths.begin() + bandCount, 0);
    }
    for (uint32_t k = 1; k < screenCopies; ++k) {
        if (!screenUsed[k]) continue;
        const int32_t* __restrict dk = d + k * screenCells;
        for (size_t i = 0; i < screenCells; ++i) d[i] += dk[i];
        const int32_t* __restrict rdk = rd + size_t(k) * 4 * rstride;
        for (size_t i = 0; i < 4 * size_t(rstride); ++i) rd[i] += rdk[i];
        for (uint32_t b = 0; b < bandCount; ++b) bandWidths[b] += bandWidths[size_t(k) * bandCount + b];
    }
#if defined(TL_ROW_SWEEP_AVX512)
    if (rowSweepEnabled())
        countScreenAvx512(screenDiff.data(), screenStride, f.grid.tilesX, f.grid.tilesY, f.depth, lineCand.data(),
                          rowStats.data());
    else
        countScreenAvx2(screenDiff.data(), screenStride, f.grid.tilesX, f.grid.tilesY, f.depth, lineCand.data(),
                        rowStats.data());
#endif
    uint32_t lights = 0;
    for (uint32_t b = 0; b < bandCount; ++b) {
        const uint32_t r0 = b * bandRows, r1 = std::min(rows, r0 + bandRows);
        uint64_t kept = 0;
        bool saturates = false;
        for (uint32_t r = r0; r < r1; ++r) {
            rowLights[r] = lights += uint32_t(rd[r] + rd[rstride + r] + rd[2 * rstride + r] + rd[3 * rstride + r]);
            kept += rowStats[r].kept;
            saturates |= rowStats[r].saturates;
        }
        lineKept[b] = kept;
        bandDirect[b] = saturates ? 0 : 2;
    }
}

// The fill pass's units, once every band's total is known: a band costs about the ids it keeps
// plus its rects. With a few bands per thread one heavy band (a crowded horizon) would leave the
// others idle at the end, so a direct band dearer than a share of the total is cut into pieces
// of whole rows (each piece gathers the band's rects again: an extra pass over them).
void CpuBinner::Impl::planFill(int threads, uint32_t rows)
{
    fillUnits.clear();
    uint64_t total = 0;
    for (uint32_t b = 0; b < bandCount; ++b) total += lineKept[b] + (bandStart[b + 1] - bandStart[b]);
    const uint64_t share = threads > 1 && splitBandsEnabled() ? total / (2 * uint64_t(threads)) + 1 : ~uint64_t(0);
    for (uint32_t b = 0; b < bandCount; ++b) {
        const uint32_t r0 = b * bandRows, nr = std::min(rows, r0 + bandRows) - r0;
        const uint64_t rects = bandStart[b + 1] - bandStart[b], cost = lineKept[b] + rects;
        const uint32_t pieces = bandDirect[b] && cost > share ? uint32_t(std::min<uint64_t>(nr, (cost + share - 1) / share)) : 1;
        const uint32_t per = (nr + pieces - 1) / pieces;
        for (uint32_t y = 0; y < nr; y += per) {
            const uint32_t y1 = std::min(nr, y + per);
            uint64_t kept = 0;
            for (uint32_t r = y; r < y1; ++r) kept += rowStats[r0 + r].kept;
            fillUnits.push_back({b, y, y1, pieces == 1 ? cost : kept + rects * (y1 - y) / nr});
        }
    }
    if (threads > 1)   // (one thread takes them all in any order)
        std::stable_sort(fillUnits.begin(), fillUnits.end(), [](const FillUnit& a, const FillUnit& b) { return a.cost > b.cost; });
}

// Pass 2 of a band, once every band's total is known (packLines):
// compact offsets for its tiles (row-major from the band's start), counts and dropped counts
// (known from the candidates: kept = min(candidates, depth)), then the ids.
void CpuBinner::Impl::fillBand(uint32_t band, Scratch& s, const FrameCtx& f, TileLists& out)
{
    const TileGrid& g = f.grid;
    const uint32_t n = g.tilesX, depth = f.depth;
    const uint32_t r0 = band * bandRows, r1 = std::min(g.tilesY, r0 + bandRows), nr = r1 - r0;
    if (bandDirect[band]) {
        fillBandDirect(band, 0, nr, s, f, out);
        return;
    }
    compactHeaders(band, size_t(r0) * n, nr * n, depth, out);
    bool saturates = false;
    for (uint32_t y = r0; y < r1; ++y) saturates |= rowStats[y].saturates;
    if (!saturates) sweepBand(band, s, f, out);
    else fillBandSaturated(band, s, f, out);
}

// No tile of the band saturates: per row, the row's lights in ascending id are appended to its
// tiles' lists straight in the output. The compact layout keeps a row's lists in one contiguous
// run (about 27 KB in the courtyard at 2000 lights), so its write frontier stays in L1 (with
// lists at a fixed stride of `depth` ids, the tiles' lines alias into a few L1 sets instead).
void CpuBinner::Impl::sweepBand(uint32_t band, Scratch& s, const FrameCtx& f, TileLists& out)
{
    const TileGrid& g = f.grid;
    const uint32_t n = g.tilesX;
    const uint32_t r0 = band * bandRows, r1 = std::min(g.tilesY, r0 + bandRows), nr = r1 - r0;
    const uint32_t ne = bandStart[band + 1] - bandStart[band];
    const TileRect* br = bandRects.data() + bandStart[band];
    growTo(s.cur, n);
    uint32_t* __restrict cur = s.cur.data();
    uint32_t* __restrict idx = out.indices.data();
    bool input = false;   // the band's rects as the sweep's input, made on first use
    for (uint32_t yy = 0; yy < nr; ++yy) {
        const int y = int(r0 + yy);
        const uint32_t* offset = out.offset.data() + size_t(r0 + yy) * n;
        uint32_t* count = out.count.data() + size_t(r0 + yy) * n;
        const RowPlan plan = planRowSweep(n, rowLights[r0 + yy], ne, lineCand.data() + size_t(r0 + yy) * n, f.depth, rowStats[r0 + yy]);
        if (plan.segment) {
            if (!input) bandSweepInput(s, br, ne);
            input = true;
            sweepRowLists(s, ne, y, n, f.depth, plan, lineCand.data() + size_t(r0 + yy) * n, offset, count, idx);
            continue;
        }
        std::copy(offset, offset + n, cur);
        for (uint32_t e = 0; e < ne; ++e) {
            if (br[e].ty0 > y || br[e].ty1 < y) continue;
            appendSpan(idx, cur, br[e].id, br[e].tx0, br[e].tx1);
        }
        for (uint32_t x = 0; x < n; ++x) count[x] = cur[x] - offset[x];
    }
}

// Rows ya..yb-1 of a direct band (countBand): no tile can saturate, so every row is swept (or
// appended, where the cost models say that is cheaper) and its tiles' lists laid out one after the
// other from where the row starts, in tile order either way (any order would be valid, since every
// consumer reads them through offset / count; this one is the same whichever pieces planFill cut
// the band into and whichever way each piece was filled).
void CpuBinner::Impl::fillBandDirect(uint32_t band, uint32_t ya, uint32_t yb, Scratch& s, const FrameCtx& f,
                                     TileLists& out)
{
    const TileGrid& g = f.grid;
    const uint32_t n = g.tilesX;
    const uint32_t r0 = band * bandRows;
    const uint32_t ne = bandStart[band + 1] - bandStart[band];
    uint32_t* offset = out.offset.data() + size_t(r0) * n;
    uint32_t* count = out.count.data() + size_t(r0) * n;
    // Whole rows, or segments of 4 to 64 tiles, by the step costs below: every tile tests all the band's rects, or each segment
    // gathers its rects once and its tiles test only those. A rect of w tiles overlaps about
    // (w + S - 1) / S segments of S tiles.
    const bool wide = rowSweepEnabled();
    const uint64_t lanes = wide ? ROW_SWEEP_LANES : 8;   // (AVX2: the same costs per step of 8)
    auto steps = [lanes](uint64_t lights) { return (lights + lanes - 1) / lanes; };
    const uint64_t tiles = uint64_t(yb - ya) * n;
    uint32_t segment = n;
    // The sweep's and the appends' costs in one unit, fitted to measured per-band times:
    // AVX-512 (steps of 16) on the 2-core AVX-512 VM of session 18, least squares over both scenes'
    // direct bands at 2000 lights, swept at segments of 8-32 tiles and appended: a tile step 3.4
    // TSC ticks, a segment's gather step 29, an appended id 1.08 and a rect 1.9 -- in eighths of an
    // id: 25, 217, 8 and 14. (Session 11's 5 / 12 and 1 / 3 omitted the per-row gathers and chose
    // 8-tile segments for the courtyard's bands, 20 % slower there than 16; over the 28 bands the
    // fit's choices come within 3 % of the fastest option, the old ones 16 %.) AVX2 (steps of 8):
    // 3 and 8 a step against appends' 1 per id and 3 per rect, fitted on the 2-core AVX2 VM of
    // session 13, where appends cost ~4 ticks an id: the courtyard's bands sweep, the landscape's
    // horizon bands still append; 5 / 12 left the courtyard on appends, 2x slower.
    const uint64_t stp = wide ? 25 : 3, gat = wide ? 217 : 8, perId = wide ? 8 : 1, perRect = wide ? 14 : 3;
    uint64_t best = stp * tiles * steps(ne);
    for (uint32_t w = 4; w <= 64 && w < n; w *= 2) {
        const uint64_t segments = (n + w - 1) / w;
        const uint64_t perSegment = (bandWidths[band] + uint64_t(ne) * (w - 1)) / (w * segments);
        const uint64_t cost = gat * segments * steps(ne) + stp * tiles * steps(perSegment);
        if (cost < best) best = cost, segment = w;
    }
    // Or by appends (fillBandDirectAppend), in the same units: perId per id it stores and perRect
    // per rect (its counts and its loop). Short spans in crowded rows (the landscape's horizon)
    // append faster; long spans (the courtyard) sweep faster.
    uint64_t kept = 0;
    for (uint32_t y = ya; y < yb; ++y) kept += rowStats[r0 + y].kept;
    if (ne == 0 || (!wide && !avx2Enabled()) || perId * kept + perRect * uint64_t(ne) < best)
        return fillBandDirectAppend(band, ya, yb, s, f, out);
    std::fill(out.dropped.data() + size_t(r0 + ya) * n, out.dropped.data() + size_t(r0 + yb) * n, 0u);
    // The band's lists lie row after row (each row's extent: the widths of the rects covering it).
    uint32_t rowPos[BAND_ROWS], rowEnd[BAND_ROWS];
    uint32_t pos = uint32_t(lineOffset[band]);
    for (uint32_t y = 0; y < yb; ++y) {
        rowPos[y] = pos;
        rowEnd[y] = pos += uint32_t(rowStats[r0 + y].kept);
    }
    bandSweepInput(s, bandRects.data() + bandStart[band], ne);
    for (auto* v : {&s.segY0, &s.segY1, &s.dirX0, &s.dirX1}) growTo(*v, size_t(ne) + ROW_SWEEP_LANES);
    growTo(s.dirId, size_t(ne) + ROW_SWEEP_LANES);
#if defined(TL_ROW_SWEEP_AVX512)
    const uint32_t nr = std::min(g.tilesY, r0 + bandRows) - r0;
    if (wide)
        sweepBandDirectAvx512(s, ne, r0, ya, yb, ya > 0 || yb < nr, n, f.depth, segment, offset, count,
                              out.indices.data(), rowPos, rowEnd);
    else
        sweepBandDirectAvx2(s, ne, r0, ya, yb, ya > 0 || yb < nr, n, segment, offset, count, out.indices.data(), rowPos,
                            rowEnd);
#endif
    for (uint32_t y = ya; y < yb; ++y) assert(rowPos[y] == rowEnd[y]);
    (void)rowEnd, (void)offset, (void)count;
}

// A direct band's appends: every rect (ascending id) appends its id to its tiles in rows lo..hi,
// row y's cursors at cursors + (y - lo) * stride (each cursor loaded and stored whole, so store
// forwarding always works, unlike appendSpan's overlapping vector cursors). Two kernels, the same
// lists: Steps = a span in branch-free steps of APPEND_STEP tiles (tiles past its end store to a
// sink and keep their cursors; cursor rows have APPEND_STEP - 1 cells of slack), so the loop's exit
// is a branch the predictor gets right where a loop per tile mispredicts once per span (fill -35 %
// on the landscape, session 13's AVX2 VM); Steps = false: that loop per tile, faster on the
// AVX-512 VMs of sessions 11-12 and 18-19 (the sink lanes' written-back cursors there delay the
// next rect's loads of them): 1.35x while both kernels spilled values of their loops, 1.15x since
// (session 19). appendInSteps() picks one per process by timing both.
template <bool Steps>
inline void appendRects(const TileRect* r, const TileRect* rEnd, int lo, int hi, uint32_t* __restrict cursors,
                        uint32_t stride, uint32_t* __restrict idx)
{
    [[maybe_unused]] uint32_t sink = 0;
    // (a rect's span as a pointer and a width, its rows as a count: few values live, so nothing
    // of the inner loop is spilled -- the loop's end on the stack cost it a fourth memory access
    // per id, ~7 % of the landscape's frame on session 19's AVX-512 VM)
    for (; r != rEnd; ++r) {
        const TileRect& l = *r;
        const uint32_t id = l.id;
        const int y0 = std::max(int(l.ty0), lo), y1 = std::min(int(l.ty1), hi);
        if (y0 > y1) continue;
        uint32_t* c = cursors + size_t(y0 - lo) * stride + l.tx0;
        const int w = l.tx1 + 1 - l.tx0;
        assert(w > 0);   // (the do-while loops below; empty rects are never emitted)
        for (int rowsLeft = y1 - y0 + 1; rowsLeft > 0; --rowsLeft, c += stride) {
            uint32_t* __restrict p = c;
            if constexpr (Steps) {
                int left = w;
                do {
#pragma GCC unroll 8
                    for (int k = 0; k < int(APPEND_STEP); ++k) {
                        const uint32_t q = p[k];
                        const bool in = k < left;
                        *(in ? idx + q : &sink) = id;
                        p[k] = q + in;
                    }
                    p += APPEND_STEP;
                    left -= int(APPEND_STEP);
                } while (left > 0);
            } else {
                uint32_t* const pe = c + w;
                do idx[(*p)++] = id;
                while (++p != pe);
            }
        }
    }
}

// Which append kernel this machine runs faster: TILELAB_CPU_APPEND=steps / scalar decides, else
// both are timed once per process on a synthetic band like the landscape's horizon (below; ~20 us
// a run, 21 rounds: well under a millisecond), the median ratio decides (setAppendInSteps
// overrides). Either gives the same lists.
static std::atomic<int> gAppendSteps{-1};   // -1: not decided yet; 0: per tile; 1: in steps
static std::atomic<double> gAppendRatio{0.0};   // the timing's steps / per-tile ratio (0: not timed)

void setAppendInSteps(bool steps) { gAppendSteps.store(steps ? 1 : 0, std::memory_order_relaxed); }

// The timing itself, once per process (a function-local static: threads that ask at once wait
// for the one that times, rather than timing side by side); the median steps / per-tile ratio.
static double timedAppendRatio()
{
    static const double ratio = [] {
        // A band like the landscape's horizon at 2000 lights (its measured rects: ~1,300 per band
        // of 4 rows x 120 tiles, widths mostly 2-5 tiles with a tail to 20, 1-4 rows; ~13k ids).
        constexpr uint32_t N = 120, ROWS = 4, RECTS = 1300, STRIDE = N + APPEND_STEP;
        static constexpr uint8_t widths[32] = {1, 2, 2, 2, 2, 2, 2, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 4, 4, 4,
                                               4, 4, 4, 5, 5, 5, 6, 6, 7, 8, 11, 16};
        static constexpr uint8_t heights[8] = {1, 1, 1, 2, 2, 2, 3, 4};
        std::vector<TileRect> rects(RECTS);
        std::vector<uint32_t> count(size_t(ROWS) * STRIDE, 0), start(count.size()), cur(count.size());
        uint32_t seed = 12345u;
        auto rnd = [&](uint32_t m) { seed = seed * 1664525u + 1013904223u; return (seed >> 8) % m; };
        for (uint32_t i = 0; i < RECTS; ++i) {
            const uint32_t w = widths[rnd(32)], h = heights[rnd(8)], x0 = rnd(N - w + 1), y0 = rnd(ROWS - h + 1);
            rects[i] = {i, int16_t(x0), int16_t(y0), int16_t(x0 + w - 1), int16_t(y0 + h - 1)};
            for (uint32_t y = y0; y < y0 + h; ++y)
                for (uint32_t x = x0; x < x0 + w; ++x) ++count[size_t(y) * STRIDE + x];
        }
        uint32_t total = 0;
        for (size_t t = 0; t < count.size(); ++t) start[t] = total, total += count[t];
        std::vector<uint32_t> idx(total);
        auto run = [&](bool steps) {
            std::copy(start.begin(), start.end(), cur.begin());
            const auto t0 = std::chrono::steady_clock::now();
            if (steps) appendRects<true>(rects.data(), rects.data() + RECTS, 0, ROWS - 1, cur.data(), STRIDE, idx.data());
            else appendRects<false>(rects.data(), rects.data() + RECTS, 0, ROWS - 1, cur.data(), STRIDE, idx.data());
            return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        };
        // Rounds of both, back to back in alternating order; the median of the rounds' ratios
        // (a clock ramping up, or another process, slows both kernels of a round alike).
        std::vector<double> ratios;
        run(false), run(true);   // (warm-up)
        for (int round = 0; round < 21; ++round) {
            const bool stepsFirst = round & 1;
            const double a = run(stepsFirst), b = run(!stepsFirst);
            ratios.push_back(stepsFirst ? a / b : b / a);   // steps / per tile
        }
        std::nth_element(ratios.begin(), ratios.begin() + 10, ratios.end());
        return ratios[10];
    }();
    return ratio;
}

bool appendInSteps()
{
    int v = gAppendSteps.load(std::memory_order_relaxed);
    if (v >= 0) return v == 1;
    if (const char* e = std::getenv("TILELAB_CPU_APPEND"); e && (std::strcmp(e, "steps") == 0 || std::strcmp(e, "scalar") == 0)) {
        v = std::strcmp(e, "steps") == 0 ? 1 : 0;
    } else {
        const double r = timedAppendRatio();
        gAppendRatio.store(r, std::memory_order_relaxed);
        v = r < 1.0 ? 1 : 0;
    }
    int expected = -1;   // (a setAppendInSteps meanwhile wins)
    gAppendSteps.compare_exchange_strong(expected, v, std::memory_order_relaxed);
    return gAppendSteps.load(std::memory_order_relaxed) == 1;
}

double appendStepsRatio() { return appendInSteps(), gAppendRatio.load(std::memory_order_relaxed); }

// The band height of the fast Drop path: setBandRows, else TILELAB_CPU_BAND_ROWS=4|8, else
// 0 (chosen per frame by ModeChoice).
static std::atomic<int> gBandRows{-1};   // -1: not read yet
void setBandRows(uint32_t rows) { gBandRows.store(rows == 4 || rows == 8 ? int(rows) : 0, std::memory_order_relaxed); }
uint32_t bandRowsSetting()
{
    int v = gBandRows.load(std::memory_order_relaxed);
    if (v < 0) {
        const char* e = std::getenv("TILELAB_CPU_BAND_ROWS");
        v = e && std::strcmp(e, "4") == 0 ? 4 : e && std::strcmp(e, "8") == 0 ? 8 : 0;
        int expected = -1;   // (a setBandRows meanwhile wins)
        gBandRows.compare_exchange_strong(expected, v, std::memory_order_relaxed);
        v = gBandRows.load(std::memory_order_relaxed);
    }
    return uint32_t(v);
}

// Rows ya..yb-1 of a direct band by appends: the rows' per-tile counts from a difference array
// per row over the band's rects, the row's lists laid out tile after tile from where the row
// starts, then every rect appends its id to its tiles (appendRects), rects in ascending id (so
// are the lists).
void CpuBinner::Impl::fillBandDirectAppend(uint32_t band, uint32_t ya, uint32_t yb, Scratch& s, const FrameCtx& f,
                                           TileLists& out)
{
    const uint32_t n = f.grid.tilesX, stride = n + APPEND_STEP;   // (a difference array's n + 1, and the slack)
    const uint32_t r0 = band * bandRows, nr = yb - ya;
    const uint32_t e0 = bandStart[band], e1 = bandStart[band + 1];
    uint32_t* offset = out.offset.data() + size_t(r0 + ya) * n;
    uint32_t* count = out.count.data() + size_t(r0 + ya) * n;
    std::fill(out.dropped.data() + size_t(r0 + ya) * n, out.dropped.data() + size_t(r0 + yb) * n, 0u);
    uint32_t pos = uint32_t(lineOffset[band]);
    for (uint32_t y = 0; y < ya; ++y) pos += uint32_t(rowStats[r0 + y].kept);
    const int lo = int(r0 + ya), hi = int(r0 + yb) - 1;
    const TileRect* br = bandRects.data();
    uint32_t* __restrict idx = out.indices.data();
    // Every rect appends its id to its tiles in rows lo..hi (row y's cursors at cursors + y * stride).
    auto append = [&](uint32_t* __restrict cursors) {
        if (appendInSteps()) appendRects<true>(br + e0, br + e1, lo, hi, cursors, stride, idx);
        else appendRects<false>(br + e0, br + e1, lo, hi, cursors, stride, idx);
    };
    if (bandDirect[band] == 2) {
        // countBand counted every tile (lineCand): offsets from those counts; the cursors a
        // copy of them, with the slack.
        const uint32_t* cand = lineCand.data() + size_t(r0 + ya) * n;
        growTo(s.cur, size_t(nr) * stride);
        uint32_t* cur = s.cur.data();
#if defined(TL_ROW_SWEEP_AVX512)
        if (rowSweepEnabled() || avx2Enabled()) {   // (16 / 8 tiles per step)
            if (rowSweepEnabled()) rowOffsetsAvx512(cand, n, nr, pos, offset, count, cur, stride);
            else rowOffsetsAvx2(cand, n, nr, pos, offset, count, cur, stride);
            append(cur);
            return;
        }
#endif
        std::copy_n(cand, size_t(nr) * n, count);
        for (uint32_t yy = 0; yy < nr; ++yy)
            for (uint32_t x = 0; x < n; ++x) {
                const size_t t = size_t(yy) * n + x;
                offset[t] = cur[size_t(yy) * stride + x] = pos;
                pos += cand[t];
            }
        append(cur);
        return;
    }
    growTo(s.cur, size_t(nr) * stride);
    uint32_t* __restrict cur = s.cur.data();
    std::fill(cur, cur + size_t(nr) * stride, 0u);
    for (uint32_t e = e0; e < e1; ++e) {
        const TileRect& l = br[e];
        for (int y = std::max(int(l.ty0), lo), y1 = std::min(int(l.ty1), hi); y <= y1; ++y) {
            uint32_t* d = cur + size_t(y - lo) * stride;
            d[l.tx0] += 1;
            d[l.tx1 + 1] -= 1;
        }
    }
    for (uint32_t yy = 0; yy < nr; ++yy) {
        uint32_t* d = cur + size_t(yy) * stride;
        uint32_t* off = offset + size_t(yy) * n;
        uint32_t* cnt = count + size_t(yy) * n;
        uint32_t run = 0;
        for (uint32_t x = 0; x < n; ++x) {
            run += d[x];
            off[x] = pos;
            cnt[x] = run;
            d[x] = pos;
            pos += run;
        }
    }
    append(cur);
}

// Some tile of the band saturates: lights in ascending id, each written into the tiles of its
// rect that still have room (the thesis's first come, first kept); rows and tiles that are full
// are skipped with a union-find "next non-full", so a saturated band costs O(lights + stored).
void CpuBinner::Impl::fillBandSaturated(uint32_t band, Scratch& s, const FrameCtx& f, TileLists& out)
{
    const TileGrid& g = f.grid;
    const uint32_t n = g.tilesX, depth = f.depth, stride = n + 1;
    const uint32_t r0 = band * bandRows, r1 = std::min(g.tilesY, r0 + bandRows), nr = r1 - r0;
    growTo(s.bandNext, size_t(nr) * stride);
    growTo(s.rowNext, nr + 1);
    growTo(s.rowFull, nr);
    uint32_t* next = s.bandNext.data();
    uint32_t* rowNext = s.rowNext.data();
    uint32_t* rowFull = s.rowFull.data();
    uint32_t* count = out.count.data() + size_t(r0) * n;
    const uint32_t* offset = out.offset.data() + size_t(r0) * n;
    uint32_t* indices = out.indices.data();
    const int br0 = int(r0), br1 = int(r1) - 1;
    const TileRect* br = bandRects.data() + bandStart[band];
    const uint32_t ne = bandStart[band + 1] - bandStart[band];
    // Rows the vector sweep builds (planRowSweep) are done first and count as full for the walk.
    bool input = false;
    uint32_t walked = 0;
    for (uint32_t y = 0; y < nr; ++y) {
        rowNext[y] = y;
        const RowPlan plan = planRowSweep(n, rowLights[r0 + y], ne, lineCand.data() + size_t(r0 + y) * n, depth, rowStats[r0 + y]);
        if (plan.segment) {
            if (!input) bandSweepInput(s, br, ne);
            input = true;
            sweepRowLists(s, ne, int32_t(r0 + y), n, depth, plan, lineCand.data() + size_t(r0 + y) * n, offset + y * n,
                          count + y * n, indices);
            rowNext[y] = y + 1;
            continue;
        }
        ++walked;
        for (uint32_t x = 0; x <= n; ++x) next[y * stride + x] = x;
        std::fill(count + y * n, count + (y + 1) * n, 0u);
        rowFull[y] = 0;
    }
    rowNext[nr] = nr;
    if (walked == 0) return;
    for (uint32_t e = 0; e < ne; ++e) {
        if ((e & 63) == 0 && findNonFull(rowNext, 0) >= nr) break;   // every row full: the rest only drops
        const TileRect l = br[e];
        const uint32_t y0 = uint32_t(std::max(int(l.ty0), br0) - br0), y1 = uint32_t(std::min(int(l.ty1), br1) - br0);
        const uint32_t x0 = uint32_t(l.tx0), x1 = uint32_t(l.tx1);
        for (uint32_t y = findNonFull(rowNext, y0); y <= y1; y = findNonFull(rowNext, y + 1)) {
            dropIntoRow(l.id, x0, x1, depth, next + y * stride, count + y * n, indices, offset + y * n, [&] {
                if (++rowFull[y] == n) rowNext[y] = y + 1;   // the row is full: later lights skip it
            });
        }
    }
}

CpuBinner::Impl::FastSplit CpuBinner::Impl::startFast(size_t count, bool rects)
{
    int threads = count < PARALLEL_MIN_LIGHTS ? 1 : resolvedThreads();
    // The modes this frame may use (ModeChoice.h), as a set (bit m = mode m; a mode's value is its
    // MODE_* bits): all cores only where that is faster here (threads = 0), bands of 4 or 8 rows
    // (rects) whichever is, unless bandRowsSetting() says.
    const bool choosesThreads = threads > 1 && options.threads == 0;
    uint32_t allowed = choosesThreads ? (1u << MODE_ALL_THREADS) | 1u : 1u;
    if (rects) {
        const uint32_t fixed = bandRowsSetting();
        if (fixed == 8) allowed <<= MODE_TALL_BANDS;   // (each mode m -> m | MODE_TALL_BANDS)
        else if (fixed == 0) allowed |= allowed << MODE_TALL_BANDS;
    }
    int mode = std::countr_zero(allowed);
    if (std::popcount(allowed) > 1) {
        choiceMade = rects ? &rectsChoice : &rowsChoice;
        mode = choiceMade->next(count, allowed);
    }
    if (choosesThreads && !(mode & MODE_ALL_THREADS)) threads = 1;
    if (rects) bandShift = mode & MODE_TALL_BANDS ? 3 : 2;
    lastThreads = threads;
    if (threads > 1 && (!pool || pool->size() != threads)) pool = std::make_unique<WorkerPool>(threads);
    // A few chunks per thread, so that a worker that wakes late still finds some, and whoever
    // is there takes them.
    const uint32_t chunks = uint32_t(std::clamp<size_t>(count / CHUNK_LIGHTS, size_t(threads), size_t(CHUNKS_PER_THREAD) * threads));
    growTo(chunkEnd, chunks);
    growTo(chunkVisible, chunks);
    if (scratch.size() < size_t(threads)) scratch.resize(threads);
    phases.reset();
    return {count, threads, chunks};
}

uint32_t CpuBinner::Impl::chunkLineStarts(uint32_t chunks, uint32_t lines, uint32_t* lineStart)
{
    uint32_t pos = 0;
    for (uint32_t l = 0; l < lines; ++l) {
        lineStart[l] = pos;
        for (uint32_t c = 0; c < chunks; ++c) {
            rowCursor[size_t(c) * lines + l] = pos;
            pos += rowCount[size_t(c) * lines + l];
        }
    }
    lineStart[lines] = pos;
    return pos;
}

// Chunk c's write cursors (rowCursor's row), copied into the thread's scratch: neighbouring
// chunks' cursors share cache lines, and on the 2-core VM of docs/RESULTS.md a line passed
// between cores costs ~250 ns (with the cursors written in place, binFastRects' copy phase took
// 2.5x longer on 2 threads than on 1).
uint32_t* CpuBinner::Impl::chunkCursors(Scratch& s, uint32_t c, uint32_t lines) const
{
    growTo(s.cur, lines);
    std::copy_n(rowCursor.data() + size_t(c) * lines, lines, s.cur.data());
    return s.cur.data();
}

uint32_t CpuBinner::Impl::visibleOfChunks(uint32_t chunks) const
{
    uint32_t visible = 0;
    for (uint32_t c = 0; c < chunks; ++c) visible += chunkVisible[c];
    return visible;
}

void CpuBinner::Impl::binFastRects(std::span<const glm::vec4> lights, const FrameCtx& f, TileLists& out)
{
    const FastSplit split = startFast(lights.size(), true);
    const int threads = split.threads;
    const uint32_t chunks = split.chunks;   // chunks of lights: bounds, then their rects into the band lists
    const uint32_t rows = f.grid.tilesY;
    bandRows = 1u << bandShift;
    bandCount = (rows + bandRows - 1) / bandRows;
    growTo(rects, lights.size());
    growTo(chunkRectPtr, chunks);
    growTo(chunkRectCount, chunks);
    if (f.refine && chunkRows.size() < chunks) chunkRows.resize(chunks);
    growTo(rowCount, size_t(chunks) * bandCount);
    growTo(rowCursor, size_t(chunks) * bandCount);
    growTo(bandStart, bandCount + 1);
    prepareLines(bandCount, f.grid.tileCount());
    growTo(rowLights, rows);
    growTo(rowStats, rows);
    growTo(bandDirect, bandCount);
    const uint32_t bands = bandCount;
    // The counts of every tile from a difference grid of the whole screen, its updates made as
    // the rects are copied (once per rect, not per band it spans; no coarse pre-check, no
    // per-band set-up), instead of countBand per band. Same lists: only who counts changes. Each
    // thread updates its own copy of the grid (and of the rows' and bands' sums), countScreen
    // adds them up (integer sums: the same counts whichever thread copied which chunk).
    // (AVX-512 / AVX2: the grid's sums 16 / 8 tiles per step; its lanes' row sums must stay within int32.)
    const uint32_t n = f.grid.tilesX;
    const uint32_t lanes = rowSweepEnabled() ? 16 : avx2Enabled() ? 8 : 0;
    // With several threads only where the rects are many against the copies to add up (four
    // updates a rect against one add a cell and copy: measured on the 2-core VM at 2 threads,
    // 100k lights ~10 % faster, 2000 lights a few % slower, so those stay on countBand).
    const uint32_t stride = (n + 1 + 15) & ~15u;
    const size_t cells = size_t(rows + 1) * stride;
    const bool wholeScreen = lanes && uint64_t(lights.size()) * ((n + lanes - 1) / lanes) < (1u << 31) &&
                             (threads == 1 || size_t(threads - 1) * cells <= 4 * lights.size());
    screenCopies = wholeScreen ? uint32_t(threads) : 1;
    growTo(bandWidths, size_t(bandCount) * screenCopies);
    if (wholeScreen) {
        screenStride = stride;
        screenCells = cells;
        growTo(screenDiff, screenCells * screenCopies);
        growTo(lineCand, size_t(rows) * n + 16);   // (countScreen's last 16-tile store of a row overruns it)
        growTo(screenRowDiff, size_t(4) * (rows + 1) * screenCopies);
        growTo(screenUsed, screenCopies);
        std::fill(screenUsed.begin(), screenUsed.begin() + screenCopies, uint8_t(0));
    }
    // Four phases, each a set of tasks; the thread that finishes a phase's last task runs the
    // step between it and the next phase, then opens the next one (Phases::run).
    auto region = [&](int tid) {
        Scratch& sc = scratch[tid];
        // 0: bounds and rects per chunk, each chunk's rects per band (counting sort: chunk
        //    order + ascending slots = ascending light id) | band starts, each chunk's cursors
        phases.run(0, [&] { return chunks; }, [&](uint32_t c) {
            rectsChunk(lights, split.begin(c), split.begin(c + 1), f, c, sc, rowCount.data() + size_t(c) * bands);
        }, [&] {
            growTo(bandRects, chunkLineStarts(chunks, bands, bandStart.data()));
            if (!wholeScreen) orderBands([&](uint32_t b) { return uint64_t(bandStart[b + 1] - bandStart[b]); });
        });
        // 1: the chunks' rects copied into the band lists
        phases.run(1, [&] { return chunks; }, [&](uint32_t c) {
            if (wholeScreen) copyChunk<true>(c, tid, sc, f);
            else copyChunk<false>(c, tid, sc, f);
        }, [] {});
        // 2: per band, the counts (dearest bands first: with a handful of bands per thread, the
        //    order decides how evenly the threads finish) | each band's start, the fill's units
        phases.run(2, [&] { return wholeScreen ? 1u : bands; }, [&](uint32_t k) {
            if (wholeScreen) countScreen(f);
            else countBand(bandOrder[k], sc, f);
        }, [&] {
            packLines(bands, out);   // bands one after the other, tiles row-major inside
            planFill(threads, rows);
        });
        // 3: the lists
        phases.run(3, [&] { return uint32_t(fillUnits.size()); }, [&](uint32_t u) {
            const FillUnit& w = fillUnits[u];
            if (bandDirect[w.band]) fillBandDirect(w.band, w.y0, w.y1, sc, f, out);
            else fillBand(w.band, sc, f, out);
        }, [] {});
        if (tid == 0) phases.waitOpen(4);   // (the caller returns with every list written)
    };
    if (threads > 1) pool->runOpen(region);
    else region(0);
    out.visibleLights = visibleOfChunks(chunks);
}

void CpuBinner::Impl::binFast(std::span<const glm::vec4> lights, const FrameCtx& f, TileLists& out)
{
    if (options.overflow == OverflowPolicy::Drop) return binFastRects(lights, f, out);
    const FastSplit split = startFast(lights.size(), false);
    const int threads = split.threads;
    const uint32_t chunks = split.chunks;
    const uint32_t rows = f.grid.tilesY, tiles = f.grid.tileCount();
    const bool unbounded = options.overflow == OverflowPolicy::Unbounded;
    const bool spansInA2 = unbounded;   // (Importance: slots, its rows need the records)
    growTo(recs, lights.size());
    growTo(rowCount, size_t(chunks) * rows);
    growTo(rowCursor, size_t(chunks) * rows);
    growTo(rowStart, rows + 1);
    // The phases of binFastRects (tasks claimed by whichever threads are there), by rows.
    auto region = [&](int tid) {
        Scratch& sc = scratch[tid];
        // 0 (A): records + per-row counts, per chunk of lights | row starts, each chunk's cursors
        phases.run(0, [&] { return chunks; }, [&](uint32_t c) {
            const size_t i0 = split.begin(c), i1 = split.begin(c + 1);
            uint32_t* rc = rowCount.data() + size_t(c) * rows;
            std::fill(rc, rc + rows, 0u);
            size_t slot = i0;
            uint32_t visible = 0;
            for (size_t i = i0; i < i1; ++i) {
                const RecResult res = computeRec(uint32_t(i), lights[i], f, recs[slot]);
                if (res == RecResult::Culled) continue;
                ++visible;
                if (res != RecResult::Tiles) continue;
                for (int ty = recs[slot].ty0; ty <= recs[slot].ty1; ++ty) ++rc[ty];
                ++slot;
            }
            chunkEnd[c] = uint32_t(slot);
            chunkVisible[c] = visible;
        }, [&] {
            const uint32_t pos = chunkLineStarts(chunks, rows, rowStart.data());
            if (spansInA2) growTo(rowSpans, pos);
            else growTo(rowList, pos);
        });
        // 1 (A2): row lists, per chunk; chunk order + ascending slots = ascending light id within
        // each row. Unbounded: each light's span per row is computed here, while its
        // record is hot, and stored with its id (the row passes then read only their entries).
        phases.run(1, [&] { return chunks; }, [&](uint32_t c) {
            uint32_t* cursor = chunkCursors(sc, c, rows);
            const size_t s0 = split.begin(c), s1 = chunkEnd[c];
            if (spansInA2) {
                for (size_t s = s0; s < s1; ++s) {
                    const LightRec& l = recs[s];
                    LineSpanCache lines;
                    for (int ty = l.ty0; ty <= l.ty1; ++ty) {
                        const RowSpan rs = rowSpan(l, uint32_t(ty), f, &lines);
                        rowSpans[cursor[ty]++] = {l.id, int16_t(rs.tx0), int16_t(rs.tx1)};
                    }
                }
            } else {
                for (size_t s = s0; s < s1; ++s)
                    for (int ty = recs[s].ty0; ty <= recs[s].ty1; ++ty) rowList[cursor[ty]++] = uint32_t(s);
            }
        }, [] {});
        // 2 (B): per row (a row owns its tiles): Importance: the lists; Unbounded: the counts |
        //    offsets
        phases.run(2, [&] { return rows; }, [&](uint32_t row) { processRow(row, sc, f, out); }, [&] {
            if (unbounded) {
                uint32_t sum = 0;
                for (uint32_t t = 0; t < tiles; ++t) {
                    out.offset[t] = sum;
                    sum += out.count[t];
                }
                out.indices.resize(sum);
            }
        });
        // 3: per row, the ids (Unbounded)
        phases.run(3, [&] { return unbounded ? rows : 0u; }, [&](uint32_t row) { fillRowUnbounded(row, sc, f, out); },
                   [] {});
        if (tid == 0) phases.waitOpen(4);   // (the caller returns with every list written)
    };
    if (threads > 1) pool->runOpen(region);
    else region(0);
    out.visibleLights = visibleOfChunks(chunks);
}

// ---- 6 CpuBinner ------------------------------------------------------------------------
CpuBinner::CpuBinner() : mImpl(std::make_unique<Impl>())
{
    appendInSteps();   // (the append kernel is timed here, once per process, not inside a frame's bin())
}
CpuBinner::~CpuBinner() = default;

void CpuBinner::setOptions(const BinningOptions& options)
{
    assert(options.tileDepth >= 1);
    // (the choosers' modes 0 and 2 mean one thread with threads = 0, `threads` threads else: a
    // change of it makes their times another mode's)
    if (options.threads != mImpl->options.threads) {
        mImpl->rowsChoice = ModeChoice{};
        mImpl->rectsChoice = ModeChoice{};
    }
    mImpl->options = options;
}

const BinningOptions& CpuBinner::options() const { return mImpl->options; }
double CpuBinner::lastMs() const { return mImpl->lastMs; }
int CpuBinner::threadCount() const { return mImpl->resolvedThreads(); }
int CpuBinner::lastThreads() const { return mImpl->options.variant == CpuTilerVariant::Thesis ? 1 : mImpl->lastThreads; }
uint32_t CpuBinner::lastBandRows() const { return 1u << mImpl->bandShift; }

void CpuBinner::bin(std::span<const glm::vec4> lightsWorld, const glm::mat4& view, const glm::mat4& proj,
                    const TileGrid& grid, TileLists& out, std::span<const glm::vec2> tileDepth,
                    std::span<const float> lightPower)
{
    const auto start = std::chrono::steady_clock::now();
    assert(grid.tileCount() > 0 && grid.tilesX < 32768 && grid.tilesY < 32768);
    FrameCtx f;
    f.view = ViewSetup::make(view, proj, glm::vec2(float(grid.width), float(grid.height)));
    f.grid = grid;
    f.method = mImpl->options.bounds;
    f.refine = mImpl->options.refineRows && f.method == BoundsMethod::Sphere;
    f.depth = std::max(1u, mImpl->options.tileDepth);
    if (tileDepth.size() == grid.tileCount()) f.tileDepth = tileDepth.data();
    if (lightPower.size() == lightsWorld.size()) f.lightPower = lightPower.data();
    const glm::mat4& p = f.view.proj;
    const glm::vec4 r0 = gpu::tl_projRow(p, 0), r1 = gpu::tl_projRow(p, 1), r2 = gpu::tl_projRow(p, 2),
                    r3 = gpu::tl_projRow(p, 3);
    const glm::vec4 viewPlanes[6] = {r3 + r2, r3 - r2, r3 + r0, r3 - r0, r3 + r1, r3 - r1};
    for (int i = 0; i < 6; ++i) {
        const glm::vec4 w = viewPlanes[i] * f.view.view;  // plane in world space: row vector * view
        f.worldPlanes[i] = w / glm::length(glm::vec3(w));
    }
    if (f.refine) {   // (only rowSpan reads the row boundaries' slopes)
        for (auto* v : {&mImpl->lineK, &mImpl->lineQ, &mImpl->lineInvQ, &mImpl->lineBMin}) growTo(*v, grid.tilesY + 8);
        for (uint32_t j = 0; j < grid.tilesY + 8; ++j) {
            const glm::vec2 kq = j <= grid.tilesY ? gpu::tl_screenLineSlope(p, f.view.viewport,
                                                                            float(std::min(j * grid.tileSize, grid.height)))
                                                  : glm::vec2(0.0f, 1.0f);
            mImpl->lineK[j] = kq.x, mImpl->lineQ[j] = kq.y;
            mImpl->lineInvQ[j] = 1.0f / kq.y, mImpl->lineBMin[j] = f.view.nearZ * kq.y;
        }
        f.lineK = mImpl->lineK.data();
        f.lineQ = mImpl->lineQ.data();
        f.lineInvQ = mImpl->lineInvQ.data();
        f.lineBMin = mImpl->lineBMin.data();
    }
    if ((grid.tileSize & (grid.tileSize - 1)) == 0) f.tileInv = 1.0f / float(grid.tileSize);
    f.sf.set(f.worldPlanes, f.view.view, f.view.proj, f.view.nearZ, f.view.viewport.x, f.view.viewport.y);
    mImpl->prepareOut(f, out);
    mImpl->choiceMade = nullptr;
    if (mImpl->options.variant == CpuTilerVariant::Thesis) mImpl->binThesis(lightsWorld, f, out);
    else mImpl->binFast(lightsWorld, f, out);
    mImpl->lastMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    if (mImpl->choiceMade) mImpl->choiceMade->record(mImpl->lastMs);
}

}  // namespace tl::binning
