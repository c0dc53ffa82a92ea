// bench_binning: the CPU binner at 1920x1080 on two scenes like the thesis's.
//   courtyard  enclosed: lights in a 40 x 15 x 20 m box just in front of the camera (Sponza-like),
//              radius 1..3 m, tile depth 255 (the thesis's Sponza setting)
//   landscape  open: lights 0.5..3 m above a 400 x 400 m terrain, camera 15 m up looking over it,
//              radius 2..8 m, tile depth 128 (the thesis's Grass setting)
// Names: bin/<scene>/<variant>/<bounds>/<policy>/S<tile>/L<lights>[/T<threads>]
// Counters: items_per_second = lights binned per second; inserts = light-tile pairs handled
// (stored + dropped) per second; refs_per_tile, visible, saturated = per-frame values.
// Real time is reported (the fast variant runs on several threads).
// goal/<scene>/S16/L<lights>: issue 3's speed-up, measured paired: every iteration bins the same
// frame with the thesis loop and with the fast variant (all cores), in alternating order, each
// timed on its own; counters thesis_us / fast_us (means) and speedup = their ratio. On a machine
// whose speed drifts (a VM: up to 1.5x within minutes) this ratio is steadier than two separate
// cases' times, which are measured minutes apart. goal/.../T1: the same with the fast variant on
// one thread (what ModeChoice picks at 2000 lights where waking a worker costs more than it brings).
// paced/<scene>/<variant>[/sphere+rows]/S16/L<lights>[/T<threads>]: one bin() per "frame", the calling thread
// busy for 2 ms in between (the rest of a frame), so the pool's workers have gone to sleep when
// it starts, as in the app; the time of bin() alone. Back-to-back cases find them still spinning.
#include <benchmark/benchmark.h>

#include <chrono>
#include <map>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "CpuBinner.h"
#include "ModeChoice.h"

using namespace tl::binning;

namespace {

enum class SceneKind { Courtyard, Landscape };

// Frames binned before a case is timed, paced as the timed ones: the buffers and the pool, and the
// fast variant's first measurement of each of its modes (ModeChoice.h: a burst of BURST frames
// per mode, one thread or all x bands of 4 or 8 rows), so that a case times the steady state a
// running app is in -- at 100k lights a case runs only ~10-30 frames, of which those 12 would
// otherwise be most.
constexpr int WARMUP_FRAMES = 1 + ModeChoice::MODES * int(ModeChoice::BURST);

struct BenchScene {
    glm::mat4 view, proj;
    std::vector<glm::vec4> lights;
    uint32_t depth;
};

const BenchScene& scene(SceneKind kind, uint32_t count)
{
    static std::map<std::pair<int, uint32_t>, BenchScene> cache;
    auto it = cache.find({int(kind), count});
    if (it != cache.end()) return it->second;
    BenchScene s;
    std::mt19937 rng(1234 + count);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    const float aspect = 1920.0f / 1080.0f;
    s.lights.reserve(count);
    if (kind == SceneKind::Courtyard) {
        s.view = glm::lookAt(glm::vec3(0, 2, 0), glm::vec3(0, 5, -15), glm::vec3(0, 1, 0));
        s.proj = glm::perspective(glm::radians(60.0f), aspect, 0.1f, 200.0f);
        for (uint32_t i = 0; i < count; ++i)
            s.lights.emplace_back(-20.0f + 40.0f * u(rng), 15.0f * u(rng), -25.0f + 20.0f * u(rng), 1.0f + 2.0f * u(rng));
        s.depth = 255;
    } else {
        s.view = glm::lookAt(glm::vec3(0, 15, 20), glm::vec3(0, 0, -150), glm::vec3(0, 1, 0));
        s.proj = glm::perspective(glm::radians(60.0f), aspect, 0.1f, 1000.0f);
        for (uint32_t i = 0; i < count; ++i)
            s.lights.emplace_back(-200.0f + 400.0f * u(rng), 0.5f + 2.5f * u(rng), -400.0f * u(rng), 2.0f + 6.0f * u(rng));
        s.depth = 128;
    }
    return cache.emplace(std::pair{int(kind), count}, std::move(s)).first->second;
}

struct Case {
    SceneKind kind;
    CpuTilerVariant variant;
    BoundsMethod bounds;
    bool refine;
    OverflowPolicy policy;
    uint32_t tile;
    uint32_t lights;
    int threads;  // 0 = all cores
};

void runCase(benchmark::State& state, Case c)
{
    const BenchScene& s = scene(c.kind, c.lights);
    const TileGrid grid = TileGrid::make(1920, 1080, c.tile);
    CpuBinner binner;
    BinningOptions o;
    o.bounds = c.bounds;
    o.refineRows = c.refine;
    o.overflow = c.policy;
    o.variant = c.variant;
    o.tileDepth = s.depth;
    o.threads = c.threads;
    binner.setOptions(o);
    TileLists lists;
    for (int i = 0; i < WARMUP_FRAMES; ++i) binner.bin(s.lights, s.view, s.proj, grid, lists);
    for (auto _ : state) {
        binner.bin(s.lights, s.view, s.proj, grid, lists);
        benchmark::DoNotOptimize(lists.count.data());
        benchmark::ClobberMemory();
    }
    const double inserts = double(lists.totalRefs() + lists.droppedRefs());
    state.SetItemsProcessed(int64_t(state.iterations()) * c.lights);
    state.counters["inserts"] = benchmark::Counter(inserts, benchmark::Counter::kIsIterationInvariantRate);
    state.counters["refs_per_tile"] = lists.meanCount();
    state.counters["visible"] = lists.visibleLights;
    state.counters["saturated"] = lists.saturatedTiles();
}

std::string caseName(const Case& c)
{
    std::string n = "bin/";
    n += c.kind == SceneKind::Courtyard ? "courtyard/" : "landscape/";
    n += std::string(toString(c.variant)) + "/" + std::string(toString(c.bounds));
    if (c.bounds == BoundsMethod::Sphere && c.refine) n += "+rows";
    n += "/" + std::string(toString(c.policy)) + "/S" + std::to_string(c.tile) + "/L" + std::to_string(c.lights);
    if (c.threads) n += "/T" + std::to_string(c.threads);
    return n;
}

void add(const Case& c)
{
    benchmark::RegisterBenchmark(caseName(c).c_str(), runCase, c)->UseRealTime()->Unit(benchmark::kMicrosecond);
}

void runGoal(benchmark::State& state, SceneKind kind, uint32_t count, int fastThreads)
{
    const BenchScene& s = scene(kind, count);
    const TileGrid grid = TileGrid::make(1920, 1080, 16);
    CpuBinner thesis, fast;
    BinningOptions o;
    o.bounds = BoundsMethod::Sphere;
    o.refineRows = false;
    o.overflow = OverflowPolicy::Drop;
    o.tileDepth = s.depth;
    o.variant = CpuTilerVariant::Thesis;
    thesis.setOptions(o);
    o.variant = CpuTilerVariant::Fast;
    o.threads = fastThreads;
    fast.setOptions(o);
    TileLists a, b;
    for (int i = 0; i < WARMUP_FRAMES; ++i) {   // (as timed below: the thesis loop between fast frames)
        thesis.bin(s.lights, s.view, s.proj, grid, a);
        fast.bin(s.lights, s.view, s.proj, grid, b);
    }
    using Clock = std::chrono::steady_clock;
    double thesisS = 0, fastS = 0;
    bool thesisFirst = true;
    for (auto _ : state) {
        auto run = [&](CpuBinner& binner, TileLists& lists, double& sum) {
            const Clock::time_point t0 = Clock::now();
            binner.bin(s.lights, s.view, s.proj, grid, lists);
            benchmark::DoNotOptimize(lists.count.data());
            benchmark::ClobberMemory();
            const double dt = std::chrono::duration<double>(Clock::now() - t0).count();
            sum += dt;
            return dt;
        };
        double dt = 0;
        if (thesisFirst) dt = run(thesis, a, thesisS) + run(fast, b, fastS);
        else dt = run(fast, b, fastS) + run(thesis, a, thesisS);
        thesisFirst = !thesisFirst;
        state.SetIterationTime(dt);
    }
    if (a.totalRefs() != b.totalRefs() || a.droppedRefs() != b.droppedRefs()) state.SkipWithError("the variants' lists differ");
    const double n = double(state.iterations());
    state.counters["thesis_us"] = thesisS / n * 1e6;
    state.counters["fast_us"] = fastS / n * 1e6;
    state.counters["speedup"] = fastS > 0 ? thesisS / fastS : 0.0;
}

void runPaced(benchmark::State& state, SceneKind kind, CpuTilerVariant variant, uint32_t count, int threads, bool refine)
{
    const BenchScene& s = scene(kind, count);
    const TileGrid grid = TileGrid::make(1920, 1080, 16);
    CpuBinner binner;
    BinningOptions o;
    o.bounds = BoundsMethod::Sphere;
    o.refineRows = refine;
    o.overflow = OverflowPolicy::Drop;
    o.tileDepth = s.depth;
    o.variant = variant;
    o.threads = threads;
    binner.setOptions(o);
    TileLists lists;
    using Clock = std::chrono::steady_clock;
    auto restOfFrame = [] {
        for (const Clock::time_point until = Clock::now() + std::chrono::milliseconds(2); Clock::now() < until;) {
        }
    };
    for (int i = 0; i < WARMUP_FRAMES; ++i) restOfFrame(), binner.bin(s.lights, s.view, s.proj, grid, lists);
    for (auto _ : state) {
        restOfFrame();
        const Clock::time_point t0 = Clock::now();
        binner.bin(s.lights, s.view, s.proj, grid, lists);
        benchmark::DoNotOptimize(lists.count.data());
        benchmark::ClobberMemory();
        state.SetIterationTime(std::chrono::duration<double>(Clock::now() - t0).count());
    }
}

// Cost of starting and joining one std::jthread: what a thread-per-call design would pay.
void jthreadSpawnJoin(benchmark::State& state)
{
    for (auto _ : state) {
        std::jthread t([] { benchmark::ClobberMemory(); });
    }
}

}  // namespace

int main(int argc, char** argv)
{
    const auto fast = CpuTilerVariant::Fast, thesis = CpuTilerVariant::Thesis;
    const auto sphere = BoundsMethod::Sphere;
    const auto drop = OverflowPolicy::Drop;
    for (SceneKind k : {SceneKind::Courtyard, SceneKind::Landscape}) {
        // Main grid: both variants, exact bounds with row refinement, the thesis's Drop policy.
        for (uint32_t lights : {16u, 128u, 1024u, 2000u, 10000u, 100000u, 1000000u})
            for (uint32_t tile : {8u, 16u, 32u, 64u})
                for (auto v : {thesis, fast}) add({k, v, sphere, true, drop, tile, lights, 0});
        // Bound methods and policies at 16 px.
        for (uint32_t lights : {2000u, 100000u}) {
            for (auto v : {thesis, fast}) {
                add({k, v, sphere, false, drop, 16, lights, 0});
                add({k, v, BoundsMethod::AabbCorners, false, drop, 16, lights, 0});
                add({k, v, BoundsMethod::NaiveCorners, false, drop, 16, lights, 0});
            }
            add({k, fast, sphere, true, OverflowPolicy::Importance, 16, lights, 0});
            add({k, fast, sphere, true, OverflowPolicy::Unbounded, 16, lights, 0});
            for (int threads : {1, 2}) add({k, fast, sphere, true, drop, 16, lights, threads});
            // The goals' configuration (plain rects, as the thesis): thread scaling of the fast path
            // (4 and 8 threads where the machine has the cores).
            for (int threads : {1, 2, 4, 8})
                if (threads <= 2 || unsigned(threads) <= std::thread::hardware_concurrency())
                    add({k, fast, sphere, false, drop, 16, lights, threads});
        }
        add({k, fast, sphere, true, drop, 16, 256, 1});  // pool dispatch cost: compare with T2
        add({k, fast, sphere, true, drop, 16, 256, 2});
    }
    for (SceneKind k : {SceneKind::Courtyard, SceneKind::Landscape})
        for (uint32_t lights : {2000u, 100000u}) {
            const std::string name = std::string("goal/") + (k == SceneKind::Courtyard ? "courtyard" : "landscape") +
                                     "/S16/L" + std::to_string(lights);
            benchmark::RegisterBenchmark(name.c_str(), runGoal, k, lights, 0)->UseManualTime()->Unit(benchmark::kMicrosecond);
            benchmark::RegisterBenchmark((name + "/T1").c_str(), runGoal, k, lights, 1)->UseManualTime()->Unit(benchmark::kMicrosecond);
        }
    for (SceneKind k : {SceneKind::Courtyard, SceneKind::Landscape}) {
        const std::string sc = k == SceneKind::Courtyard ? "courtyard" : "landscape";
        benchmark::RegisterBenchmark(("paced/" + sc + "/thesis/S16/L2000").c_str(), runPaced, k, thesis, 2000u, 0, false)
            ->UseManualTime()->Unit(benchmark::kMicrosecond);
        for (bool refine : {false, true})   // (sphere+rows: the app's default bounds)
            for (int threads : {0, 1}) {
                const std::string name = "paced/" + sc + "/fast" + (refine ? "/sphere+rows" : "") + "/S16/L2000" +
                                         (threads ? "/T1" : "");
                benchmark::RegisterBenchmark(name.c_str(), runPaced, k, fast, 2000u, threads, refine)
                    ->UseManualTime()->Unit(benchmark::kMicrosecond);
            }
    }
    benchmark::RegisterBenchmark("thread/jthread_spawn_join", jthreadSpawnJoin)->Unit(benchmark::kMicrosecond);
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    // (timed on this CPU, or TILELAB_CPU_APPEND: say which, so a result names its kernel)
    const double ratio = tl::binning::appendStepsRatio();
    benchmark::AddCustomContext("append_kernel", std::string(tl::binning::appendInSteps() ? "steps of 4" : "per tile") +
                                                     (ratio > 0.0 ? " (timed: steps / per tile = " + std::to_string(ratio) + ")" : " (set)"));
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
