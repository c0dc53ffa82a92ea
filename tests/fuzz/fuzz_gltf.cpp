// libFuzzer target: arbitrary bytes as a .glb / .gltf file through the scene loader.
// The loader must return an error message or a scene — never crash, never read out of bounds
// (build with -fsanitize=fuzzer,address,undefined; see tests/fuzz/CMakeLists.txt).
#include <cstdint>
#include <cstdio>
#include <string>
#include <unistd.h>

#include "GltfLoader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    static const std::string path = "/tmp/tilelab-fuzz-" + std::to_string(getpid()) + ".glb";
    FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) return 0;
    std::fwrite(data, 1, size, f);
    std::fclose(f);
    auto r = tl::loadGltf(path);
    if (r) {
        // Touch the result so the optimiser keeps it: every batch must reference valid data.
        const tl::SceneData& s = r.value();
        for (const tl::DrawBatch& b : s.batches) {
            if (b.primitive >= s.primitives.size() || b.firstInstance + b.instanceCount > s.instances.size()) __builtin_trap();
            const tl::Primitive& p = s.primitives[b.primitive];
            if (size_t(p.firstIndex) + p.indexCount > s.indices.size()) __builtin_trap();
        }
    }
    return 0;
}
