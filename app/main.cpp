// tilelab: entry point. Parses the command line (app/Cli), then runs headless (EGL)
// or in a window (GLFW + ImGui). tilelab-headless is the same program built without
// the window, so it needs neither GLFW nor X11 (GPU machines, CI).
#include <cstdio>

#include "Cli.h"
#include "Run.h"

int main(int argc, char** argv) {
    tl::CliResult cli = tl::parseCommandLine(argc, argv);
    if (cli.exitCode >= 0) return cli.exitCode;
#ifdef TILELAB_HAS_WINDOW
    if (!cli.run.headless) return tl::runWindowed(cli);
#else
    if (!cli.run.headless)
        std::fprintf(stderr, "tilelab: this build has no window; rendering headless\n");
#endif
    return tl::runHeadless(cli);
}
