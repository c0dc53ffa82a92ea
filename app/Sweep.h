// Sweep: `--sweep FILE.json --out results.csv` — runs a grid of settings and writes one
// CSV row (and one results.json entry) per grid point with the median and p95 of every
// timing, the saturation stats of the last frame and, optionally, the error against the
// forward image.
//
// Sweep file:
//   {"description": "...",                      (optional, free text)
//    "base": {settings},                         (optional; applied over the command line)
//    "axes": {"key": [values], ...},             (required; settings keys, file order,
//                                                 the last axis varies fastest)
//    "warmup_frames": N, "frames": M,            (defaults 3 and 10; M > 0, N >= 0)
//    "error": false}                             (true: compare with forward every point)
//
// The GL-free half (parsing, validation, grid expansion, statistics, rows) is pure and
// unit tested (tests/app/app_sweep_test.cpp); runSweep()/runGrid() drive a Lab.
#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "Exporters.h"
#include "Settings.h"

namespace tl {

struct CliResult;
class Lab;

struct SweepAxis {
    std::string key;                     // a settings key ("tile_size")
    std::vector<nlohmann::json> values;  // as written in the file, each valid on its own
};

struct SweepSpec {
    Settings base;                       // command line + the file's "base"
    std::vector<SweepAxis> axes;         // file order
    int warmupFrames = 3;
    int frames = 10;
    bool error = false;                  // compare every point with the forward image
    std::string description;
    nlohmann::ordered_json source;       // the file as read (goes into results.json)
};

// --sweep-axis KEY=V1,V2,...: replaces the values of an axis of the file, or adds KEY as a new
// (last) axis (each value checked as on the command line). --sweep-frames WARMUP,FRAMES. Returns "" or an error naming the option.
std::string overrideAxis(SweepSpec& spec, const std::string& arg);
std::string overrideFrames(SweepSpec& spec, const std::string& arg);

// One configuration of the grid.
struct SweepPoint {
    std::vector<std::string> axisValues;  // one per axis, as the settings print them
    Settings settings;                    // base + the point; frames = the measured frames
};

// Parses and validates a sweep (name is used in messages, usually the path). `start` is
// what "base" is applied over. Checks: JSON syntax, top-level keys, base keys/values,
// axes being non-empty arrays of valid values, frame counts, scene files existing.
// Returns "" or a message naming the key and the value.
// checkScenes = false: scene files named by the axes / base are not checked for existence here
// (the caller overrides axes first, then calls checkSweepScenes).
std::string parseSweep(const std::string& text, const std::string& name, const Settings& start, SweepSpec& out,
                       bool checkScenes = true);
std::string loadSweepFile(const std::string& path, const Settings& start, SweepSpec& out, bool checkScenes = true);
// Every scene the grid names (base or the scene axis) exists and is a file: "" or an error naming it.
std::string checkSweepScenes(const SweepSpec& spec);

// Number of grid points (saturates at UINT64_MAX).
uint64_t gridSize(const SweepSpec& spec);
// Expands the cartesian product (last axis fastest) and validates every point.
// Returns "" or a message naming the point.
std::string expandGrid(const SweepSpec& spec, std::vector<SweepPoint>& out);
constexpr uint64_t kMaxGridPoints = 1000000;

// "lights=64 tile_size=16": the axis part of a point, for progress and messages.
std::string pointLabel(const SweepSpec& spec, const SweepPoint& p);

// --- Statistics (NaN samples are ignored; no samples -> NaN) ---
double medianOf(std::vector<double> v);
double p95Of(std::vector<double> v);   // nearest rank: the ceil(0.95 n)-th smallest

struct ImageDiff {
    double meanAbs = 0;   // mean |a - b| over the RGB channels of every pixel, / 255
    double maxAbs = 0;    // the largest |a - b| of any channel, / 255
    uint64_t pixels = 0;  // pixels with any RGB channel differing by more than 1/255
};
// RGBA8 images of the same size (otherwise every pixel counts as different).
ImageDiff compareImages(const std::vector<uint8_t>& a, const std::vector<uint8_t>& b);

// What one configuration measured.
struct SweepMeasurement {
    std::vector<double> median, p95;   // per timingColumns() entry
    double fps = FrameStats::NA;       // 1000 / median gpu_frame_ms
    FrameStats last;                   // the last measured frame (saturation stats)
    bool hasError = false;
    ImageDiff error;
    // >= 0: this row was not measured again: it differs from that earlier row (0-based) only in
    // settings its renderer ignores (measurementKey), and reuses its numbers. -1: measured.
    long sameAsRow = -1;
};
// The settings that change what a renderer does: the point with settings irrelevant to its
// renderer reset to defaults (forward / deferred ignore tiling; only tiled-cpu reads cpu_*;
// only clustered reads cluster_*). Rows with equal keys measure the same thing. "" = never equal
// (animated lights).
std::string measurementKey(const Settings& s);
// The per-pass timings that get a median and a p95, in column order.
const std::vector<std::string>& timingColumns();
SweepMeasurement summarizeFrames(const std::vector<FrameRecord>& history, size_t begin, size_t end);
// Empty, or why a measured row holds no GPU frame time (every measured frame's timer queries
// came back without timestamps): the sweep prints it for that row, whose cells stay empty.
std::string missingTimerWarning(const SweepMeasurement& m);

// Build / machine identity written into every row.
struct SweepIdentity {
    std::string gpu, driver, build;
};
std::string buildId();   // git describe at configure time, else the project version

// CSV columns: the axis keys, every other settings key, warmup_frames, the stats, gpu, driver, build.
std::vector<std::string> sweepColumns(const SweepSpec& spec);
struct SweepRow {
    std::vector<std::string> csv;      // one cell per sweepColumns() entry
    nlohmann::ordered_json json;       // the same row, typed, for results.json
};
SweepRow makeSweepRow(const SweepSpec& spec, const SweepPoint& p, const SweepMeasurement& m, const SweepIdentity& id);
std::string csvLine(const std::vector<std::string>& cells);   // escaped, no newline
// results.csv -> results.json (replaces a .csv extension, else appends .json).
std::string jsonPathFor(const std::string& csvPath);

// --- Running (needs a current GL context) ---

// Renders one configuration into lab: apply, warm-up, measured frames, finishTimings,
// and the forward comparison when wanted. Returns "" or an error; *shaderError is set
// when the failure is a shader build (exit 4).
struct ForwardCache {
    std::string key;                   // forward-relevant settings of the cached image
    std::vector<uint8_t> image;
};
std::string measureConfig(Lab& lab, const Settings& s, int warmupFrames, int frames, bool error,
                          ForwardCache& cache, SweepMeasurement& out, bool& shaderError);

struct GridResult {
    std::vector<SweepPoint> points;        // the ones done, in order
    std::vector<SweepMeasurement> measurements;
    bool interrupted = false;              // SIGINT: stopped after a configuration
    SweepIdentity identity;                // GPU, driver, build
};
// Runs every point (progress bar on a terminal, SIGINT stops after the current point).
// csvPath non-empty: writes the CSV incrementally (flush per row) and results.json at the end.
// Creates the GL context itself. Returns the exit code (0, 2, 3, 4, 5, 130 interrupted).
int runGrid(const SweepSpec& spec, const std::vector<SweepPoint>& points, const std::string& csvPath,
            const std::string& sweepFile, bool debugGl, const std::string& eglPlatform, GridResult& result);

// `--sweep FILE --out results.csv`: validates everything first (exit 2), then runs.
int runSweep(const CliResult& cli);

}  // namespace tl
