// Autotune: builds the tile size x tile depth (x renderer) grid around the current
// settings, runs it with the sweep runner, keeps the configurations without dropped
// light references and prints the fastest with its table (Markdown, stdout).
#include "Autotune.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "Cli.h"

namespace tl {

namespace {

using OJson = nlohmann::ordered_json;

const int TILE_SIZES[] = {8, 16, 32, 64};
const int TILE_DEPTHS[] = {16, 32, 64, 92, 128, 255, 512, 1024};

bool isTiled(const std::string& renderer) { return renderer != "forward" && renderer != "deferred"; }

std::string fmt(double v, int decimals) {
    if (std::isnan(v)) return "–";
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
    return buf;
}

const std::string& valueOf(const SweepPoint& p, const char* key, std::string& tmp) {
    tmp = fieldValueString(p.settings, *findField(key));
    return tmp;
}

}  // namespace

std::vector<std::string> tiledRendererNames() {
    std::vector<std::string> names;
    if (const SettingsField* f = findField("renderer"))
        for (const std::string& c : f->choices)
            if (isTiled(c)) names.push_back(c);
    return names;
}

std::string makeAutotuneSpec(const Settings& current, bool allRenderers, SweepSpec& out) {
    SweepSpec s;
    s.base = current;
    s.warmupFrames = 3;
    s.frames = current.frames > 0 ? current.frames : 10;
    if (allRenderers) {
        SweepAxis r{"renderer", {}};
        for (const std::string& n : tiledRendererNames()) r.values.push_back(n);
        if (r.values.empty()) return "--autotune-renderers: no tiled renderer is available";
        s.axes.push_back(std::move(r));
    } else if (!isTiled(current.renderer)) {
        std::string names;
        for (const std::string& n : tiledRendererNames()) names += (names.empty() ? "" : ", ") + n;
        return "--autotune: renderer '" + current.renderer + "' builds no tile lists (use --renderer with one of: " + names +
               ", or add --autotune-renderers)";
    }
    SweepAxis size{"tile_size", {}};
    for (int v : TILE_SIZES) size.values.push_back(v);
    s.axes.push_back(std::move(size));
    if (current.overflow != "unbounded") {   // unbounded lists ignore the depth: nothing to search
        SweepAxis depth{"tile_depth", {}};
        for (int v : TILE_DEPTHS) depth.values.push_back(v);
        s.axes.push_back(std::move(depth));
    }
    OJson src;
    src["autotune"] = true;
    src["base"] = OJson::parse(toJson(current).dump());
    OJson axes = OJson::object();
    for (const SweepAxis& a : s.axes) axes[a.key] = OJson::parse(nlohmann::json(a.values).dump());
    src["axes"] = axes;
    src["warmup_frames"] = s.warmupFrames;
    src["frames"] = s.frames;
    s.source = src;
    out = std::move(s);
    return "";
}

double rankingMs(const SweepMeasurement& m) {
    double gpu = m.median.empty() ? FrameStats::NA : m.median[0];   // gpu_frame_ms
    if (!std::isnan(gpu)) return gpu;
    const auto& cols = timingColumns();
    for (size_t i = 0; i < cols.size() && i < m.median.size(); ++i)
        if (cols[i] == "cpu_frame_ms") return m.median[i];
    return FrameStats::NA;
}

int pickFastest(const std::vector<SweepMeasurement>& ms) {
    int best = -1;
    for (size_t i = 0; i < ms.size(); ++i) {
        if (!(ms[i].last.droppedRefs == 0)) continue;   // NaN (no tile lists) is not kept either
        if (best < 0) { best = int(i); continue; }
        double t = rankingMs(ms[i]), b = rankingMs(ms[size_t(best)]);
        if (!std::isnan(t) && (std::isnan(b) || t < b)) best = int(i);
    }
    return best;
}

std::string autotuneReport(const SweepSpec& spec, const GridResult& r) {
    std::ostringstream o;
    const Settings& b = spec.base;
    bool gpuTimes = false;
    for (const SweepMeasurement& m : r.measurements) gpuTimes |= !m.median.empty() && !std::isnan(m.median[0]);
    const auto& cols = timingColumns();
    size_t cpuCol = 0;
    for (size_t i = 0; i < cols.size(); ++i) if (cols[i] == "cpu_frame_ms") cpuCol = i;

    o << "## Autotune: " << b.scene << ", camera " << b.camera << ", " << b.lights << " lights, " << b.width << "x" << b.height
      << ", bounds " << b.bounds << ", overflow " << b.overflow << "\n\n";
    o << "GPU: " << r.identity.gpu << " (" << r.identity.driver << "), build " << r.identity.build << ". "
      << spec.warmupFrames << " warm-up + " << spec.frames << " measured frames per configuration; ranked by the median "
      << (gpuTimes ? "GPU" : "CPU") << " frame time among configurations with zero dropped light references.\n\n";
    o << "| renderer | tile size | tile depth | GPU frame ms (median) | GPU frame ms (p95) | CPU frame ms (median) | FPS "
         "| max tile lights | saturated tiles | dropped refs | kept |\n";
    o << "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|:---:|\n";
    int best = pickFastest(r.measurements);
    std::string tmp;
    for (size_t i = 0; i < r.points.size(); ++i) {
        const SweepPoint& p = r.points[i];
        const SweepMeasurement& m = r.measurements[i];
        bool kept = m.last.droppedRefs == 0;
        const char* em = int(i) == best ? "**" : "";
        o << "| " << em << p.settings.renderer << em << " | " << p.settings.tileSize << " | " << p.settings.tileDepth << " | "
          << fmt(m.median.empty() ? NAN : m.median[0], 3) << " | " << fmt(m.p95.empty() ? NAN : m.p95[0], 3) << " | "
          << fmt(cpuCol < m.median.size() ? m.median[cpuCol] : NAN, 3) << " | " << fmt(m.fps, 1) << " | "
          << fmt(m.last.maxTileLights, 0) << " | " << fmt(m.last.saturatedTiles, 0) << " | " << fmt(m.last.droppedRefs, 0)
          << " | " << (kept ? "yes" : "no") << " |\n";
    }
    o << "\n";
    bool unknown = false;
    for (const SweepMeasurement& m : r.measurements) unknown |= std::isnan(m.last.droppedRefs);
    if (unknown) o << "(– in dropped refs: the renderer reports no tile statistics, so it cannot be shown to drop nothing and is not kept)\n\n";
    if (spec.base.overflow == "unbounded") o << "(overflow unbounded: the tile depth has no effect, only tile sizes were searched)\n\n";
    if (r.interrupted) o << "Interrupted after " << r.points.size() << " configurations; the result covers those only.\n\n";
    if (best < 0) {
        o << "**No configuration is free of dropped lights.** Raise the tile depth past " << TILE_DEPTHS[std::size(TILE_DEPTHS) - 1]
          << ", use `--overflow unbounded`, or fewer/smaller lights.\n";
        return o.str();
    }
    const SweepPoint& p = r.points[size_t(best)];
    const SweepMeasurement& m = r.measurements[size_t(best)];
    o << "**Fastest without dropped lights: " << p.settings.renderer << ", tile size " << p.settings.tileSize << ", tile depth "
      << p.settings.tileDepth << ": " << fmt(rankingMs(m), 3) << " ms median " << (gpuTimes ? "GPU" : "CPU") << " frame time";
    if (!std::isnan(m.fps)) o << " (" << fmt(m.fps, 1) << " FPS)";
    o << ".**\n\n";
    o << "    tilelab --scene " << valueOf(p, "scene", tmp) << " --camera " << p.settings.camera << " --lights " << p.settings.lights
      << " --renderer " << p.settings.renderer << " --tile-size " << p.settings.tileSize << " --tile-depth "
      << p.settings.tileDepth << " --bounds " << p.settings.bounds << " --overflow " << p.settings.overflow << " --width "
      << p.settings.width << " --height " << p.settings.height;
    if (p.settings.lightRadius > 0) o << " --light-radius " << valueOf(p, "light_radius", tmp);
    o << "\n";
    return o.str();
}

int runAutotune(const CliResult& cli) {
    SweepSpec spec;
    if (std::string e = makeAutotuneSpec(cli.settings, cli.run.autotuneRenderers, spec); !e.empty()) {
        std::fprintf(stderr, "tilelab: %s\n", e.c_str());
        return 2;
    }
    std::vector<SweepPoint> points;
    if (std::string e = expandGrid(spec, points); !e.empty()) {
        std::fprintf(stderr, "tilelab: --autotune: %s\n", e.c_str());
        return 2;
    }
    GridResult result;
    int code = runGrid(spec, points, cli.run.out, "(autotune)", cli.run.debugGl, cli.run.eglPlatform, result);
    if (code != 0 && code != 130) return code;
    std::fputs(autotuneReport(spec, result).c_str(), stdout);
    std::fflush(stdout);
    return code;
}

}  // namespace tl
