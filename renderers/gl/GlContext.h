// GlContext: an OpenGL 4.5 core context without a window (EGL), for --headless runs,
// tests, sweeps and GPU benchmarks. The windowed app gets its context from GLFW instead
// (app/Window) and only shares checkGlCapabilities() and installDebugOutput().
//
// Order tried: EGL_EXT_platform_device (NVIDIA and Mesa both expose devices), then
// EGL_MESA_platform_surfaceless. No X server, no GLFW. Rendering goes into our own FBOs.
#pragma once
#include <memory>
#include <string>

#include "Result.h"

namespace tl::gl {

struct ContextInfo {
    std::string platform;   // "EGL device #i (<vendor ext string>)", "EGL surfaceless", "GLFW"
    std::string vendor, renderer, version;
    int major = 0, minor = 0;
    bool debug = false;
};

class HeadlessContext {
public:
    ~HeadlessContext();
    HeadlessContext(const HeadlessContext&) = delete;
    HeadlessContext& operator=(const HeadlessContext&) = delete;

    // debug: request a debug context (KHR_debug output is installed either way).
    // forcePlatform: "" = try device then surfaceless; "device" or "surfaceless" = only that one.
    static Result<std::unique_ptr<HeadlessContext>> create(bool debug, const std::string& forcePlatform = "");
    const ContextInfo& info() const { return mInfo; }

private:
    HeadlessContext() = default;
    void* mDisplay = nullptr;
    void* mContext = nullptr;
    ContextInfo mInfo;
};

// After a context is current: fills version strings, checks for 4.5 core and the
// extensions we rely on. Returns a message naming what was found and what is needed.
Result<ContextInfo> checkGlCapabilities(const std::string& platform);

// Routes KHR_debug messages to the log (stderr); counts errors for tests and the soak.
void installDebugOutput();
int debugErrorCount();   // GL_DEBUG_TYPE_ERROR messages seen so far
void resetDebugErrorCount();

}  // namespace tl::gl
