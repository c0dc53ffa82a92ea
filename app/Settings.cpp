#include "Settings.h"
#include "JsonFile.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <nlohmann/json.hpp>

namespace tl {
namespace {

#define F(key, member, group, help, ...) SettingsField{key, &Settings::member, group, help, __VA_ARGS__}

std::vector<SettingsField> makeFields() {
    std::vector<SettingsField> f = {
        F("scene", scene, "Scene", "Scene: atrium, landscape (alias grass) or a .gltf/.glb file path", 0, 0, {}, false, true),
        F("camera", camera, "Scene", "Camera bookmark of the scene (bench, overview, ...)", 0, 0, {}, false, true),
        F("fit_to", fitTo, "Scene", "glTF: scale the model so its largest extent is this many metres (0 = as authored)", 0, 10000),
        F("renderer", renderer, "Renderer", "Renderer", 0, 0,
          {"forward", "tiled-cpu", "tiled-gpu", "tiled-gpu-atomic", "tiled-auto", "deferred", "tiled-deferred", "clustered"}, false, true),
        F("compare_tilers", compareTilers, "Renderer", "tiled-cpu / tiled-gpu: also build the lists with the other tiler every frame (shadow run) so both are timed", 0, 1, {}, false, true),
        F("lights", lights, "Lights", "Number of point lights", 0, 1000000, {}, true, true),
        F("light_radius", lightRadius, "Lights", "Mean light radius in world units (0 = the scene's suggestion)", 0, 1000, {}, false, true),
        F("light_radius_spread", lightRadiusSpread, "Lights", "Radii vary in [R(1-s), R(1+s)]", 0, 1),
        F("light_distribution", lightDistribution, "Lights", "Where lights are placed", 0, 0, {"uniform", "floor", "clusters"}, false, true),
        F("seed", seed, "Lights", "Seed of the light generator (same seed, same lights, every platform)", 0, 2147483647, {}, false, true),
        F("animate", animate, "Lights", "Animate lights (orbit and bob)", 0, 1),
        F("animation_speed", animationSpeed, "Lights", "Animation speed factor", 0, 10),
        F("light_intensity", lightIntensity, "Lights", "Intensity multiplier for every light", 0, 100),
        F("tile_size", tileSize, "Tiling", "Tile size in pixels (S x S)", 4, 128, {}, false, true),
        F("tile_depth", tileDepth, "Tiling", "Tile depth: the most lights one tile list holds", 1, 65535, {}, true, true),
        F("bounds", bounds, "Tiling", "Screen bounds of a light: exact sphere, thesis AABB corners (made safe), or thesis corners as written",
          0, 0, {"sphere", "aabb-corners", "naive-corners"}, false, true),
        F("overflow", overflow, "Tiling", "When a tile is full: drop later lights (thesis), keep the most important, or unbounded lists",
          0, 0, {"drop", "importance", "unbounded"}, false, true),
        F("depth_bounds", depthBounds, "Tiling", "Cull each tile's lights by its depth range too (min/max, or Harada's 2.5D 32-cell bitmask); tiled-cpu: its CPU lists refined on the GPU after the depth pre-pass",
          0, 0, {"off", "minmax", "bitmask"}, false, true),
        F("cpu_tiler", cpuTiler, "Tiling", "CPU tiler: the thesis's single-threaded loop, or the fast multi-threaded one", 0, 0,
          {"thesis", "fast"}, false, true),
        F("cpu_layout", cpuLayout, "Tiling", "Upload layout of CPU tile lists: the thesis's 3D texture, or compact SSBO lists", 0, 0,
          {"texture3d", "compact"}, false, true),
        F("row_spans", rowSpans, "Tiling", "CPU tiler, sphere bounds: per tile row, only the tiles the sphere really reaches in that row (tighter lists; "
          "costs the CPU binning 2-3x at 2000 lights, more where tiles saturate; the thesis binned whole rects, as the GPU tilers do)", 0, 1, {}, false, true),
        F("tile_memory_budget_mb", tileMemoryBudgetMb, "Tiling", "Refuse tile lists larger than this (MiB): tiles x depth x 4 bytes", 1, 1 << 20),
        F("cluster_slices", clusterSlices, "Clustered", "clustered: depth slices per screen tile, spaced exponentially from the near to the far plane", 1, 64, {}, false, true),
        F("cluster_near", clusterNear, "Clustered", "clustered: view distance where the first depth slice ends (m); the other slices are exponential from there to the far plane, so they are finer where the geometry is (0 = all slices exponential from the near plane)", 0, 100000, {}, false, true),
        F("cluster_builder", clusterBuilder, "Clustered", "clustered: who assigns lights to clusters: compute shader, or the CPU core (reads the occupancy back: a stall)", 0, 0, {"gpu", "cpu"}, false, true),
        F("cpu_threads", cpuThreads, "Tiling", "Threads of the fast CPU tiler (0 = all cores, or one where that is faster)", 0, 256),
        F("width", width, "Quality", "Render width in pixels", 16, 16384, {}, false, true),
        F("height", height, "Quality", "Render height in pixels", 16, 16384, {}, false, true),
        F("msaa", msaa, "Quality", "MSAA samples (1, 2, 4, 8)", 1, 8, {}, false, true),
        F("transparency", transparency, "Quality", "Draw alpha-blended surfaces (banners)", 0, 1, {}, false, true),
        F("vsync", vsync, "Quality", "Vertical sync in the window", 0, 1),
        F("exposure", exposure, "Quality", "Exposure before tone mapping", 0.01, 100),
        F("ambient", ambient, "Quality", "Ambient light level", 0, 1),
        F("frames", frames, "Run", "Frames to render (headless; window: 0 = until closed)", 0, 100000000),
        F("overlay", overlay, "Overlay", "Heatmap over the image: lights per tile (black 0, ramp to the tile depth or, for unbounded lists, the fullest tile; magenta at the cap, white over it) or dropped lights per tile, or the per-pixel error against the forward image of the same frame (rendered on demand; its cost is error_ms)",
          0, 0, {"none", "count", "saturation", "error", "waste"}),
        F("overlay_opacity", overlayOpacity, "Overlay", "Opacity of the overlay", 0, 1),
        F("tile_grid", tileGrid, "Overlay", "Draw tile borders with the overlay", 0, 1),
    };
    return f;
}

#undef F

std::string numStr(double v) {
    std::ostringstream ss;
    ss.precision(12);
    ss << v;
    return ss.str();
}

}  // namespace

const std::vector<SettingsField>& settingsFields() {
    static const std::vector<SettingsField> fields = makeFields();
    return fields;
}

const SettingsField* findField(const std::string& key) {
    for (const SettingsField& f : settingsFields())
        if (key == f.key) return &f;
    return nullptr;
}

std::string cliFlag(const SettingsField& f) {
    std::string s = std::string("--") + f.key;
    for (char& c : s) if (c == '_') c = '-';
    return s;
}

std::string fieldValueString(const Settings& s, const SettingsField& f) {
    return std::visit([&](auto m) -> std::string {
        using T = std::decay_t<decltype(s.*m)>;
        if constexpr (std::is_same_v<T, std::string>) return s.*m;
        else if constexpr (std::is_same_v<T, bool>) return (s.*m) ? "1" : "0";
        else return numStr(double(s.*m));
    }, f.member);
}

static std::string checkField(const Settings& s, const SettingsField& f) {
    return std::visit([&](auto m) -> std::string {
        using T = std::decay_t<decltype(s.*m)>;
        if constexpr (std::is_same_v<T, std::string>) {
            const std::string& v = s.*m;
            if (f.choices.empty()) return v.empty() && std::string(f.key) == "scene" ? "scene: must not be empty" : "";
            for (const std::string& c : f.choices) if (c == v) return "";
            std::string allowed;
            for (size_t i = 0; i < f.choices.size(); ++i) allowed += (i ? ", " : "") + f.choices[i];
            return std::string(f.key) + ": unknown value '" + v + "' (allowed: " + allowed + ")";
        } else if constexpr (std::is_same_v<T, bool>) {
            return "";
        } else {
            double v = double(s.*m);
            if (!std::isfinite(v) || v < f.min || v > f.max)
                return std::string(f.key) + ": " + numStr(v) + " is out of range [" + numStr(f.min) + ", " + numStr(f.max) + "]";
            return "";
        }
    }, f.member);
}

std::string rendererNote(const Settings& s) {
    std::string n;
    auto add = [&](const std::string& t) { n += (n.empty() ? "" : "\n") + t; };
    if (s.renderer == "deferred" || s.renderer == "tiled-deferred") {
        if (s.transparency)
            add(s.renderer == "deferred"
                    ? "transparent surfaces cannot live in the G-buffer: drawn afterwards with forward shading over all lights (in shading time)"
                    : "transparent surfaces cannot live in the G-buffer: drawn afterwards with tiled forward shading over candidate lists of "
                      "their own, culled by their per-tile depth range (in shading time)");
        if (s.msaa > 1) add("MSAA: per-sample shading on edge pixels only, per pixel elsewhere");
    }
    if (s.renderer == "tiled-deferred")
        add(std::string("tiled-deferred: 16 px tiles, candidate lists from tiled-gpu's culling, unbounded, exact sphere bounds (tile_size, "
                        "tile_depth, overflow and bounds do not apply); ") +
            (s.depthBounds == "off" ? "depth_bounds off: opaque candidates from the light rects alone"
                                    : "depth_bounds " + s.depthBounds + ": candidates culled by the G-buffer's tile depth ranges too") +
            "; the count overlay shows the candidates before the tile's exact depth-range test");
    if (s.renderer == "clustered") {
        add("clustered: 'per tile' stats are per cluster (mean over clusters holding geometry), saturated tiles = saturated clusters");
        if (s.clusterBuilder == "cpu") add("CPU builder: reads the occupancy back each frame (the CPU waits for the depth pre-pass)");
        if (s.depthBounds != "off") add("depth_bounds is ignored: the slices are the depth bounds");
    }
    if (s.renderer == "tiled-cpu" && s.depthBounds != "off")
        add(std::string("depth_bounds ") + s.depthBounds + ": the GPU shortens the CPU lists to the lights near each tile's opaque depth "
            "(gpu_tiling_ms); tile_depth caps the CPU lists before that test (what the CPU drops stays dropped); stats are the CPU "
            "lists', the count overlay the refined ones; transparent surfaces use the CPU lists" +
            (s.cpuLayout == "texture3d" ? "; the refinement reads the compact upload, so cpu_layout texture3d does not apply" : ""));
    if (s.renderer == "tiled-gpu-atomic" && s.overflow == "importance") add("overflow importance is not implemented by the atomic tiler: using drop");
    if (s.renderer == "tiled-gpu" && s.overflow == "importance" && s.depthBounds == "off" && s.transparency)
        add("overflow importance without depth_bounds, transparency on: full tiles keep the lights reaching the tile's opaque depth "
            "range (a min/max pass), and the transparent surfaces get lists of their own ranked by their fragments' range (two more "
            "passes and a second cull; where the range programs are unavailable neither is ranked by depth); culling stays off");
    if (s.renderer == "tiled-cpu" && s.overflow == "importance")
        add("overflow importance: full tiles keep the lights reaching the tile depth ranges of the newest frame the GPU finished "
            "(1-3 frames late; none in the first frame)");
    if (s.renderer == "forward") add("forward: every fragment x every light, no tiles (the ground truth)");
    return n;
}

uint64_t tileListBytes(const Settings& s) {
    if (s.tileSize <= 0) return 0;
    if (s.renderer == "clustered") {   // packed lists (bounded by the budget at run time) + per-cluster headers and counts
        uint64_t tiles = uint64_t((s.width + s.tileSize - 1) / s.tileSize) * uint64_t((s.height + s.tileSize - 1) / s.tileSize);
        return tiles * uint64_t(std::max(s.clusterSlices, 1)) * 20 + tiles * 24;
    }
    // Unbounded lists are packed: they grow with the references (bounded by the budget at run time).
    if (s.overflow == "unbounded") return 0;
    uint64_t tiles = uint64_t((s.width + s.tileSize - 1) / s.tileSize) * uint64_t((s.height + s.tileSize - 1) / s.tileSize);
    return tiles * (uint64_t(s.tileDepth) + 1) * 4;
}

std::string validateFields(const Settings& s) {
    for (const SettingsField& f : settingsFields())
        if (std::string e = checkField(s, f); !e.empty()) return e;
    if (s.msaa != 1 && s.msaa != 2 && s.msaa != 4 && s.msaa != 8) return "msaa: " + std::to_string(s.msaa) + " is not one of 1, 2, 4, 8";
    return "";
}

std::string validate(const Settings& s) {
    if (std::string e = validateFields(s); !e.empty()) return e;
    if (uint64_t need = tileListBytes(s); s.renderer == "clustered" && need > uint64_t(s.tileMemoryBudgetMb) << 20) {
        return "cluster_slices: " + std::to_string(s.clusterSlices) + " slices x " + std::to_string(uint64_t((s.width + s.tileSize - 1) / s.tileSize) * uint64_t((s.height + s.tileSize - 1) / s.tileSize)) +
               " tiles need " + std::to_string((need + (1 << 20) - 1) >> 20) + " MiB of cluster headers, over the budget of " +
               std::to_string(s.tileMemoryBudgetMb) + " MiB (raise --tile-memory-budget-mb, use larger tiles or fewer slices)";
    } else if (need > uint64_t(s.tileMemoryBudgetMb) << 20) {
        uint64_t tiles = need / ((uint64_t(s.tileDepth) + 1) * 4);
        return "tile_depth: " + std::to_string(s.tileDepth) + " lights per tile x " + std::to_string(tiles) + " tiles needs " +
               std::to_string((need + (1 << 20) - 1) >> 20) + " MiB of tile lists, over the budget of " +
               std::to_string(s.tileMemoryBudgetMb) + " MiB (raise --tile-memory-budget-mb, lower the depth, or use --overflow unbounded)";
    }
    return "";
}

std::string setFromJson(Settings& s, const std::string& key, const nlohmann::json& v) {
    const SettingsField* f = findField(key);
    if (!f) return "unknown settings key '" + key + "'";
    Settings copy = s;
    std::string err = std::visit([&](auto m) -> std::string {
        using T = std::decay_t<decltype(copy.*m)>;
        if constexpr (std::is_same_v<T, std::string>) {
            if (!v.is_string()) return key + ": expected a string, got " + jsonBrief(v);
            copy.*m = v.get<std::string>();
        } else if constexpr (std::is_same_v<T, bool>) {
            if (v.is_boolean()) copy.*m = v.get<bool>();
            else if (v.is_number_integer() && (v.get<long long>() == 0 || v.get<long long>() == 1)) copy.*m = v.get<long long>() == 1;
            else return key + ": expected true or false, got " + jsonBrief(v);
        } else if constexpr (std::is_same_v<T, int>) {
            if (!v.is_number()) return key + ": expected an integer, got " + jsonBrief(v);
            double d = v.get<double>();
            if (d != std::floor(d)) return key + ": expected an integer, got " + jsonBrief(v);
            if (d < f->min || d > f->max) return key + ": " + jsonBrief(v) + " is out of range [" + numStr(f->min) + ", " + numStr(f->max) + "]";
            copy.*m = int(d);
        } else {
            if (!v.is_number()) return key + ": expected a number, got " + jsonBrief(v);
            copy.*m = v.get<float>();
        }
        return "";
    }, f->member);
    if (!err.empty()) return err;
    if (std::string e = checkField(copy, *f); !e.empty()) return e;
    s = copy;
    return "";
}

std::string applyJson(Settings& s, const nlohmann::json& obj) {
    if (!obj.is_object()) return "settings must be a JSON object of key: value pairs";
    Settings copy = s;
    for (auto it = obj.begin(); it != obj.end(); ++it)
        if (std::string e = setFromJson(copy, it.key(), it.value()); !e.empty()) return e;
    if (std::string e = validate(copy); !e.empty()) return e;
    s = copy;
    return "";
}

nlohmann::json toJson(const Settings& s) {
    nlohmann::json j = nlohmann::json::object();
    for (const SettingsField& f : settingsFields())
        std::visit([&](auto m) { j[f.key] = s.*m; }, f.member);
    return j;
}

}  // namespace tl

namespace tl {

std::string setFromString(Settings& s, const std::string& key, const std::string& text) {
    const SettingsField* f = findField(key);
    if (!f) return "unknown settings key '" + key + "'";
    std::string flag = cliFlag(*f);
    nlohmann::json v;
    bool ok = std::visit([&](auto m) -> bool {
        using T = std::decay_t<decltype(s.*m)>;
        if constexpr (std::is_same_v<T, std::string>) { v = text; return true; }
        else if constexpr (std::is_same_v<T, bool>) {
            if (text == "1" || text == "true" || text == "on" || text == "yes") v = true;
            else if (text == "0" || text == "false" || text == "off" || text == "no") v = false;
            else return false;
            return true;
        } else if constexpr (std::is_same_v<T, int>) {
            try {
                size_t pos = 0;
                long long n = std::stoll(text, &pos);
                if (pos != text.size()) return false;
                v = n;
                return true;
            } catch (...) { return false; }
        } else {
            try {
                size_t pos = 0;
                double d = std::stod(text, &pos);
                if (pos != text.size() || !std::isfinite(d)) return false;
                v = d;
                return true;
            } catch (...) { return false; }
        }
    }, f->member);
    if (!ok) {
        const char* what = std::holds_alternative<int Settings::*>(f->member) ? "an integer"
                           : std::holds_alternative<bool Settings::*>(f->member) ? "0 or 1" : "a number";
        return flag + ": '" + text + "' is not " + what;
    }
    std::string e = setFromJson(s, key, v);
    if (!e.empty() && e.rfind(key, 0) == 0) e = flag + e.substr(std::string(key).size());
    return e;
}

}  // namespace tl
