// GltfLoader: glTF 2.0 (.gltf + external/embedded data, or binary .glb) into a SceneData.
//
// Loads the node hierarchy of the default scene (else scene 0, else every root node), every
// TRIANGLES primitive (other modes are skipped with a warning in SceneData::warnings), base
// colour and normal textures as RGBA8 (srgb / linear; an image used both ways is duplicated),
// alpha mode and cutoff, double-sidedness and the base colour factor. Missing normals are
// generated flat, missing tangents from the UVs. A mesh referenced by several nodes becomes one
// set of primitives drawn with several instances.
//
// Every problem with the file is a one-line error naming the file: missing/unreadable files,
// empty or non-glTF files, truncated .glb, JSON syntax errors, accessors or buffer views out of
// range, indices >= the vertex count, missing buffer/image files, absurd sizes (images over
// 16384 px a side, over 2^28 vertices or indices). Accessors are validated before any read.
#pragma once
#include <string>

#include "Result.h"
#include "SceneData.h"

namespace tl {

struct GltfLoadOptions {
    float fitTo = 0.0f;  // > 0: scale the model (about the origin) so its largest extent is fitTo
};

constexpr int GLTF_MAX_IMAGE_SIDE = 16384;
constexpr uint64_t GLTF_MAX_ELEMENTS = uint64_t(1) << 28;  // vertices or indices, in total

Result<SceneData> loadGltf(const std::string& path, const GltfLoadOptions& options = {});

}  // namespace tl
