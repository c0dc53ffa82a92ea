// Exporters: PNG (stb_image_write), timing CSV, and the tile dump JSON.
// All return "" or a message naming the file and the reason (unwritable folder, disk full).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "FrameStats.h"
#include "Settings.h"

namespace tl {

namespace binning { struct TileLists; struct ClusterLists; }

// Creates the folders above `path` that do not exist yet ("" or a message naming the folder);
// every writer below calls it, so `--out r/results.csv` works without a `mkdir r` first.
std::string makeParentDirs(const std::string& path);

std::string writePng(const std::string& path, int width, int height, const std::vector<uint8_t>& rgbaTopRowFirst);
// Reads a PNG into RGBA8 (tests, image comparisons).
std::string readPng(const std::string& path, int& width, int& height, std::vector<uint8_t>& rgba);

// One recorded frame: the settings it ran with and what it measured.
struct FrameRecord {
    Settings settings;
    FrameStats stats;
};

std::vector<std::string> csvColumns();
std::string csvRow(const FrameRecord& r);
std::string writeCsv(const std::string& path, const std::vector<FrameRecord>& rows);

struct TileDumpInfo {
    std::string renderer, bounds, overflow;
    float view[16], proj[16];
    std::vector<float> lights;   // x,y,z,r per light (world)
    // Optional (--depth-bounds): per tile (zmin, zmax) view distance the lists were culled
    // against; written as "depth_bounds": [[zmin, zmax], ...], null for a tile without
    // geometry (zmin > zmax). Empty: the key is left out.
    std::vector<glm::vec2> depthBounds;
};
std::string writeTileDump(const std::string& path, const TileDumpInfo& info, const binning::TileLists& lists);
// --dump-clusters: {"format":"tilelab-clusters/1", renderer, bounds, overflow, viewport, tile_size,
// tiles [TX,TY], slices, near, far, slice_depths [slices+1 view distances], cluster_depth, view,
// proj, lights, occupancy [[slice ids with geometry] per tile], clusters: per tile, per slice
// [ids] (cluster (t, k) = clusters[t][k]), dropped: per tile, per slice}.
std::string writeClusterDump(const std::string& path, const TileDumpInfo& info, const binning::ClusterLists& lists);

}  // namespace tl
