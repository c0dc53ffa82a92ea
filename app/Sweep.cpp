// Sweep: parsing and validating sweep files, expanding the grid, measuring one
// configuration on a Lab, and the runner behind `--sweep FILE --out results.csv`
// (incremental CSV, results.json, progress bar on a terminal, SIGINT = stop after the
// current configuration). See Sweep.h for the file format.
#include "Sweep.h"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <map>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <unistd.h>

#include "Cli.h"
#include "JsonFile.h"
#include "GlContext.h"
#include "Lab.h"

#include "tilelab_build_id.h"   // generated at build time (cmake/BuildId.cmake)
#ifndef TILELAB_BUILD_ID
#define TILELAB_BUILD_ID "unknown"
#endif

namespace tl {

namespace {

using OJson = nlohmann::ordered_json;
using Clock = std::chrono::steady_clock;

const char* const TOP_KEYS[] = {"description", "base", "axes", "warmup_frames", "frames", "error"};

// Values are scalars; the settings API takes the unordered json type.
// (Structured values are never valid settings: they become an empty object, so the settings API
// refuses them by type without v.dump() recursing into a deeply nested one.)
nlohmann::json plain(const OJson& v) { return v.is_structured() ? nlohmann::json::object() : nlohmann::json::parse(v.dump()); }

bool isBuiltinScene(const std::string& s) { return s == "atrium" || s == "landscape" || s == "grass"; }

// "" or why the scene cannot be loaded (a built-in name, or a file that exists).
std::string checkScene(const std::string& scene) {
    if (isBuiltinScene(scene)) return "";
    std::error_code ec;
    auto st = std::filesystem::status(scene, ec);
    if (ec || !std::filesystem::exists(st))
        return "scene file '" + scene + "' does not exist (paths are relative to the working directory; built-in scenes: atrium, landscape, grass)";
    if (!std::filesystem::is_regular_file(st)) return "scene '" + scene + "' is not a file";
    return "";
}

// Reads an integer count >= minValue.
std::string readCount(const OJson& j, const char* key, int minValue, int& out) {
    if (!j.contains(key)) return "";
    const OJson& v = j[key];
    if (!v.is_number() || v.get<double>() != std::floor(v.get<double>()))
        return std::string(key) + ": expected an integer, got " + jsonBrief(v);
    double d = v.get<double>();
    if (d < minValue || d > 100000000)
        return std::string(key) + ": " + jsonBrief(v) + " is out of range [" + std::to_string(minValue) + ", 100000000]";
    out = int(d);
    return "";
}

std::string num(double v) {
    if (std::isnan(v)) return "";
    char buf[64];
    if (v == std::floor(v) && std::fabs(v) < 1e15) std::snprintf(buf, sizeof buf, "%.0f", v);
    else std::snprintf(buf, sizeof buf, "%.6g", v);
    return buf;
}

OJson jnum(double v) { return std::isnan(v) ? OJson(nullptr) : OJson(v); }

std::string csvEscape(const std::string& s) {
    if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
    std::string o = "\"";
    for (char c : s) { if (c == '"') o += '"'; o += c; }
    return o + "\"";
}

struct TimingCol { const char* name; double FrameStats::*member; };
const TimingCol TIMING_COLS[] = {
    {"gpu_frame_ms", &FrameStats::gpuFrameMs},   {"depth_prepass_ms", &FrameStats::depthPrepassMs},
    {"shading_ms", &FrameStats::shadingMs},      {"gpu_tiling_ms", &FrameStats::gpuTilingMs},
    {"gpu_tiling_fine_ms", &FrameStats::gpuTilingFineMs},
    {"cpu_tiling_ms", &FrameStats::cpuTilingMs}, {"upload_ms", &FrameStats::uploadMs},
    {"upload_wait_ms", &FrameStats::uploadWaitMs},
    {"cpu_frame_ms", &FrameStats::cpuFrameMs},
};
// Stats of the last measured frame.
const TimingCol LAST_COLS[] = {
    {"visible_lights", &FrameStats::visibleLights},   {"max_tile_lights", &FrameStats::maxTileLights},
    {"mean_tile_lights", &FrameStats::meanTileLights}, {"saturated_tiles", &FrameStats::saturatedTiles},
    {"dropped_refs", &FrameStats::droppedRefs},        {"upload_bytes", &FrameStats::uploadBytes},
    {"tile_memory_bytes", &FrameStats::tileMemoryBytes}, {"cpu_tiling_threads", &FrameStats::cpuTilingThreads},
};

bool isAxis(const SweepSpec& spec, const std::string& key) {
    for (const SweepAxis& a : spec.axes) if (a.key == key) return true;
    return false;
}

// The settings that change the forward image (the Tiling, Overlay and Run groups of the
// field table reset, renderer = forward), so consecutive points that differ only in
// tiling share one forward render.
std::string forwardKey(const Settings& s) {
    if (s.animate) return "";   // the frame time moves: never reuse
    Settings c = s;
    const Settings d;
    c.renderer = "forward";
    c.vsync = d.vsync;
    for (const SettingsField& f : settingsFields()) {
        std::string g = f.group;
        if (g == "Tiling" || g == "Overlay" || g == "Run") std::visit([&](auto m) { c.*m = d.*m; }, f.member);
    }
    return toJson(c).dump();
}

// ---- SIGINT: stop after the current configuration; a second Ctrl-C quits at once.
volatile std::sig_atomic_t gInterrupted = 0;
bool gTty = false;

extern "C" void onSigint(int) {
    gInterrupted = 1;
    if (gTty) {
        const char msg[] = "\ntilelab: stopping after the current configuration (Ctrl-C again quits now)\n";
        ssize_t n = write(STDERR_FILENO, msg, sizeof msg - 1);
        (void)n;
    }
}

class SigintGuard {
public:
    SigintGuard() {
        gInterrupted = 0;
        struct sigaction sa {};
        sa.sa_handler = onSigint;
        sigemptyset(&sa.sa_mask);
        sa.sa_flags = SA_RESETHAND;   // one shot: the next SIGINT gets the default action
        sigaction(SIGINT, &sa, &mOld);
    }
    ~SigintGuard() { sigaction(SIGINT, &mOld, nullptr); }

private:
    struct sigaction mOld {};
};

std::string duration(double s) {
    char buf[32];
    if (!std::isfinite(s) || s < 0) return "--:--";
    long t = long(s + 0.5);
    if (t >= 3600) std::snprintf(buf, sizeof buf, "%ldh%02ldm", t / 3600, (t / 60) % 60);
    else std::snprintf(buf, sizeof buf, "%ldm%02lds", t / 60, t % 60);
    return buf;
}

// A one-line progress bar with ETA on stderr, only when stderr is a terminal.
class Progress {
public:
    Progress(size_t total, bool tty) : mTotal(total), mTty(tty), mStart(Clock::now()) {}
    void show(size_t done, const std::string& label) {
        if (!mTty) return;
        double elapsed = std::chrono::duration<double>(Clock::now() - mStart).count();
        double eta = done > 0 ? elapsed / double(done) * double(mTotal - done) : NAN;
        const int width = 28;
        int fill = mTotal ? int(double(width) * double(done) / double(mTotal)) : width;
        std::string bar(size_t(fill), '#');
        bar.resize(width, '.');
        std::string l = label.size() > 60 ? label.substr(0, 57) + "..." : label;
        std::fprintf(stderr, "\r\033[K[%s] %zu/%zu  %s elapsed, ETA %s  %s", bar.c_str(), done, mTotal,
                     duration(elapsed).c_str(), duration(eta).c_str(), l.c_str());
        std::fflush(stderr);
        mShown = true;
    }
    void clear() {
        if (mTty && mShown) std::fprintf(stderr, "\r\033[K");
        mShown = false;
    }

private:
    size_t mTotal;
    bool mTty;
    bool mShown = false;
    Clock::time_point mStart;
};

std::string writeResultsJson(const std::string& path, const SweepSpec& spec, const std::string& sweepFile,
                             const SweepIdentity& id, const gl::ContextInfo* info, const std::vector<std::string>& cols,
                             const OJson& rows, size_t total, bool interrupted) {
    OJson j;
    j["format"] = "tilelab-sweep/1";
    j["sweep_file"] = sweepFile;
    j["sweep"] = spec.source;
    OJson gpu;
    gpu["renderer"] = id.gpu;
    gpu["version"] = id.driver;
    if (info) {
        gpu["vendor"] = info->vendor;
        gpu["platform"] = info->platform;
    }
    j["gpu"] = gpu;
    j["build"] = id.build;
    j["configurations"] = total;
    j["done"] = rows.size();
    j["interrupted"] = interrupted;
    j["columns"] = cols;
    j["rows"] = rows;
    if (std::string e = makeParentDirs(path); !e.empty()) return e;
    errno = 0;
    std::ofstream out(path, std::ios::trunc);
    if (!out) return "cannot write '" + path + "': " + std::strerror(errno ? errno : EIO);
    out << j.dump(1) << "\n";
    out.flush();
    if (!out) return "cannot write '" + path + "': " + std::strerror(errno ? errno : EIO);
    return "";
}

}  // namespace

// ---------------------------------------------------------------- parsing

std::string parseSweep(const std::string& text, const std::string& name, const Settings& start, SweepSpec& out,
                       bool checkScenes) {
    auto fail = [&](const std::string& m) { return "sweep file '" + name + "': " + m; };
    OJson j;
    if (std::string e = parseJsonText(text, j); !e.empty()) return fail(e);
    if (!j.is_object()) return fail("expected a JSON object {\"base\": {...}, \"axes\": {\"key\": [values]}, ...}");
    for (auto it = j.begin(); it != j.end(); ++it) {
        bool known = false;
        for (const char* k : TOP_KEYS) known |= it.key() == k;
        if (!known) {
            std::string allowed;
            for (const char* k : TOP_KEYS) allowed += (allowed.empty() ? "" : ", ") + std::string(k);
            return fail("unknown key '" + it.key() + "' (allowed: " + allowed + ")");
        }
    }
    SweepSpec s;
    s.base = start;
    if (j.contains("description")) {
        if (!j["description"].is_string()) return fail("description: expected a string, got " + jsonBrief(j["description"]));
        s.description = j["description"].get<std::string>();
    }
    if (j.contains("base")) {
        const OJson& b = j["base"];
        if (!b.is_object()) return fail("base: expected an object of settings key: value, got " + jsonBrief(b));
        for (auto it = b.begin(); it != b.end(); ++it) {
            if (!findField(it.key())) return fail("base: unknown settings key '" + it.key() + "'");
            if (it.value().is_structured())
                return fail("base." + it.key() + ": expected a single value, got " + jsonBrief(it.value()));
            if (std::string e = setFromJson(s.base, it.key(), plain(it.value())); !e.empty()) return fail("base: " + e);
        }
        if (std::string e = validateFields(s.base); !e.empty()) return fail("base: " + e);
    }
    if (std::string e = readCount(j, "warmup_frames", 0, s.warmupFrames); !e.empty()) return fail(e);
    if (std::string e = readCount(j, "frames", 1, s.frames); !e.empty()) return fail(e);
    if (j.contains("error")) {
        const OJson& v = j["error"];
        if (!v.is_boolean()) return fail("error: expected true or false, got " + jsonBrief(v));
        s.error = v.get<bool>();
    }
    if (!j.contains("axes")) return fail("missing key 'axes' (an object of settings key: [values, ...])");
    const OJson& axes = j["axes"];
    if (!axes.is_object()) return fail("axes: expected an object of settings key: [values, ...], got " + jsonBrief(axes));
    if (axes.empty()) return fail("axes: empty (name at least one settings key with a list of values)");
    for (auto it = axes.begin(); it != axes.end(); ++it) {
        const std::string& key = it.key();
        const std::string where = "axes." + key;
        if (!findField(key)) return fail("axes: unknown settings key '" + key + "'");
        if (key == "frames") return fail("axes.frames: a sweep measures the top-level \"frames\" per point (not an axis)");
        if (!it.value().is_array()) return fail(where + ": expected an array of values, got " + jsonBrief(it.value()));
        if (it.value().empty()) return fail(where + ": empty array (give at least one value)");
        SweepAxis axis{key, {}};
        for (size_t i = 0; i < it.value().size(); ++i) {
            if (it.value()[i].is_structured())
                return fail(where + "[" + std::to_string(i) + "]: expected a single value, got " + jsonBrief(it.value()[i]));
            nlohmann::json v = plain(it.value()[i]);
            Settings c = s.base;
            std::string e = setFromJson(c, key, v);
            if (e.empty()) e = validateFields(c);   // (the budget: per point, expandGrid)
            if (!e.empty()) return fail(where + "[" + std::to_string(i) + "]: " + e);
            if (key == "scene" && checkScenes)
                if (std::string se = checkScene(c.scene); !se.empty()) return fail(where + "[" + std::to_string(i) + "]: " + se);
            axis.values.push_back(std::move(v));
        }
        s.axes.push_back(std::move(axis));
    }
    if (!isAxis(s, "scene") && checkScenes)
        if (std::string se = checkScene(s.base.scene); !se.empty()) return fail("base: " + se);
    if (uint64_t n = gridSize(s); n > kMaxGridPoints)
        return fail("the grid has " + std::to_string(n) + " configurations (at most " + std::to_string(kMaxGridPoints) + ")");
    s.source = std::move(j);   // (only now: a copy of a deeply nested value, refused above, would recurse)
    out = std::move(s);
    return "";
}

std::string overrideAxis(SweepSpec& spec, const std::string& arg) {
    const size_t eq = arg.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 >= arg.size()) return "--sweep-axis '" + arg + "': expected KEY=V1,V2,...";
    const std::string key = arg.substr(0, eq);
    SweepAxis* axis = nullptr;
    for (SweepAxis& a : spec.axes) if (a.key == key) axis = &a;
    if (!findField(key)) return "--sweep-axis: unknown settings key '" + key + "'";
    if (key == "frames") return "--sweep-axis frames: a sweep's measured frames are --sweep-frames WARMUP,FRAMES";
    if (!axis) {   // not an axis of the file: becomes one (the last, so it varies fastest)
        spec.axes.push_back(SweepAxis{key, {}});
        axis = &spec.axes.back();
    }
    std::vector<nlohmann::json> values;
    std::stringstream ss(arg.substr(eq + 1));
    for (std::string v; std::getline(ss, v, ',');) {
        Settings c = spec.base;
        std::string e = setFromString(c, key, v);
        if (e.empty()) e = validateFields(c);
        if (!e.empty()) return "--sweep-axis " + key + ": " + e;
        if (key == "scene")
            if (std::string se = checkScene(c.scene); !se.empty()) return "--sweep-axis " + key + ": " + se;
        values.push_back(toJson(c)[key]);
    }
    if (values.empty()) return "--sweep-axis " + key + ": no values";
    axis->values = std::move(values);
    return "";
}

std::string overrideFrames(SweepSpec& spec, const std::string& arg) {
    int w = -1, f = -1;
    char extra;
    if (std::sscanf(arg.c_str(), "%d,%d%c", &w, &f, &extra) != 2 || w < 0 || f < 1 || w > 100000 || f > 100000)
        return "--sweep-frames '" + arg + "': expected WARMUP,FRAMES (WARMUP >= 0, FRAMES >= 1)";
    spec.warmupFrames = w;
    spec.frames = f;
    return "";
}

std::string checkSweepScenes(const SweepSpec& spec) {
    for (const SweepAxis& a : spec.axes)
        if (a.key == "scene") {
            for (size_t i = 0; i < a.values.size(); ++i)
                if (a.values[i].is_string())
                    if (std::string e = checkScene(a.values[i].get<std::string>()); !e.empty())
                        return "axes.scene[" + std::to_string(i) + "]: " + e;
            return "";
        }
    if (std::string e = checkScene(spec.base.scene); !e.empty()) return "base: " + e;
    return "";
}

std::string loadSweepFile(const std::string& path, const Settings& start, SweepSpec& out, bool checkScenes) {
    std::string text;
    if (std::string e = readTextFile(path, "sweep file", text); !e.empty()) return e;
    return parseSweep(text, path, start, out, checkScenes);
}

uint64_t gridSize(const SweepSpec& spec) {
    uint64_t n = 1;
    for (const SweepAxis& a : spec.axes) {
        uint64_t k = a.values.size();
        if (k == 0) return 0;
        if (n > UINT64_MAX / k) return UINT64_MAX;
        n *= k;
    }
    return n;
}

std::string pointLabel(const SweepSpec& spec, const SweepPoint& p) {
    std::string l;
    for (size_t a = 0; a < spec.axes.size() && a < p.axisValues.size(); ++a)
        l += (l.empty() ? "" : " ") + spec.axes[a].key + "=" + p.axisValues[a];
    return l;
}

std::string expandGrid(const SweepSpec& spec, std::vector<SweepPoint>& out) {
    out.clear();
    uint64_t n = gridSize(spec);
    if (n > kMaxGridPoints)
        return "the grid has " + std::to_string(n) + " configurations (at most " + std::to_string(kMaxGridPoints) + ")";
    out.reserve(size_t(n));
    const size_t axes = spec.axes.size();
    std::vector<size_t> idx(axes, 0);
    for (uint64_t k = 0; k < n; ++k) {
        uint64_t r = k;
        for (size_t a = axes; a-- > 0;) {
            idx[a] = size_t(r % spec.axes[a].values.size());
            r /= spec.axes[a].values.size();
        }
        SweepPoint p;
        p.settings = spec.base;
        std::string err;
        for (size_t a = 0; a < axes && err.empty(); ++a)
            err = setFromJson(p.settings, spec.axes[a].key, spec.axes[a].values[idx[a]]);
        p.settings.frames = spec.frames;
        if (err.empty()) err = validate(p.settings);
        for (size_t a = 0; a < axes; ++a) p.axisValues.push_back(fieldValueString(p.settings, *findField(spec.axes[a].key)));
        if (!err.empty()) {
            out.clear();
            return "configuration " + std::to_string(k + 1) + " of " + std::to_string(n) + " (" + pointLabel(spec, p) + "): " + err;
        }
        out.push_back(std::move(p));
    }
    return "";
}

// ---------------------------------------------------------------- statistics

double medianOf(std::vector<double> v) {
    std::erase_if(v, [](double x) { return std::isnan(x); });
    if (v.empty()) return FrameStats::NA;
    std::sort(v.begin(), v.end());
    size_t m = v.size() / 2;
    return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

double p95Of(std::vector<double> v) {
    std::erase_if(v, [](double x) { return std::isnan(x); });
    if (v.empty()) return FrameStats::NA;
    std::sort(v.begin(), v.end());
    size_t rank = size_t(std::ceil(0.95 * double(v.size())));
    return v[std::clamp<size_t>(rank, 1, v.size()) - 1];
}

ImageDiff compareImages(const std::vector<uint8_t>& a, const std::vector<uint8_t>& b) {
    ImageDiff d;
    if (a.size() != b.size() || a.size() % 4) {
        d.meanAbs = d.maxAbs = 1.0;
        d.pixels = std::max(a.size(), b.size()) / 4;
        return d;
    }
    uint64_t sum = 0;
    int maxDiff = 0;
    for (size_t i = 0; i < a.size(); i += 4) {
        bool differs = false;
        for (int c = 0; c < 3; ++c) {
            int diff = std::abs(int(a[i + c]) - int(b[i + c]));
            sum += uint64_t(diff);
            maxDiff = std::max(maxDiff, diff);
            differs |= diff > 1;
        }
        d.pixels += differs ? 1 : 0;
    }
    size_t channels = a.size() / 4 * 3;
    d.meanAbs = channels ? double(sum) / double(channels) / 255.0 : 0.0;
    d.maxAbs = double(maxDiff) / 255.0;
    return d;
}

const std::vector<std::string>& timingColumns() {
    static const std::vector<std::string> cols = [] {
        std::vector<std::string> c;
        for (const TimingCol& t : TIMING_COLS) c.push_back(t.name);
        return c;
    }();
    return cols;
}

SweepMeasurement summarizeFrames(const std::vector<FrameRecord>& history, size_t begin, size_t end) {
    SweepMeasurement m;
    end = std::min(end, history.size());
    for (const TimingCol& t : TIMING_COLS) {
        std::vector<double> v;
        for (size_t i = begin; i < end; ++i) v.push_back(history[i].stats.*t.member);
        m.median.push_back(medianOf(v));
        m.p95.push_back(p95Of(v));
    }
    if (m.median[0] > 0) m.fps = 1000.0 / m.median[0];
    if (end > begin) m.last = history[end - 1].stats;
    return m;
}

std::string missingTimerWarning(const SweepMeasurement& m) {
    if (!m.median.empty() && !std::isnan(m.median[0])) return "";
    return "no GPU frame time in any measured frame (the timer queries returned no timestamps): its timing cells are empty";
}

std::string buildId() { return TILELAB_BUILD_ID; }

// ---------------------------------------------------------------- rows

std::string measurementKey(const Settings& s) {
    if (s.animate) return "";
    Settings c = s;
    const Settings d;
    c.vsync = d.vsync;
    c.frames = d.frames;
    // Renderers without tiles, or with a tiling of their own (tiled-deferred), ignore the Tiling group
    // (depth_bounds: those that read it, rendererTiling's depthBounds).
    const RendererTiling t = rendererTiling(s.renderer);
    for (const SettingsField& f : settingsFields()) {
        const std::string key = f.key, g = f.group;
        bool ignored = key == "depth_bounds" ? !t.depthBounds
                                             : (!t.tiles && g == "Tiling") || (!t.clusters && g == "Clustered") ||
                                                   (!t.cpuTiler && !s.compareTilers && (key == "cpu_tiler" || key == "cpu_layout" || key == "cpu_threads" || key == "row_spans"));
        if (ignored && key != "tile_memory_budget_mb") std::visit([&](auto m) { c.*m = d.*m; }, f.member);
    }
    return toJson(c).dump();
}


std::vector<std::string> sweepColumns(const SweepSpec& spec) {
    std::vector<std::string> c;
    for (const SweepAxis& a : spec.axes) c.push_back(a.key);
    for (const SettingsField& f : settingsFields())
        if (!isAxis(spec, f.key)) c.push_back(f.key);
    c.push_back("warmup_frames");
    c.push_back("same_as_row");
    for (const TimingCol& t : TIMING_COLS) {
        c.push_back(std::string(t.name) + "_median");
        c.push_back(std::string(t.name) + "_p95");
    }
    c.push_back("fps");
    for (const TimingCol& t : LAST_COLS) c.push_back(t.name);
    for (const char* k : {"error_mean", "error_max", "error_pixels", "gpu", "driver", "build"}) c.push_back(k);
    return c;
}

SweepRow makeSweepRow(const SweepSpec& spec, const SweepPoint& p, const SweepMeasurement& m, const SweepIdentity& id) {
    SweepRow r;
    r.json = OJson::object();
    const nlohmann::json settings = toJson(p.settings);
    auto setting = [&](const std::string& key) {
        r.csv.push_back(fieldValueString(p.settings, *findField(key)));
        r.json[key] = OJson::parse(settings[key].dump());
    };
    auto number = [&](const std::string& key, double v) {
        r.csv.push_back(num(v));
        r.json[key] = jnum(v);
    };
    auto text = [&](const std::string& key, const std::string& v) {
        r.csv.push_back(v);
        r.json[key] = v;
    };
    for (const SweepAxis& a : spec.axes) setting(a.key);
    for (const SettingsField& f : settingsFields())
        if (!isAxis(spec, f.key)) setting(f.key);
    number("warmup_frames", spec.warmupFrames);
    number("same_as_row", m.sameAsRow >= 0 ? double(m.sameAsRow) : FrameStats::NA);
    for (size_t i = 0; i < std::size(TIMING_COLS); ++i) {
        number(std::string(TIMING_COLS[i].name) + "_median", i < m.median.size() ? m.median[i] : FrameStats::NA);
        number(std::string(TIMING_COLS[i].name) + "_p95", i < m.p95.size() ? m.p95[i] : FrameStats::NA);
    }
    number("fps", m.fps);
    for (const TimingCol& t : LAST_COLS) number(t.name, m.last.*t.member);
    number("error_mean", m.hasError ? m.error.meanAbs : FrameStats::NA);
    number("error_max", m.hasError ? m.error.maxAbs : FrameStats::NA);
    number("error_pixels", m.hasError ? double(m.error.pixels) : FrameStats::NA);
    text("gpu", id.gpu);
    text("driver", id.driver);
    text("build", id.build);
    return r;
}

std::string csvLine(const std::vector<std::string>& cells) {
    std::string line;
    for (size_t i = 0; i < cells.size(); ++i) line += (i ? "," : "") + csvEscape(cells[i]);
    return line;
}

std::string jsonPathFor(const std::string& csvPath) {
    std::filesystem::path p(csvPath);
    if (p.extension() == ".csv" || p.extension() == ".CSV") return p.replace_extension(".json").string();
    return csvPath + ".json";
}

// ---------------------------------------------------------------- running

std::string measureConfig(Lab& lab, const Settings& s, int warmupFrames, int frames, bool error, ForwardCache& cache,
                          SweepMeasurement& out, bool& shaderError) {
    shaderError = false;
    if (std::string e = lab.apply(s); !e.empty()) return e;
    if (std::string e = lab.shaderErrors(); !e.empty()) {
        shaderError = true;
        return "shader build failed:\n" + e;
    }
    const double dt = 1.0 / 60.0;   // fixed step: the same frames every run
    for (int i = 0; i < warmupFrames; ++i) lab.frame(dt);
    size_t begin = lab.history().size();
    for (int i = 0; i < frames; ++i) lab.frame(dt);
    size_t end = lab.history().size();
    lab.finishTimings();
    out = summarizeFrames(lab.history(), begin, end);
    // Saturation stats: renderers that read their counters back late (tiled-gpu) report
    // them during the next frame, so render one more with dt 0 (same lights, same image)
    // after the GPU finished and take the last-frame stats from it.
    lab.frame(0.0);
    lab.finishTimings();
    const FrameStats& after = lab.history().back().stats;
    for (const TimingCol& t : LAST_COLS) out.last.*t.member = after.*t.member;
    if (!error) return "";
    out.hasError = true;
    if (s.renderer == "forward") {
        out.error = ImageDiff{};   // the reference itself
        return "";
    }
    std::vector<uint8_t> image = lab.targets().readLdr();
    std::string key = forwardKey(s);
    if (key.empty() || key != cache.key) {
        Settings f = s;
        f.renderer = "forward";
        if (std::string e = lab.apply(f); !e.empty()) return "forward reference: " + e;
        if (std::string e = lab.shaderErrors(); !e.empty()) {
            shaderError = true;
            return "forward reference: shader build failed:\n" + e;
        }
        lab.frame(0.0);   // dt 0: the lights stay where the measured frame had them
        lab.finishTimings();
        cache.image = lab.targets().readLdr();
        cache.key = key;
    }
    out.error = compareImages(image, cache.image);
    return "";
}

int runGrid(const SweepSpec& spec, const std::vector<SweepPoint>& points, const std::string& csvPath,
            const std::string& sweepFile, bool debugGl, const std::string& eglPlatform, GridResult& result) {
    const std::vector<std::string> cols = sweepColumns(spec);
    const std::string jsonPath = csvPath.empty() ? "" : jsonPathFor(csvPath);
    SweepIdentity id;
    id.build = buildId();
    OJson rows = OJson::array();
    std::ofstream csv;
    if (!csvPath.empty()) {
        if (std::string e = makeParentDirs(csvPath); !e.empty()) {
            std::fprintf(stderr, "tilelab: %s\n", e.c_str());
            return 2;
        }
        errno = 0;
        csv.open(csvPath, std::ios::trunc);
        if (!csv) {
            std::fprintf(stderr, "tilelab: cannot write '%s': %s\n", csvPath.c_str(), std::strerror(errno ? errno : EIO));
            return 2;
        }
        csv << csvLine(cols) << "\n";
        csv.flush();
        if (std::string e = writeResultsJson(jsonPath, spec, sweepFile, id, nullptr, cols, rows, points.size(), false); !e.empty()) {
            std::fprintf(stderr, "tilelab: %s\n", e.c_str());
            return 2;
        }
    }

    auto ctx = gl::HeadlessContext::create(debugGl, eglPlatform);
    if (!ctx) {
        std::fprintf(stderr, "tilelab: %s\n", ctx.error().c_str());
        return 3;
    }
    // What the GL implementation cannot allocate (an MSAA count, a size) is refused for the whole
    // grid before its first point renders, as the settings themselves were.
    for (size_t i = 0; i < points.size(); ++i)
        if (std::string e = checkGpuLimits(points[i].settings); !e.empty()) {
            std::fprintf(stderr, "tilelab: configuration %zu of %zu (%s): %s\n", i + 1, points.size(),
                         pointLabel(spec, points[i]).c_str(), e.c_str());
            return 2;
        }
    const gl::ContextInfo& info = ctx.value()->info();
    id.gpu = info.renderer;
    id.driver = info.version;
    result.identity = id;
    gTty = isatty(STDERR_FILENO) == 1;
    if (gTty) std::fprintf(stderr, "tilelab: %s, %s (%s)\n", info.platform.c_str(), info.renderer.c_str(), info.version.c_str());

    int code = 0;
    {
        SigintGuard guard;
        Progress progress(points.size(), gTty);
        try {
            Lab lab;
            ForwardCache cache;
            std::map<std::string, size_t> measured;   // measurementKey -> row
            for (size_t i = 0; i < points.size(); ++i) {
                const SweepPoint& p = points[i];
                progress.show(i, pointLabel(spec, p));
                SweepMeasurement m;
                bool shaderError = false;
                std::string e;
                const std::string key = measurementKey(p.settings);
                if (auto it = measured.find(key); !key.empty() && it != measured.end()) {
                    m = result.measurements[it->second];
                    m.sameAsRow = long(it->second);
                } else {
                    e = measureConfig(lab, p.settings, spec.warmupFrames, spec.frames, spec.error, cache, m, shaderError);
                    if (e.empty() && !key.empty()) measured.emplace(key, result.measurements.size());
                    if (const std::string w = e.empty() ? missingTimerWarning(m) : ""; !w.empty()) {
                        progress.clear();
                        std::fprintf(stderr, "tilelab: warning: configuration %zu of %zu (%s): %s\n", i + 1, points.size(),
                                     pointLabel(spec, p).c_str(), w.c_str());
                    }
                }
                if (!e.empty()) {
                    progress.clear();
                    std::fprintf(stderr, "tilelab: configuration %zu of %zu (%s): %s\n", i + 1, points.size(),
                                 pointLabel(spec, p).c_str(), e.c_str());
                    code = shaderError ? 4 : 2;
                    break;
                }
                SweepRow row = makeSweepRow(spec, p, m, id);
                if (csv.is_open()) {
                    csv << csvLine(row.csv) << "\n";
                    csv.flush();
                    if (!csv) {
                        progress.clear();
                        std::fprintf(stderr, "tilelab: cannot write '%s': %s\n", csvPath.c_str(), std::strerror(errno ? errno : EIO));
                        code = 2;
                        break;
                    }
                }
                rows.push_back(std::move(row.json));
                result.points.push_back(p);
                result.measurements.push_back(std::move(m));
                if (gInterrupted) {
                    result.interrupted = i + 1 < points.size();
                    break;
                }
            }
            progress.show(result.points.size(), "");
            progress.clear();
        } catch (const std::exception& e) {
            progress.clear();
            std::fprintf(stderr, "tilelab: %s\n", e.what());
            code = 1;
        }
    }
    if (csv.is_open()) {
        if (std::string e = writeResultsJson(jsonPath, spec, sweepFile, id, &info, cols, rows, points.size(), result.interrupted);
            !e.empty()) {
            std::fprintf(stderr, "tilelab: %s\n", e.c_str());
            if (code == 0) code = 2;
        }
    }
    if (result.interrupted) {
        std::fprintf(stderr, "tilelab: interrupted: %zu of %zu configurations done%s%s\n", result.points.size(), points.size(),
                     csvPath.empty() ? "" : ", rows written to ", csvPath.c_str());
        if (code == 0) code = 130;
    }
    if (code == 0 && gl::debugErrorCount() > 0) {
        std::fprintf(stderr, "tilelab: %d OpenGL errors reported by KHR_debug\n", gl::debugErrorCount());
        code = 5;
    }
    return code;
}

int runSweep(const CliResult& cli) {
    SweepSpec spec;
    // Scenes are checked after the --sweep-axis overrides (which may replace a missing one).
    if (std::string e = loadSweepFile(cli.run.sweep, cli.settings, spec, false); !e.empty()) {
        std::fprintf(stderr, "tilelab: %s\n", e.c_str());
        return 2;
    }
    for (const std::string& a : cli.run.sweepAxes)
        if (std::string e = overrideAxis(spec, a); !e.empty()) {
            std::fprintf(stderr, "tilelab: %s\n", e.c_str());
            return 2;
        }
    if (!cli.run.sweepFrames.empty())
        if (std::string e = overrideFrames(spec, cli.run.sweepFrames); !e.empty()) {
            std::fprintf(stderr, "tilelab: %s\n", e.c_str());
            return 2;
        }
    if (std::string e = checkSweepScenes(spec); !e.empty()) {
        std::fprintf(stderr, "tilelab: sweep file '%s': %s\n", cli.run.sweep.c_str(), e.c_str());
        return 2;
    }
    std::vector<SweepPoint> points;
    if (std::string e = expandGrid(spec, points); !e.empty()) {
        std::fprintf(stderr, "tilelab: sweep file '%s': %s\n", cli.run.sweep.c_str(), e.c_str());
        return 2;
    }
    GridResult result;
    return runGrid(spec, points, cli.run.out, cli.run.sweep, cli.run.debugGl, cli.run.eglPlatform, result);
}

}  // namespace tl
