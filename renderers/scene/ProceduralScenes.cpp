#include "ProceduralScenes.h"

#include <algorithm>
#include <cctype>

namespace tl {

std::vector<std::string> builtinSceneNames() { return {"atrium", "landscape"}; }

Result<SceneData> makeBuiltinScene(const std::string& name) {
    std::string key = name;
    std::transform(key.begin(), key.end(), key.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    if (key == "atrium") return makeAtrium();
    if (key == "landscape" || key == "grass") return makeLandscape();
    return makeError("unknown built-in scene '" + name + "' (expected one of: atrium, landscape, grass)");
}

}  // namespace tl
