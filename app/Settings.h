// Settings: the one source of truth for every parameter of a frame. The UI panels, the
// command line, presets (JSON), sweep keys and CSV columns are all generated from the
// field table in Settings.cpp (settingsFields()), so they can never disagree:
// a new parameter is one struct member plus one table line.
#pragma once
#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace tl {

struct Settings {
    // Scene and camera
    std::string scene = "atrium";            // atrium | landscape | grass | path to .gltf/.glb
    std::string camera = "bench";            // a bookmark of the scene
    float fitTo = 0.0f;                      // glTF: scale so the largest extent is this (0 = as is)
    // Renderer
    std::string renderer = "tiled-gpu";      // the default: per-tile compute culling
    bool compareTilers = false;              // shadow run of the other tiler (tiled-cpu / tiled-gpu)
    // Lights
    int lights = 1024;
    float lightRadius = 0.0f;                // 0 = the scene's suggested radius
    float lightRadiusSpread = 0.25f;         // radii in [R(1-s), R(1+s)]
    std::string lightDistribution = "uniform";
    int seed = 1;
    bool animate = false;
    float animationSpeed = 1.0f;
    float lightIntensity = 1.0f;
    // Tiling
    int tileSize = 16;
    int tileDepth = 128;
    std::string bounds = "sphere";
    std::string overflow = "drop";
    std::string depthBounds = "off";         // off | minmax | bitmask (GPU tilers)
    std::string cpuTiler = "fast";
    std::string cpuLayout = "compact";
    bool rowSpans = true;                    // tiled-cpu, sphere bounds: per-row spans (BinningOptions::refineRows)
    int cpuThreads = 0;                      // 0 = all cores
    int tileMemoryBudgetMb = 2048;           // fixed-depth tile lists larger than this are refused
    // Clustered
    int clusterSlices = 24;                  // depth slices, exponential from near to far
    float clusterNear = 0.0f;                // far edge of the first slice (m); 0 = plain exponential
    std::string clusterBuilder = "gpu";      // gpu (compute) | cpu (binning::binClusters)
    // Quality
    int width = 1280;
    int height = 720;
    int msaa = 1;
    bool transparency = true;
    bool vsync = true;
    float exposure = 1.0f;
    float ambient = 0.03f;
    // Run (CLI-only in practice, but presets and sweeps may set them too)
    int frames = 0;                          // headless: frames to render (0 = 1); window: 0 = run until closed
    std::string overlay = "none";
    float overlayOpacity = 0.6f;
    bool tileGrid = false;

    bool operator==(const Settings&) const = default;
};

// One row of the field table.
struct SettingsField {
    using Member = std::variant<int Settings::*, float Settings::*, bool Settings::*, std::string Settings::*>;
    const char* key;          // JSON / sweep / CSV key ("tile_size"); CLI flag is --tile-size
    Member member;
    const char* group;        // UI panel section
    const char* help;
    double min = 0, max = 0;  // numeric range (inclusive)
    std::vector<std::string> choices;  // for strings: allowed values (empty = free text)
    bool logScale = false;    // UI slider
    bool csv = false;         // appears as a column in timing CSVs
};

const std::vector<SettingsField>& settingsFields();
const SettingsField* findField(const std::string& key);
std::string cliFlag(const SettingsField& f);   // "--tile-size"

// Bytes the fixed-depth tile lists of these settings need (tiles x depth x 4 bytes, plus
// the 3D texture layout's count layer); 0 for unbounded lists (they grow with the refs).
uint64_t tileListBytes(const Settings& s);

// Every field in its range / choices and the MSAA count, without the tile-memory budget: what one
// sweep axis value or a sweep's base can be checked for on its own (the budget depends on the
// grid point). Returns "" or a message naming the key, the value and what is allowed.
std::string validateFields(const Settings& s);
// validateFields, then the tile-memory budget of the lists these settings need.
std::string validate(const Settings& s);
// Sets one field from a JSON value (type-checked and validated). Returns "" or an error.
std::string setFromJson(Settings& s, const std::string& key, const nlohmann::json& v);
// Reads a settings object (unknown keys are errors). Returns "" or an error.
std::string applyJson(Settings& s, const nlohmann::json& obj);
nlohmann::json toJson(const Settings& s);
std::string fieldValueString(const Settings& s, const SettingsField& f);
// What the chosen renderer does differently from its name under these settings (fallbacks, costs
// the user must know about), one line each; "" when nothing. Shown in the window's stats panel.
std::string rendererNote(const Settings& s);

}  // namespace tl

namespace tl {
// Parses a command-line string for one field ("--lights 1e3" is refused: integers only).
std::string setFromString(Settings& s, const std::string& key, const std::string& text);
}  // namespace tl
