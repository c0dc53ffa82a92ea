// Run: the two ways tilelab runs — headless (EGL) and windowed (GLFW + ImGui).
// Both drive the same Lab; both return the process exit code.
#pragma once
#include "Cli.h"

namespace tl {

int runHeadless(const CliResult& cli);
int runWindowed(const CliResult& cli);   // only in the windowed build
// After the last frame: screenshot, tile dump, CSV. Returns "" or the first error.
class Lab;
std::string writeOutputs(Lab& lab, const RunOptions& run);

}  // namespace tl
