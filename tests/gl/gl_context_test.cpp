// Context creation in both headless paths, and the capability report.
#include <gtest/gtest.h>

#include <epoxy/gl.h>

#include <cstring>
#include <iterator>
#include <memory>
#include <vector>

#include "GlContext.h"
#include "GlTestEnv.h"
#include "GlUtil.h"

using namespace tl;

namespace {
// These tests make their own contexts. Under ASan they are kept until the process exits: the
// leak check runs after the last test (GlTestEnv.h), and a context destroyed before it would
// have let eglTerminate unload Mesa's driver, whose globals' blocks then read as leaks from an
// unknown module (llvmpipe on a 2-core AMD VM without AVX-512: 128 bytes, every run).
void keepUntilExit(std::unique_ptr<gl::HeadlessContext> ctx) {
#ifdef TL_TEST_ASAN
    static std::vector<std::unique_ptr<gl::HeadlessContext>> kept;
    kept.push_back(std::move(ctx));
#else
    ctx.reset();
#endif
}
}  // namespace

TEST(GlContext, DevicePlatformGives45Core) {
    auto r = gl::HeadlessContext::create(true, "device");
    ASSERT_TRUE(r.ok()) << r.error();
    EXPECT_GE(r.value()->info().major * 10 + r.value()->info().minor, 45);
    EXPECT_NE(r.value()->info().platform.find("EGL device"), std::string::npos);
    GLint profile = 0;
    glGetIntegerv(GL_CONTEXT_PROFILE_MASK, &profile);
    EXPECT_TRUE(profile & GL_CONTEXT_CORE_PROFILE_BIT);
    GLint maxCompute = 0;
    glGetIntegeri_v(GL_MAX_COMPUTE_WORK_GROUP_COUNT, 0, &maxCompute);
    EXPECT_GT(maxCompute, 0) << "compute shaders are needed by the GPU tilers";
    keepUntilExit(std::move(r.value()));
}

TEST(GlContext, SurfacelessPlatformGives45Core) {
    auto r = gl::HeadlessContext::create(false, "surfaceless");
    ASSERT_TRUE(r.ok()) << r.error();
    EXPECT_EQ(r.value()->info().platform, "EGL surfaceless");
    EXPECT_GE(r.value()->info().major * 10 + r.value()->info().minor, 45);
    keepUntilExit(std::move(r.value()));
}

// Streamed uploads (gl::DynamicBuffer through its gl::UploadRing): every frame's contents arrive
// whole, in order, across more frames than the ring has slots, while the sizes grow and shrink
// (a slot re-created larger, a device buffer re-created, a shorter upload after a longer one).
TEST(GlUpload, DynamicBufferDeliversEveryFrameThroughTheRing) {
    test::glContext();
    gl::DynamicBuffer buf("test: streamed buffer");
    const size_t sizes[] = {64, 4096, 300000, 17, 1 << 20, 100, 250000, 8, 2 << 20, 4096, 12};
    for (int frame = 0; frame < 3 * int(std::size(sizes)); ++frame) {
        const size_t n = sizes[frame % std::size(sizes)];
        std::vector<uint32_t> words(n);
        for (size_t i = 0; i < n; ++i) words[i] = uint32_t(frame) * 2654435761u + uint32_t(i);
        if (frame % 2) {
            ASSERT_EQ(buf.upload(words.data(), n * 4), n * 4);
        } else {   // the two-step form: write the staging memory, then commit
            std::memcpy(buf.map(n * 4), words.data(), n * 4);
            ASSERT_EQ(buf.commit(n * 4), n * 4);
        }
        EXPECT_GE(buf.waitMs(), 0.0);
        std::vector<uint32_t> back(n);
        glGetNamedBufferSubData(buf.id(), 0, GLsizeiptr(n * 4), back.data());
        ASSERT_EQ(back, words) << "frame " << frame << ", " << n << " words";
    }
    EXPECT_EQ(glGetError(), GLenum(GL_NO_ERROR));
}

// The ring never hands out a slot the GPU may still read: a slot written, read by a copy and
// fenced is waited for before it is written again (SLOTS frames later), so every frame's copy
// sees its own bytes even when none of them is read back until the end. (llvmpipe runs a buffer
// copy when it is issued, so there this holds even without the wait; on a GPU, which runs the
// copies later, it tests the fences: gpurun/gl_tests in scripts/gpu-session.sh.)
TEST(GlUpload, RingSlotsAreNotOverwrittenWhileInFlight) {
    test::glContext();
    gl::UploadRing ring("test: ring");
    const int frames = 4 * gl::UploadRing::SLOTS + 1;
    const size_t n = 1 << 16;
    std::vector<gl::Buffer> dst;
    for (int f = 0; f < frames; ++f) {
        dst.push_back(gl::makeBuffer("test: frame copy", n * 4, nullptr, 0));
        auto* p = static_cast<uint32_t*>(ring.begin(n * 4));
        ASSERT_NE(p, nullptr);
        for (size_t i = 0; i < n; ++i) p[i] = uint32_t(f) << 20 | uint32_t(i);
        glCopyNamedBufferSubData(ring.buffer(), dst.back().id(), 0, 0, GLsizeiptr(n * 4));
        ring.end();
    }
    for (int f = 0; f < frames; ++f) {
        std::vector<uint32_t> back(n);
        glGetNamedBufferSubData(dst[f].id(), 0, GLsizeiptr(n * 4), back.data());
        for (size_t i = 0; i < n; i += 997) ASSERT_EQ(back[i], uint32_t(f) << 20 | uint32_t(i)) << "frame " << f;
    }
}
