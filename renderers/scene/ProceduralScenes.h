// ProceduralScenes: the built-in scenes, generated on the CPU (no files needed).
//
//   atrium     a Sponza-like enclosed courtyard (36 x 16 x 14 m), two-storey arcades, gallery,
//              open roof, semi-transparent banners; > 100k triangles; bookmarks bench/overview/gallery
//   landscape  400 x 400 m hills with thousands of instanced rocks, trees and grass tufts
//              (> 500k drawn triangles); deterministic for a seed on every platform.
//              Alias "grass".
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "Result.h"
#include "SceneData.h"

namespace tl {

SceneData makeAtrium();
SceneData makeLandscape(uint32_t seed = 1);

std::vector<std::string> builtinSceneNames();  // {"atrium", "landscape"}
// "atrium", "landscape" or "grass" (case-insensitive); otherwise an error listing the names.
Result<SceneData> makeBuiltinScene(const std::string& name);

}  // namespace tl
