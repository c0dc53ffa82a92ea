// Cli: the command line. Every Settings field becomes a flag (--tile-size from
// tile_size) through the field table; the run options below are the only extra flags.
#pragma once
#include <string>
#include <vector>

#include "Settings.h"

namespace tl {

struct RunOptions {
    bool headless = false;
    std::string screenshot;     // PNG of the final image (no UI) after the last frame
    std::string screenshotUi;   // windowed: PNG including the ImGui layer
    std::string timings;        // CSV, one row per frame
    std::string dumpTiles;      // JSON tile dump after the last frame
    std::string dumpClusters;   // JSON cluster dump after the last frame (clustered)
    std::string settingsFile;   // preset read before the flags
    std::string eglPlatform;    // "", "device", "surfaceless"
    bool debugGl = false;       // debug context
    std::string sweep;          // sweep file (app/Sweep.h); implies headless
    std::string out;            // sweep / autotune results CSV (+ .json next to it)
    std::vector<std::string> sweepAxes;   // --sweep-axis KEY=V1,V2: replaces that axis's values
    std::string sweepFrames;    // --sweep-frames WARMUP,FRAMES: overrides the file's
    bool autotune = false;      // search tile size x depth for this scene (app/Autotune.h)
    bool autotuneRenderers = false;  // autotune: also search over every tiled renderer
};

struct CliResult {
    int exitCode = -1;          // >= 0: exit now with this code (help printed, or an error)
    Settings settings;
    RunOptions run;
};

CliResult parseCommandLine(int argc, char** argv);
// Reads a settings preset file into s. Returns "" or a one-line message.
std::string loadSettingsFile(const std::string& path, Settings& s);

}  // namespace tl
