#include "Cli.h"
#include "JsonFile.h"

#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

namespace tl {

std::string loadSettingsFile(const std::string& path, Settings& s) {
    nlohmann::json j;
    if (std::string e = readJsonFile(path, "settings file", j); !e.empty()) return e;
    // (a reference, not a copy: copying a deeply nested value would recurse)
    const nlohmann::json& body = j.is_object() && j.contains("settings") && j["settings"].is_object() ? j["settings"] : j;
    if (std::string e = applyJson(s, body); !e.empty()) return "settings file '" + path + "': " + e;
    return "";
}

// Combinations of the sweep / autotune options that make no sense.
static std::string checkRunOptions(const RunOptions& run) {
    if (!run.sweep.empty() && run.autotune) return "--sweep and --autotune cannot be combined";
    if (!run.sweep.empty() && run.out.empty()) return "--sweep needs --out FILE.csv";
    if (!run.out.empty() && run.sweep.empty() && !run.autotune) return "--out needs --sweep or --autotune";
    if (run.autotuneRenderers && !run.autotune) return "--autotune-renderers needs --autotune";
    if ((!run.sweepAxes.empty() || !run.sweepFrames.empty()) && run.sweep.empty()) return "--sweep-axis / --sweep-frames need --sweep";
    return "";
}

CliResult parseCommandLine(int argc, char** argv) {
    CliResult r;
    CLI::App app{"tilelab: a lab for tiled and clustered light culling (OpenGL 4.5)", "tilelab"};
    app.get_formatter()->column_width(34);
    app.add_flag("--headless", r.run.headless, "Render without a window (EGL, no X server)");
    app.add_option("--screenshot", r.run.screenshot, "Write the final image (no UI) as PNG after the last frame");
    app.add_option("--screenshot-ui", r.run.screenshotUi, "Window only: PNG including the ImGui layer");
    app.add_option("--timings", r.run.timings, "Write one CSV row per frame");
    app.add_option("--dump-tiles", r.run.dumpTiles, "Write the tile lists of the last frame as JSON (tiled renderers)");
    app.add_option("--dump-clusters", r.run.dumpClusters, "Write the cluster grid, slice depths and lists of the last frame as JSON (clustered)");
    app.add_option("--settings", r.run.settingsFile, "Read settings from a JSON preset first (flags override it)");
    app.add_option("--egl-platform", r.run.eglPlatform, "Headless: force EGL platform 'device' or 'surfaceless'")
        ->check(CLI::IsMember({"device", "surfaceless"}));
    app.add_flag("--debug-gl", r.run.debugGl, "Request a debug GL context");
    app.add_option("--sweep", r.run.sweep, "Run the grid of a sweep file {base, axes, warmup_frames, frames, error} (headless)");
    app.add_option("--sweep-axis", r.run.sweepAxes, "Sweep: KEY=V1,V2,... replaces the values of that axis of the file, or adds it as an axis (repeatable): e.g. a reduced grid");
    app.add_option("--sweep-frames", r.run.sweepFrames, "Sweep: WARMUP,FRAMES replaces the file's warmup_frames and frames");
    app.add_option("--out", r.run.out, "Sweep/autotune: results CSV, written row by row (+ .json next to it)");
    app.add_flag("--autotune", r.run.autotune, "Search tile size x tile depth for the fastest configuration without dropped lights");
    app.add_flag("--autotune-renderers", r.run.autotuneRenderers, "Autotune: also search over every tiled renderer");

    std::map<std::string, std::string> values;
    std::map<std::string, CLI::Option*> opts;
    Settings defaults;
    for (const SettingsField& f : settingsFields()) {
        std::string help = f.help;
        if (!f.choices.empty()) {
            help += " {";
            for (size_t i = 0; i < f.choices.size(); ++i) help += (i ? "|" : "") + f.choices[i];
            help += "}";
        } else if (f.max > f.min) {
            std::ostringstream ss;
            ss << " [" << f.min << ", " << f.max << "]";
            help += ss.str();
        }
        help += " (default " + fieldValueString(defaults, f) + ")";
        opts[f.key] = app.add_option(cliFlag(f), values[f.key], help);
    }
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        r.exitCode = app.exit(e);
        return r;
    } catch (const CLI::ParseError& e) {
        std::fprintf(stderr, "tilelab: %s\n", e.what());
        r.exitCode = 2;
        return r;
    }
    if (std::string e = checkRunOptions(r.run); !e.empty()) {
        std::fprintf(stderr, "tilelab: %s\n", e.c_str());
        r.exitCode = 2;
        return r;
    }
    if (!r.run.sweep.empty() || r.run.autotune) r.run.headless = true;   // grids always run headless
    if (!r.run.settingsFile.empty()) {
        if (std::string e = loadSettingsFile(r.run.settingsFile, r.settings); !e.empty()) {
            std::fprintf(stderr, "tilelab: %s\n", e.c_str());
            r.exitCode = 2;
            return r;
        }
    }
    for (const SettingsField& f : settingsFields()) {
        if (opts[f.key]->count() == 0) continue;
        if (std::string e = setFromString(r.settings, f.key, values[f.key]); !e.empty()) {
            std::fprintf(stderr, "tilelab: %s\n", e.c_str());
            r.exitCode = 2;
            return r;
        }
    }
    if (std::string e = validate(r.settings); !e.empty()) {
        std::fprintf(stderr, "tilelab: %s\n", e.c_str());
        r.exitCode = 2;
        return r;
    }
    return r;
}

}  // namespace tl
