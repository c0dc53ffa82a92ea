// ShaderLoader: reads GLSL 4.50 files under shaders/, resolves #include "file"
// textually (search: the including file's folder, the shaders root, then shared/,
// common/, tiled/; each file once per program), injects permutation #defines after #version, and remembers
// every file it read with its timestamp so Program can hot-reload.
//
// Each included file gets a #line directive with its own source-string number, so a
// driver message "0:12(3): error" maps back to "shaders/shared/x.h:12". mapLog() does it.
#pragma once
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "Result.h"

namespace tl::gl {

using Defines = std::vector<std::pair<std::string, std::string>>;  // name, value ("" allowed)

struct ShaderSource {
    std::string text;                          // what goes to glShaderSource
    std::vector<std::filesystem::path> files;  // index = #line source number
    std::vector<std::filesystem::file_time_type> stamps;
};

// Finds the shaders/ folder: $TILELAB_SHADER_DIR, next to the executable
// (../share/tilelab/shaders, ./shaders, ../shaders), then the source tree baked in at build time.
std::filesystem::path shaderRoot();
void setShaderRoot(const std::filesystem::path& root);  // tests point it at a temp folder

Result<ShaderSource> loadShaderSource(const std::filesystem::path& file, const Defines& defines);

// Rewrites "0:LINE(COL)" / "0(LINE)" references in a driver log to "file:LINE".
std::string mapLog(const std::string& log, const ShaderSource& src);

}  // namespace tl::gl
