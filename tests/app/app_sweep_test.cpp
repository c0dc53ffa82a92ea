// Sweep files and autotune grids without GL: parsing, validation messages naming the
// key and the value, grid expansion order (last axis fastest), statistics, image
// comparison and the CSV row layout.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "Autotune.h"
#include "Sweep.h"

using namespace tl;

namespace {

std::string parseErr(const std::string& text, SweepSpec* out = nullptr) {
    SweepSpec s;
    std::string e = parseSweep(text, "t.json", Settings{}, s);
    if (out) *out = s;
    return e;
}

void expectErr(const std::string& text, const std::string& part) {
    std::string e = parseErr(text);
    EXPECT_NE(e.find(part), std::string::npos) << "message: '" << e << "' lacks '" << part << "' for " << text;
    EXPECT_NE(e.find("t.json"), std::string::npos) << e;
}

}  // namespace

TEST(Sweep, ParsesAFullFile) {
    SweepSpec s;
    ASSERT_EQ(parseErr(R"({"description": "d", "base": {"width": 160, "height": 90, "overflow": "unbounded"},
                           "axes": {"renderer": ["forward", "tiled-cpu"], "lights": [16, 64], "tile_size": [8, 16, 32]},
                           "warmup_frames": 1, "frames": 2, "error": true})", &s), "");
    EXPECT_EQ(s.base.width, 160);
    EXPECT_EQ(s.base.overflow, "unbounded");
    ASSERT_EQ(s.axes.size(), 3u);
    EXPECT_EQ(s.axes[0].key, "renderer");   // file order, not alphabetical
    EXPECT_EQ(s.axes[1].key, "lights");
    EXPECT_EQ(s.axes[2].key, "tile_size");
    EXPECT_EQ(s.warmupFrames, 1);
    EXPECT_EQ(s.frames, 2);
    EXPECT_TRUE(s.error);
    EXPECT_EQ(s.description, "d");
    EXPECT_EQ(gridSize(s), 12u);
}

TEST(Sweep, DefaultsAndStartSettings) {
    Settings start;
    start.lights = 7;
    SweepSpec s;
    ASSERT_EQ(parseSweep(R"({"axes": {"tile_size": [8]}})", "x", start, s), "");
    EXPECT_EQ(s.base.lights, 7);   // base applies over the command line
    EXPECT_EQ(s.warmupFrames, 3);
    EXPECT_EQ(s.frames, 10);
    EXPECT_FALSE(s.error);
}

TEST(Sweep, ValidationMessagesNameKeyAndValue) {
    expectErr(R"({"axes": {"lights": [16, -5]}})", "axes.lights[1]: lights: -5 is out of range [0, 1000000]");
    expectErr(R"({"axes": {"tile_size": [1000]}})", "tile_size: 1000 is out of range [4, 128]");
    expectErr(R"({"axes": {"renderer": ["forward", "raytracer"]}})", "axes.renderer[1]: renderer: unknown value 'raytracer'");
    expectErr(R"({"axes": {"bogus": [1]}})", "unknown settings key 'bogus'");
    expectErr(R"({"axes": {"lights": 16}})", "axes.lights: expected an array of values, got 16");
    expectErr(R"({"axes": {"lights": []}})", "axes.lights: empty array");
    expectErr(R"({"axes": {}})", "axes: empty");
    expectErr(R"({"axes": [1, 2]})", "axes: expected an object");
    expectErr(R"({"base": {}})", "missing key 'axes'");
    expectErr(R"({"axes": {"lights": [1]}, "frames": 0})", "frames: 0 is out of range [1,");
    expectErr(R"({"axes": {"lights": [1]}, "frames": -3})", "frames: -3 is out of range");
    expectErr(R"({"axes": {"lights": [1]}, "frames": 2.5})", "frames: expected an integer, got 2.5");
    expectErr(R"({"axes": {"lights": [1]}, "warmup_frames": -1})", "warmup_frames: -1 is out of range [0,");
    expectErr(R"({"axes": {"lights": [1]}, "error": "yes"})", "error: expected true or false");
    expectErr(R"({"axes": {"lights": [1]}, "axis": {}})", "unknown key 'axis' (allowed: description, base, axes,");
    expectErr(R"({"base": {"lights": "many"}, "axes": {"lights": [1]}})", "base: lights: expected an integer, got \"many\"");
    expectErr(R"({"base": {"colour": 1}, "axes": {"lights": [1]}})", "base: unknown settings key 'colour'");
    expectErr(R"({"axes": {"msaa": [1, 3]}})", "axes.msaa[1]: msaa: 3 is not one of 1, 2, 4, 8");
    expectErr(R"({"axes": {"lights": [1]})", "JSON syntax error");
    expectErr(R"([1, 2])", "expected a JSON object");
}

TEST(Sweep, MissingSceneFileIsNamed) {
    expectErr(R"({"axes": {"scene": ["atrium", "/no/such/Sponza.gltf"]}})",
              "axes.scene[1]: scene file '/no/such/Sponza.gltf' does not exist");
    expectErr(R"({"base": {"scene": "/no/such/x.glb"}, "axes": {"lights": [1]}})", "base: scene file '/no/such/x.glb' does not exist");
    // A missing base scene that every point overrides is fine.
    EXPECT_EQ(parseErr(R"({"base": {"scene": "/no/such/x.glb"}, "axes": {"scene": ["landscape", "grass"]}})"), "");
}

TEST(Sweep, TooLargeGridIsRefused) {
    std::string big = "[";
    for (int i = 0; i < 101; ++i) big += (i ? "," : "") + std::to_string(i);
    big += "]";
    std::string e = parseErr(R"({"axes": {"lights": )" + big + R"(, "seed": )" + big + R"(, "tile_depth": [1,2,3,4,5,6,7,8,9,10,11,12,13,14,15,16,17,18,19,20,21,22,23,24,25,26,27,28,29,30,31,32,33,34,35,36,37,38,39,40,41,42,43,44,45,46,47,48,49,50,51,52,53,54,55,56,57,58,59,60,61,62,63,64,65,66,67,68,69,70,71,72,73,74,75,76,77,78,79,80,81,82,83,84,85,86,87,88,89,90,91,92,93,94,95,96,97,98,99,100]}})");
    EXPECT_NE(e.find("configurations (at most 1000000)"), std::string::npos) << e;
}

TEST(Sweep, ExpansionOrderLastAxisFastest) {
    SweepSpec s;
    ASSERT_EQ(parseErr(R"({"base": {"tile_depth": 64}, "axes": {"lights": [16, 64, 128], "tile_size": [8, 32]}, "frames": 4})", &s), "");
    std::vector<SweepPoint> pts;
    ASSERT_EQ(expandGrid(s, pts), "");
    ASSERT_EQ(pts.size(), 6u);
    int lights[] = {16, 16, 64, 64, 128, 128}, sizes[] = {8, 32, 8, 32, 8, 32};
    for (size_t i = 0; i < 6; ++i) {
        EXPECT_EQ(pts[i].settings.lights, lights[i]) << i;
        EXPECT_EQ(pts[i].settings.tileSize, sizes[i]) << i;
        EXPECT_EQ(pts[i].settings.tileDepth, 64);
        EXPECT_EQ(pts[i].settings.frames, 4);   // the measured frames
        ASSERT_EQ(pts[i].axisValues.size(), 2u);
        EXPECT_EQ(pts[i].axisValues[0], std::to_string(lights[i]));
    }
    EXPECT_EQ(pointLabel(s, pts[3]), "lights=64 tile_size=32");
}

TEST(Sweep, Statistics) {
    EXPECT_TRUE(std::isnan(medianOf({})));
    EXPECT_TRUE(std::isnan(p95Of({NAN, NAN})));
    EXPECT_DOUBLE_EQ(medianOf({3, 1, 2}), 2.0);
    EXPECT_DOUBLE_EQ(medianOf({4, 1, 3, 2}), 2.5);
    EXPECT_DOUBLE_EQ(medianOf({NAN, 5, NAN}), 5.0);
    std::vector<double> v;
    for (int i = 1; i <= 100; ++i) v.push_back(i);
    EXPECT_DOUBLE_EQ(p95Of(v), 95.0);
    EXPECT_DOUBLE_EQ(p95Of({1, 2, 3}), 3.0);
    EXPECT_DOUBLE_EQ(p95Of({7}), 7.0);

    std::vector<FrameRecord> h(5);
    for (int i = 0; i < 5; ++i) {
        h[size_t(i)].stats.gpuFrameMs = 1.0 + i;   // measured frames 1..4 -> 3, 4, 5
        h[size_t(i)].stats.droppedRefs = i;
    }
    SweepMeasurement m = summarizeFrames(h, 2, 5);
    ASSERT_EQ(m.median.size(), timingColumns().size());
    EXPECT_EQ(timingColumns()[0], "gpu_frame_ms");
    EXPECT_DOUBLE_EQ(m.median[0], 4.0);
    EXPECT_DOUBLE_EQ(m.p95[0], 5.0);
    EXPECT_DOUBLE_EQ(m.fps, 250.0);
    EXPECT_DOUBLE_EQ(m.last.droppedRefs, 4.0);
    EXPECT_TRUE(std::isnan(m.median[1]));   // depth pre-pass never measured
}

TEST(Sweep, WarnsWhenNoFrameWasTimed) {
    std::vector<FrameRecord> h(4);
    for (int i = 0; i < 4; ++i) h[size_t(i)].stats.gpuFrameMs = i < 2 ? 3.0 : FrameStats::NA;
    EXPECT_EQ(missingTimerWarning(summarizeFrames(h, 0, 4)), "");    // some frames timed
    EXPECT_NE(missingTimerWarning(summarizeFrames(h, 2, 4)), "");    // none of the measured ones
    EXPECT_NE(missingTimerWarning(SweepMeasurement{}), "");
}

TEST(Sweep, ImageComparison) {
    std::vector<uint8_t> a(4 * 4, 100), b = a;
    ImageDiff same = compareImages(a, b);
    EXPECT_EQ(same.pixels, 0u);
    EXPECT_DOUBLE_EQ(same.meanAbs, 0.0);
    b[0] = 101;          // 1/255: below the threshold
    b[4 + 2] = 110;      // pixel 1, blue +10
    b[8 + 3] = 0;        // alpha is ignored
    ImageDiff d = compareImages(a, b);
    EXPECT_EQ(d.pixels, 1u);
    EXPECT_DOUBLE_EQ(d.maxAbs, 10.0 / 255.0);
    EXPECT_DOUBLE_EQ(d.meanAbs, 11.0 / 12.0 / 255.0);
    EXPECT_EQ(compareImages(a, std::vector<uint8_t>(8, 0)).pixels, 4u);   // size mismatch: all differ
}

TEST(Sweep, RowLayout) {
    SweepSpec s;
    ASSERT_EQ(parseErr(R"({"axes": {"lights": [16], "renderer": ["tiled-cpu"]}, "error": true})", &s), "");
    std::vector<SweepPoint> pts;
    ASSERT_EQ(expandGrid(s, pts), "");
    auto cols = sweepColumns(s);
    EXPECT_EQ(cols[0], "lights");
    EXPECT_EQ(cols[1], "renderer");
    EXPECT_EQ(std::count(cols.begin(), cols.end(), "lights"), 1);   // axis keys are not repeated
    for (const char* c : {"scene", "tile_size", "tile_depth", "cpu_layout", "warmup_frames", "gpu_frame_ms_median",
                          "gpu_frame_ms_p95", "depth_prepass_ms_median", "shading_ms_p95", "gpu_tiling_ms_median",
                          "cpu_tiling_ms_median", "upload_ms_p95", "cpu_frame_ms_median", "fps", "visible_lights",
                          "max_tile_lights", "mean_tile_lights", "saturated_tiles", "dropped_refs", "error_mean",
                          "error_max", "error_pixels", "gpu", "driver", "build"})
        EXPECT_NE(std::find(cols.begin(), cols.end(), c), cols.end()) << c;
    EXPECT_EQ(cols.back(), "build");
    SweepMeasurement m;
    m.median.assign(timingColumns().size(), NAN);
    m.p95.assign(timingColumns().size(), NAN);
    m.median[0] = 2.0;
    m.fps = 500;
    m.hasError = true;
    m.error.pixels = 3;
    SweepRow r = makeSweepRow(s, pts[0], m, SweepIdentity{"llvmpipe, x", "4.5 (Core) Mesa", "0.1.0"});
    ASSERT_EQ(r.csv.size(), cols.size());
    EXPECT_EQ(r.csv[0], "16");
    EXPECT_EQ(r.csv[1], "tiled-cpu");
    EXPECT_EQ(r.json["lights"], 16);
    EXPECT_EQ(r.json["fps"], 500.0);
    EXPECT_TRUE(r.json["dropped_refs"].is_null());
    EXPECT_EQ(r.json["error_pixels"], 3.0);
    std::string line = csvLine(r.csv);
    EXPECT_NE(line.find("\"llvmpipe, x\""), std::string::npos);   // escaped
    EXPECT_EQ(jsonPathFor("out/results.csv"), "out/results.json");
    EXPECT_EQ(jsonPathFor("out/results"), "out/results.json");
}

TEST(Sweep, LoadsFromDisk) {
    namespace fs = std::filesystem;
    fs::path p = fs::temp_directory_path() / "tilelab-sweep-test.json";
    std::ofstream(p) << R"({"axes": {"tile_depth": [16, 255]}})";
    SweepSpec s;
    EXPECT_EQ(loadSweepFile(p.string(), Settings{}, s), "");
    EXPECT_EQ(gridSize(s), 2u);
    fs::remove(p);
    EXPECT_NE(loadSweepFile(p.string(), Settings{}, s).find("cannot open sweep file"), std::string::npos);
}

TEST(Autotune, GridFromTheFieldTable) {
    auto tiled = tiledRendererNames();
    ASSERT_FALSE(tiled.empty());
    EXPECT_EQ(std::find(tiled.begin(), tiled.end(), "forward"), tiled.end());
    EXPECT_NE(std::find(tiled.begin(), tiled.end(), "tiled-cpu"), tiled.end());

    Settings cur;
    cur.renderer = "tiled-cpu";
    SweepSpec s;
    ASSERT_EQ(makeAutotuneSpec(cur, false, s), "");
    EXPECT_EQ(gridSize(s), 4u * 8u);
    std::vector<SweepPoint> pts;
    ASSERT_EQ(expandGrid(s, pts), "");
    EXPECT_EQ(pts.back().settings.tileDepth, 1024);
    EXPECT_EQ(pts.back().settings.tileSize, 64);

    ASSERT_EQ(makeAutotuneSpec(cur, true, s), "");
    EXPECT_EQ(gridSize(s), tiled.size() * 32u);

    cur.overflow = "unbounded";
    ASSERT_EQ(makeAutotuneSpec(cur, false, s), "");
    EXPECT_EQ(gridSize(s), 4u);

    cur.renderer = "forward";
    EXPECT_NE(makeAutotuneSpec(cur, false, s).find("renderer 'forward' builds no tile lists"), std::string::npos);
}

TEST(Autotune, PicksTheFastestWithoutDroppedLights) {
    auto meas = [](double ms, double dropped) {
        SweepMeasurement m;
        m.median.assign(timingColumns().size(), NAN);
        m.median[0] = ms;
        m.last.droppedRefs = dropped;
        return m;
    };
    std::vector<SweepMeasurement> ms = {meas(1.0, 5), meas(3.0, 0), meas(2.0, 0), meas(2.5, 0)};
    EXPECT_EQ(pickFastest(ms), 2);
    EXPECT_EQ(pickFastest({meas(1.0, 1), meas(1.0, NAN)}), -1);
    SweepMeasurement cpuOnly;
    cpuOnly.median.assign(timingColumns().size(), NAN);
    cpuOnly.median.back() = 7.0;   // cpu_frame_ms is the last timing column
    EXPECT_EQ(timingColumns().back(), "cpu_frame_ms");
    EXPECT_DOUBLE_EQ(rankingMs(cpuOnly), 7.0);
}

TEST(Sweep, MeasurementKeyIgnoresOnlyWhatTheRendererIgnores) {
    Settings a;
    a.renderer = "forward";
    Settings b = a;
    b.tileSize = 64;
    b.tileDepth = 16;
    b.clusterSlices = 8;
    EXPECT_EQ(measurementKey(a), measurementKey(b));   // forward has no tiles
    b.lights = 17;
    EXPECT_NE(measurementKey(a), measurementKey(b));
    a.renderer = b.renderer = "tiled-gpu";
    b.lights = a.lights;
    EXPECT_NE(measurementKey(a), measurementKey(b));   // tiles matter to tiled-gpu...
    b = a;
    b.clusterSlices = 8;
    b.cpuLayout = "texture3d";
    EXPECT_EQ(measurementKey(a), measurementKey(b));   // ...clusters and the CPU layout do not
    a.renderer = b.renderer = "clustered";
    EXPECT_NE(measurementKey(a), measurementKey(b));
    a.animate = true;
    EXPECT_EQ(measurementKey(a), "");                  // animated: never reused
}
