// LabUi: the ImGui panels. ImGui only, no GL: panels edit a Settings copy (the app
// applies it when it differs) and read the FrameStats history. Buttons are returned
// as requests the app carries out.
//
//   Lab window   renderer / scene / light count, FPS and per-pass ms, screenshot buttons
//   Settings     every field of the table, grouped, generated (tooltips = help text)
//   Graphs       rolling frame/pass times drawn with the ImGui draw list
#pragma once
#include <array>
#include <string>
#include <vector>

#include "FrameStats.h"
#include "Settings.h"

namespace tl::ui {

// What the app knows about the tile under the cursor / the pinned tile (filled by the
// app from the renderer's lists; the UI only draws it).
struct TileInfo {
    bool valid = false;
    int tx = 0, ty = 0, index = 0;
    int count = 0, dropped = 0, depth = 0;
    std::vector<unsigned> firstIds;                  // up to 16
    std::vector<std::array<float, 4>> lightRects;    // pinned: screen rects (window pixels, y down)
    std::string slices;                              // clustered: "slice:lights" of its occupied clusters
};

struct TileSummary {                // for the histogram and the stats, from the last lists
    bool valid = false;
    std::vector<int> histogram;     // bins of lights per tile
    int binWidth = 1;
    int tiles = 0, saturated = 0, overflowed = 0;
};

struct UiRequests {
    bool screenshot = false;
    bool screenshotUi = false;
    bool reloadShaders = false;
    bool resetCamera = false;
    bool loadScene = false;      // sceneInput holds the path/name
    bool savePreset = false;     // presetPath
    bool loadPreset = false;
    bool startRecording = false; // recordFrames frames to recordFolder
    bool saveBookmark = false;   // bookmarkName
};

struct UiState {
    char scenePath[512] = "";
    std::string message;         // last result (saved file, load error), shown until replaced
    bool messageIsError = false;
    std::string shaderErrors;    // compile errors to show (file:line: ...)
    std::string gpuName;
    bool matchWindow = true;     // render size follows the window
    int graphFrames = 240;
    bool pauseGraphs = false;
    char presetPath[512] = "tilelab-preset.json";
    char outFolder[512] = ".";
    char bookmarkName[64] = "saved";
    int recordFrames = 120;
    int recordingLeft = 0;       // > 0 while recording
    bool hoverTiles = true;      // tooltip of the tile under the cursor
    bool readBackGpuLists = false;  // GPU tilers: read lists back every frame (stalls) for hover/histogram
    TileInfo hovered, pinned;
    TileSummary summary;
};

// Draws all panels. 'pending' is edited in place. 'history' = all recorded frames.
UiRequests drawLabUi(Settings& pending, UiState& state, const std::vector<const FrameStats*>& recent,
                     const std::vector<std::string>& cameraNames);

// Tooltip for the hovered tile and rectangles of the pinned tile's lights (background draw list).
void drawTileInspector(const UiState& state);

// One generated widget per settings field of the given group ("" = all).
bool drawSettingsFields(Settings& s, const char* group);

}  // namespace tl::ui
