#include "Exporters.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <system_error>
#include <sstream>

#include <nlohmann/json.hpp>
#include <stb_image.h>
#include <stb_image_write.h>

#include "ClusterBinner.h"
#include "TileGrid.h"

namespace tl {

namespace {
std::string sysErr(const std::string& path) {
    return "cannot write '" + path + "': " + std::strerror(errno ? errno : EIO);
}

std::string num(double v) {
    if (std::isnan(v)) return "";
    char buf[64];
    if (v == std::floor(v) && std::fabs(v) < 1e15) std::snprintf(buf, sizeof buf, "%.0f", v);
    else std::snprintf(buf, sizeof buf, "%.4f", v);
    return buf;
}

// The stats part of a CSV row: name and accessor, in column order.
struct StatCol { const char* name; double FrameStats::*member; };
const StatCol STAT_COLS[] = {
    {"cpu_tiling_ms", &FrameStats::cpuTilingMs},   {"cpu_tiling_threads", &FrameStats::cpuTilingThreads},
    {"upload_ms", &FrameStats::uploadMs},          {"upload_wait_ms", &FrameStats::uploadWaitMs},
    {"gpu_tiling_ms", &FrameStats::gpuTilingMs},   {"gpu_tiling_fine_ms", &FrameStats::gpuTilingFineMs},
    {"depth_prepass_ms", &FrameStats::depthPrepassMs},
    {"shading_ms", &FrameStats::shadingMs},        {"gpu_frame_ms", &FrameStats::gpuFrameMs},
    {"cpu_frame_ms", &FrameStats::cpuFrameMs},     {"visible_lights", &FrameStats::visibleLights},
    {"max_tile_lights", &FrameStats::maxTileLights}, {"mean_tile_lights", &FrameStats::meanTileLights},
    {"saturated_tiles", &FrameStats::saturatedTiles}, {"dropped_refs", &FrameStats::droppedRefs},
    {"upload_bytes", &FrameStats::uploadBytes},    {"tile_memory_bytes", &FrameStats::tileMemoryBytes},
    {"active_tiler_gpu", &FrameStats::activeTiler},
    {"error_pixels", &FrameStats::errorPixels},    {"error_max", &FrameStats::errorMax},
    {"error_ms", &FrameStats::errorMs},            {"waste_share", &FrameStats::wasteShare},
};
// Settings columns come first in this order, then every other csv-flagged field.
const char* LEAD_KEYS[] = {"renderer", "scene", "lights", "tile_size", "tile_depth", "msaa", "width", "height"};

std::vector<const SettingsField*> settingCols() {
    std::vector<const SettingsField*> cols;
    for (const char* k : LEAD_KEYS) cols.push_back(findField(k));
    for (const SettingsField& f : settingsFields()) {
        if (!f.csv) continue;
        bool lead = false;
        for (const char* k : LEAD_KEYS) lead |= (std::strcmp(k, f.key) == 0);
        if (!lead) cols.push_back(&f);
    }
    return cols;
}

std::string csvEscape(const std::string& s) {
    if (s.find_first_of(",\"\n") == std::string::npos) return s;
    std::string o = "\"";
    for (char c : s) { if (c == '"') o += '"'; o += c; }
    return o + "\"";
}
}  // namespace

std::string makeParentDirs(const std::string& path) {
    const std::filesystem::path parent = std::filesystem::path(path).parent_path();
    if (parent.empty()) return "";
    std::error_code ec;
    std::filesystem::create_directories(parent, ec);
    if (ec) return "cannot create folder '" + parent.string() + "' for '" + path + "': " + ec.message();
    return "";
}

std::string writePng(const std::string& path, int w, int h, const std::vector<uint8_t>& rgba) {
    if (w <= 0 || h <= 0 || rgba.size() < size_t(w) * h * 4) return "cannot write '" + path + "': empty image";
    if (std::string e = makeParentDirs(path); !e.empty()) return e;
    // Encoded in memory, then written and checked like every other output (stbi_write_png does
    // not check its fwrite: a full disk gave exit 0 and a truncated file).
    std::string png;
    auto append = [](void* ctx, void* data, int size) { static_cast<std::string*>(ctx)->append(static_cast<const char*>(data), size_t(size)); };
    if (!stbi_write_png_to_func(append, &png, w, h, 4, rgba.data(), w * 4)) return "cannot write '" + path + "': PNG encoding failed";
    errno = 0;
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    if (!out) return sysErr(path);
    out.write(png.data(), std::streamsize(png.size()));
    out.flush();
    if (!out) return sysErr(path);
    out.close();
    if (out.fail()) return sysErr(path);
    return "";
}

std::string readPng(const std::string& path, int& w, int& h, std::vector<uint8_t>& rgba) {
    int n = 0;
    unsigned char* data = stbi_load(path.c_str(), &w, &h, &n, 4);
    if (!data) return "cannot read PNG '" + path + "': " + (stbi_failure_reason() ? stbi_failure_reason() : "unknown");
    rgba.assign(data, data + size_t(w) * h * 4);
    stbi_image_free(data);
    return "";
}

std::vector<std::string> csvColumns() {
    std::vector<std::string> c{"frame"};
    for (const SettingsField* f : settingCols()) c.push_back(f->key);
    for (const StatCol& s : STAT_COLS) c.push_back(s.name);
    return c;
}

std::string csvRow(const FrameRecord& r) {
    std::string row = std::to_string(r.stats.frame);
    for (const SettingsField* f : settingCols()) row += "," + csvEscape(fieldValueString(r.settings, *f));
    for (const StatCol& s : STAT_COLS) row += "," + num(r.stats.*s.member);
    return row;
}

std::string writeCsv(const std::string& path, const std::vector<FrameRecord>& rows) {
    if (std::string e = makeParentDirs(path); !e.empty()) return e;
    errno = 0;
    std::ofstream out(path, std::ios::trunc);
    if (!out) return sysErr(path);
    auto cols = csvColumns();
    for (size_t i = 0; i < cols.size(); ++i) out << (i ? "," : "") << cols[i];
    out << "\n";
    for (const FrameRecord& r : rows) out << csvRow(r) << "\n";
    out.flush();
    if (!out) return sysErr(path);
    return "";
}

namespace {

nlohmann::json lightsJson(const TileDumpInfo& info) {
    nlohmann::json lights = nlohmann::json::array();
    for (size_t i = 0; i + 3 < info.lights.size(); i += 4)
        lights.push_back({info.lights[i], info.lights[i + 1], info.lights[i + 2], info.lights[i + 3]});
    return lights;
}

std::string writeJson(const std::string& path, const nlohmann::json& j) {
    if (std::string e = makeParentDirs(path); !e.empty()) return e;
    errno = 0;
    std::ofstream out(path, std::ios::trunc);
    if (!out) return sysErr(path);
    out << j.dump();
    out.flush();
    if (!out) return sysErr(path);
    return "";
}

}  // namespace

std::string writeTileDump(const std::string& path, const TileDumpInfo& info, const binning::TileLists& L) {
    using nlohmann::json;
    json j;
    j["format"] = "tilelab-tiles/1";
    j["renderer"] = info.renderer;
    j["bounds"] = info.bounds;
    j["overflow"] = toString(L.policy);   // what the lists were built with (tiled-deferred: unbounded)
    j["viewport"] = {L.grid.width, L.grid.height};
    j["tile_size"] = L.grid.tileSize;
    j["tile_depth"] = L.depth;
    j["tiles"] = {L.grid.tilesX, L.grid.tilesY};
    j["view"] = std::vector<float>(info.view, info.view + 16);
    j["proj"] = std::vector<float>(info.proj, info.proj + 16);
    j["lights"] = lightsJson(info);
    json lists = json::array();
    size_t tiles = size_t(L.grid.tilesX) * L.grid.tilesY;
    for (size_t t = 0; t < tiles; ++t)
        lists.push_back(std::vector<uint32_t>(L.indices.begin() + L.offset[t], L.indices.begin() + L.offset[t] + L.count[t]));
    j["tile_lists"] = std::move(lists);
    j["dropped"] = L.dropped;
    if (!info.depthBounds.empty()) {
        json db = json::array();
        for (const glm::vec2& b : info.depthBounds)
            db.push_back(b.x > b.y ? json(nullptr) : json({b.x, b.y}));
        j["depth_bounds"] = std::move(db);
    }
    return writeJson(path, j);
}

std::string writeClusterDump(const std::string& path, const TileDumpInfo& info, const binning::ClusterLists& L) {
    using nlohmann::json;
    const binning::ClusterGrid& g = L.grid;
    json j;
    j["format"] = "tilelab-clusters/1";
    j["renderer"] = info.renderer;
    j["bounds"] = info.bounds;
    j["overflow"] = toString(L.policy);
    j["viewport"] = {g.tiles.width, g.tiles.height};
    j["tile_size"] = g.tiles.tileSize;
    j["tiles"] = {g.tiles.tilesX, g.tiles.tilesY};
    j["slices"] = g.slices;
    j["near"] = g.nearZ;
    j["far"] = g.farZ;
    j["slice_depths"] = g.boundary;
    j["cluster_depth"] = L.depth;
    j["view"] = std::vector<float>(info.view, info.view + 16);
    j["proj"] = std::vector<float>(info.proj, info.proj + 16);
    j["lights"] = lightsJson(info);
    json occ = json::array(), clusters = json::array(), dropped = json::array();
    for (uint32_t t = 0; t < g.tiles.tileCount(); ++t) {
        json o = json::array(), ct = json::array(), dt = json::array();
        for (uint32_t k = 0; k < g.slices; ++k) {
            if (t < L.occupancy.size() && (L.occupancy[t] >> k) & 1u) o.push_back(k);
            auto list = L.list(g.index(t, k));
            ct.push_back(std::vector<uint32_t>(list.begin(), list.end()));
            dt.push_back(L.dropped[g.index(t, k)]);
        }
        occ.push_back(std::move(o));
        clusters.push_back(std::move(ct));
        dropped.push_back(std::move(dt));
    }
    j["occupancy"] = std::move(occ);
    j["clusters"] = std::move(clusters);
    j["dropped"] = std::move(dropped);
    j["visible_lights"] = L.visibleLights;
    return writeJson(path, j);
}

}  // namespace tl
