// Autotune: `--autotune [--autotune-renderers]` — for the current scene, camera and
// lights, measure tile_size {8,16,32,64} x tile_depth {16,32,64,92,128,255,512,1024}
// (x every tiled renderer with --autotune-renderers), keep the configurations without
// dropped light references and print the fastest with the table it came from
// (Markdown, stdout). Built on the sweep runner (app/Sweep.h); --out writes its CSV.
#pragma once
#include <string>
#include <vector>

#include "Settings.h"
#include "Sweep.h"

namespace tl {

struct CliResult;

// The renderer choices of the settings field table that build tile lists
// (everything but forward / deferred), read at run time.
std::vector<std::string> tiledRendererNames();

// The search grid around `current` as a sweep. Returns "" or a message (a renderer
// without tiles and no --autotune-renderers).
std::string makeAutotuneSpec(const Settings& current, bool allRenderers, SweepSpec& out);

// The time a configuration is ranked by: median GPU frame time, else median CPU frame time.
double rankingMs(const SweepMeasurement& m);
// Index of the fastest measurement with zero dropped refs, -1 if none.
int pickFastest(const std::vector<SweepMeasurement>& ms);

// The Markdown report: a header naming the scene and lights, the table, the winner.
std::string autotuneReport(const SweepSpec& spec, const GridResult& result);

int runAutotune(const CliResult& cli);

}  // namespace tl
