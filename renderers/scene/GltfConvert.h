// GltfConvert (internal to tilelab_scene): a parsed tinygltf::Model into a SceneData.
// Errors are messages without the file name; GltfLoader prefixes it.
#pragma once
#include <tiny_gltf.h>

#include "Result.h"
#include "SceneData.h"

namespace tl {

// Validates every accessor/buffer view/index it uses before reading, converts the default
// scene's node hierarchy, primitives, materials and images. Sets geometry, instances, batches,
// bounds and warnings; camera/near/far/light radius are left to the caller.
Result<SceneData> convertGltfModel(const tinygltf::Model& model);

}  // namespace tl
