// LabUi: the ImGui panels. ImGui only, no GL: panels edit a Settings copy (the app
// applies it when it differs) and read the FrameStats history. Buttons are returned
// as requests the app carries out.
//
//   Lab window   renderer / scene / light count, FPS and per-pass ms, screenshot buttons
//   Settings     every field of the table, grouped, generated (tooltips = help text)
//   Graphs       rolling frame/pass times drawn with the ImGui draw list
#pragma once
#include <string>
#include <vector>

#include "FrameStats.h"
#include "Settings.h"

namespace tl::ui {

struct UiRequests {
    bool screenshot = false;
    bool screenshotUi = false;
    bool reloadShaders = false;
    bool resetCamera = false;
    bool loadScene = false;      // sceneInput holds the path/name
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
};

// Draws all panels. 'pending' is edited in place. 'history' = all recorded frames.
UiRequests drawLabUi(Settings& pending, UiState& state, const std::vector<const FrameStats*>& recent,
                     const std::vector<std::string>& cameraNames);

// One generated widget per settings field of the given group ("" = all).
bool drawSettingsFields(Settings& s, const char* group);

}  // namespace tl::ui
