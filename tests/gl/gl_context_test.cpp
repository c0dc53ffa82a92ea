// Context creation in both headless paths, and the capability report.
#include <gtest/gtest.h>

#include <epoxy/gl.h>

#include "GlContext.h"

using namespace tl;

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
}

TEST(GlContext, SurfacelessPlatformGives45Core) {
    auto r = gl::HeadlessContext::create(false, "surfaceless");
    ASSERT_TRUE(r.ok()) << r.error();
    EXPECT_EQ(r.value()->info().platform, "EGL surfaceless");
    EXPECT_GE(r.value()->info().major * 10 + r.value()->info().minor, 45);
}
