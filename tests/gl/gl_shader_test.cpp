// Shader loader: #include resolution, injected #defines, file:line of errors, hot reload
// that keeps the last good program when the new source does not compile.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "GlTestEnv.h"
#include "Program.h"
#include "ShaderLoader.h"

using namespace tl;
namespace fs = std::filesystem;

namespace {
struct TempShaders {
    fs::path root;
    TempShaders() {
        root = fs::temp_directory_path() / ("tilelab-shaders-" + std::to_string(::getpid()));
        fs::remove_all(root);
        fs::create_directories(root / "shared");
        fs::create_directories(root / "t");
        gl::setShaderRoot(root);
    }
    ~TempShaders() { gl::setShaderRoot({}); fs::remove_all(root); }
    void write(const std::string& rel, const std::string& text) {
        std::ofstream(root / rel) << text;
        // Make sure the timestamp moves even on coarse file systems.
        auto t = fs::last_write_time(root / rel);
        fs::last_write_time(root / rel, t + std::chrono::seconds(stampBump++));
    }
    int stampBump = 1;
};
const char* GOOD_COMP = "#version 450\n#include \"lib.glsl\"\nlayout(local_size_x=1) in;\n"
                        "layout(std430, binding=0) buffer B { uint v[]; };\nvoid main() { v[0] = value(); }\n";
}  // namespace

TEST(ShaderLoader, ResolvesIncludesAndDefines) {
    test::glContext();
    TempShaders t;
    t.write("t/lib.glsl", "#ifndef LIB\n#define LIB\nuint value() { return uint(MY_VALUE); }\n#endif\n");
    t.write("t/a.comp", GOOD_COMP);
    auto src = gl::loadShaderSource("t/a.comp", {{"MY_VALUE", "42"}});
    ASSERT_TRUE(src.ok()) << src.error();
    EXPECT_NE(src->text.find("#define MY_VALUE 42"), std::string::npos);
    EXPECT_NE(src->text.find("uint value()"), std::string::npos);
    EXPECT_EQ(src->files.size(), 2u);
    EXPECT_EQ(src->text.rfind("#version 450 core", 0), 0u) << "version must stay first";

    gl::Program p("test", {{GL_COMPUTE_SHADER, "t/a.comp"}}, {{"MY_VALUE", "42"}});
    ASSERT_TRUE(p.build()) << p.lastError();
    GLuint buf;
    glCreateBuffers(1, &buf);
    uint32_t zero = 0;
    glNamedBufferStorage(buf, 4, &zero, GL_DYNAMIC_STORAGE_BIT);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, buf);
    p.use();
    glDispatchCompute(1, 1, 1);
    glMemoryBarrier(GL_ALL_BARRIER_BITS);
    uint32_t v = 0;
    glGetNamedBufferSubData(buf, 0, 4, &v);
    EXPECT_EQ(v, 42u);
    glDeleteBuffers(1, &buf);
}

TEST(ShaderLoader, MissingIncludeNamesFileAndLine) {
    test::glContext();
    TempShaders t;
    t.write("t/b.comp", "#version 450\n\n#include \"nope.glsl\"\nvoid main(){}\n");
    auto src = gl::loadShaderSource("t/b.comp", {});
    ASSERT_FALSE(src.ok());
    EXPECT_NE(src.error().find("b.comp:3"), std::string::npos) << src.error();
    EXPECT_NE(src.error().find("nope.glsl"), std::string::npos) << src.error();
}

TEST(ShaderLoader, BrokenShaderReportsFileLineAndKeepsLastGoodProgram) {
    test::glContext();
    TempShaders t;
    t.write("t/lib.glsl", "#ifndef LIB\n#define LIB\nuint value() { return 7u; }\n#endif\n");
    t.write("t/a.comp", GOOD_COMP);
    gl::Program p("reload", {{GL_COMPUTE_SHADER, "t/a.comp"}});
    ASSERT_TRUE(p.build()) << p.lastError();
    GLuint good = p.id();
    EXPECT_FALSE(p.changedOnDisk());
    // Break the included file at its line 3.
    t.write("t/lib.glsl", "#ifndef LIB\n#define LIB\nuint value() { return 7u + ; }\n#endif\n");
    EXPECT_TRUE(p.changedOnDisk());
    EXPECT_TRUE(p.reloadIfChanged());
    EXPECT_EQ(p.id(), good) << "the last good program must be kept";
    EXPECT_TRUE(p.valid());
    EXPECT_NE(p.lastError().find("lib.glsl:3"), std::string::npos) << p.lastError();
    // Fix it: the program rebuilds and the error clears.
    t.write("t/lib.glsl", "#ifndef LIB\n#define LIB\nuint value() { return 8u; }\n#endif\n");
    EXPECT_TRUE(p.reloadIfChanged());
    EXPECT_TRUE(p.lastError().empty()) << p.lastError();
    EXPECT_TRUE(p.valid());
}

TEST(ShaderLoader, RealShadersAllCompile) {
    test::glContext();
    gl::setShaderRoot({});
    for (auto [vs, fs, def] : std::vector<std::tuple<const char*, const char*, const char*>>{
             {"common/scene.vert", "common/depth.frag", ""},
             {"common/scene.vert", "forward/forward.frag", ""},
             {"common/scene.vert", "tiled/tiled_forward.frag", "0"},
             {"common/scene.vert", "tiled/tiled_forward.frag", "1"},
             {"post/fullscreen.vert", "post/tonemap.frag", ""}}) {
        gl::Defines d;
        if (*def) d.push_back({"TL_TILE_LAYOUT_TEX3D", def});
        gl::Program p(fs, {{GL_VERTEX_SHADER, vs}, {GL_FRAGMENT_SHADER, fs}}, d);
        EXPECT_TRUE(p.build()) << fs << ": " << p.lastError();
    }
}
