#include "GlContext.h"

#include <epoxy/egl.h>
#include <epoxy/gl.h>

#include <atomic>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

namespace tl::gl {
namespace {

std::atomic<int> gDebugErrors{0};

bool hasExt(const char* list, const char* name) {
    if (!list) return false;
    size_t n = std::strlen(name);
    for (const char* p = list; (p = std::strstr(p, name)); p += n)
        if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
    return false;
}

const char* eglErrorName(EGLint e) {
    switch (e) {
        case EGL_SUCCESS: return "EGL_SUCCESS";
        case EGL_NOT_INITIALIZED: return "EGL_NOT_INITIALIZED";
        case EGL_BAD_ALLOC: return "EGL_BAD_ALLOC";
        case EGL_BAD_CONFIG: return "EGL_BAD_CONFIG";
        case EGL_BAD_CONTEXT: return "EGL_BAD_CONTEXT";
        case EGL_BAD_DISPLAY: return "EGL_BAD_DISPLAY";
        case EGL_BAD_MATCH: return "EGL_BAD_MATCH";
        case EGL_BAD_PARAMETER: return "EGL_BAD_PARAMETER";
        case EGL_BAD_ATTRIBUTE: return "EGL_BAD_ATTRIBUTE";
        default: return "EGL error";
    }
}

void GLAPIENTRY debugCallback(GLenum source, GLenum type, GLuint id, GLenum severity, GLsizei,
                              const GLchar* message, const void*) {
    if (severity == GL_DEBUG_SEVERITY_NOTIFICATION) return;
    if (type == GL_DEBUG_TYPE_PUSH_GROUP || type == GL_DEBUG_TYPE_POP_GROUP) return;
    const char* t = type == GL_DEBUG_TYPE_ERROR ? "error"
                    : type == GL_DEBUG_TYPE_PERFORMANCE ? "performance"
                    : type == GL_DEBUG_TYPE_DEPRECATED_BEHAVIOR ? "deprecated"
                    : type == GL_DEBUG_TYPE_UNDEFINED_BEHAVIOR ? "undefined" : "other";
    if (type == GL_DEBUG_TYPE_ERROR) ++gDebugErrors;
    std::fprintf(stderr, "[gl %s #%u] %s\n", t, id, message);
}

// Tries one EGL display; on success leaves a current 4.5 core context.
bool tryDisplay(EGLDisplay dpy, bool debug, std::string& why, void*& outCtx) {
    EGLint maj = 0, min = 0;
    if (!eglInitialize(dpy, &maj, &min)) { why = std::string("eglInitialize: ") + eglErrorName(eglGetError()); return false; }
    const char* exts = eglQueryString(dpy, EGL_EXTENSIONS);
    if (!hasExt(exts, "EGL_KHR_surfaceless_context") && !(maj > 1 || min >= 5)) {
        why = "no EGL_KHR_surfaceless_context";
        eglTerminate(dpy);
        return false;
    }
    if (!eglBindAPI(EGL_OPENGL_API)) { why = "eglBindAPI(EGL_OPENGL_API) failed: desktop OpenGL not offered"; eglTerminate(dpy); return false; }
    const EGLint cfgAttr[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_NONE};
    EGLConfig cfg = nullptr;
    EGLint n = 0;
    if (!eglChooseConfig(dpy, cfgAttr, &cfg, 1, &n) || n < 1) {
        // Surfaceless-only drivers may offer configs without PBUFFER_BIT; configless works too.
        cfg = EGL_NO_CONFIG_KHR;
    }
    const EGLint ctxAttr[] = {EGL_CONTEXT_MAJOR_VERSION, 4, EGL_CONTEXT_MINOR_VERSION, 5,
                              EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                              EGL_CONTEXT_OPENGL_DEBUG, debug ? EGL_TRUE : EGL_FALSE, EGL_NONE};
    EGLContext ctx = eglCreateContext(dpy, cfg, EGL_NO_CONTEXT, ctxAttr);
    if (ctx == EGL_NO_CONTEXT) {
        why = std::string("no OpenGL 4.5 core context (eglCreateContext: ") + eglErrorName(eglGetError()) + ")";
        eglTerminate(dpy);
        return false;
    }
    if (!eglMakeCurrent(dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx)) {
        why = std::string("eglMakeCurrent: ") + eglErrorName(eglGetError());
        eglDestroyContext(dpy, ctx);
        eglTerminate(dpy);
        return false;
    }
    outCtx = ctx;
    return true;
}

}  // namespace

int debugErrorCount() { return gDebugErrors.load(); }
void resetDebugErrorCount() { gDebugErrors = 0; }

void installDebugOutput() {
    if (!epoxy_has_gl_extension("GL_KHR_debug") && epoxy_gl_version() < 43) return;
    glEnable(GL_DEBUG_OUTPUT);
    glEnable(GL_DEBUG_OUTPUT_SYNCHRONOUS);
    glDebugMessageCallback(debugCallback, nullptr);
    glDebugMessageControl(GL_DONT_CARE, GL_DONT_CARE, GL_DEBUG_SEVERITY_NOTIFICATION, 0, nullptr, GL_FALSE);
}

Result<ContextInfo> checkGlCapabilities(const std::string& platform) {
    ContextInfo info;
    info.platform = platform;
    auto str = [](GLenum e) { const GLubyte* s = glGetString(e); return s ? std::string((const char*)s) : std::string("?"); };
    info.vendor = str(GL_VENDOR);
    info.renderer = str(GL_RENDERER);
    info.version = str(GL_VERSION);
    int v = epoxy_gl_version();
    info.major = v / 10;
    info.minor = v % 10;
    GLint flags = 0, profile = 0;
    glGetIntegerv(GL_CONTEXT_FLAGS, &flags);
    glGetIntegerv(GL_CONTEXT_PROFILE_MASK, &profile);
    info.debug = (flags & GL_CONTEXT_FLAG_DEBUG_BIT) != 0;
    if (v < 45)
        return makeError("OpenGL 4.5 core is needed, found OpenGL " + info.version + " (" + info.renderer + ", " +
                         info.vendor + ") via " + platform);
    if (!(profile & GL_CONTEXT_CORE_PROFILE_BIT))
        return makeError("OpenGL 4.5 core profile is needed, got a compatibility context: " + info.version);
    return info;
}

HeadlessContext::~HeadlessContext() {
    if (mDisplay) {
        eglMakeCurrent((EGLDisplay)mDisplay, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
        if (mContext) eglDestroyContext((EGLDisplay)mDisplay, (EGLContext)mContext);
        eglTerminate((EGLDisplay)mDisplay);
    }
}

Result<std::unique_ptr<HeadlessContext>> HeadlessContext::create(bool debug, const std::string& forcePlatform) {
    std::vector<std::string> tried;
    const char* clientExts = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    auto getPlatformDisplay = (PFNEGLGETPLATFORMDISPLAYEXTPROC)eglGetProcAddress("eglGetPlatformDisplayEXT");
    std::unique_ptr<HeadlessContext> self(new HeadlessContext());

    auto finish = [&](EGLDisplay dpy, void* ctx, const std::string& platform) -> Result<std::unique_ptr<HeadlessContext>> {
        self->mDisplay = dpy;
        self->mContext = ctx;
        auto caps = checkGlCapabilities(platform);
        if (!caps) return makeError(caps.error());
        self->mInfo = caps.value();
        installDebugOutput();
        return std::move(self);
    };

    bool tryDevice = forcePlatform.empty() || forcePlatform == "device";
    bool trySurfaceless = forcePlatform.empty() || forcePlatform == "surfaceless";
    if (tryDevice) {
        auto queryDevices = (PFNEGLQUERYDEVICESEXTPROC)eglGetProcAddress("eglQueryDevicesEXT");
        auto queryDeviceString = (PFNEGLQUERYDEVICESTRINGEXTPROC)eglGetProcAddress("eglQueryDeviceStringEXT");
        if (!hasExt(clientExts, "EGL_EXT_platform_device") || !queryDevices || !getPlatformDisplay) {
            tried.push_back("EGL_EXT_platform_device: not offered");
        } else {
            EGLDeviceEXT devices[16];
            EGLint count = 0;
            queryDevices(16, devices, &count);
            if (count == 0) tried.push_back("EGL_EXT_platform_device: no devices");
            for (EGLint i = 0; i < count; ++i) {
                EGLDisplay dpy = getPlatformDisplay(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr);
                const char* devExts = queryDeviceString ? queryDeviceString(devices[i], EGL_EXTENSIONS) : nullptr;
                std::string name = "EGL device #" + std::to_string(i) + (devExts ? std::string(" [") + devExts + "]" : "");
                std::string why;
                void* ctx = nullptr;
                if (dpy != EGL_NO_DISPLAY && tryDisplay(dpy, debug, why, ctx)) {
                    auto r = finish(dpy, ctx, "EGL device #" + std::to_string(i));
                    if (r) return r;
                    why = r.error();
                    self.reset(new HeadlessContext());
                }
                tried.push_back(name + ": " + (dpy == EGL_NO_DISPLAY ? "no display" : why));
            }
        }
    }
    if (trySurfaceless) {
        if (!hasExt(clientExts, "EGL_MESA_platform_surfaceless") || !getPlatformDisplay) {
            tried.push_back("EGL_MESA_platform_surfaceless: not offered");
        } else {
            EGLDisplay dpy = getPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
            std::string why;
            void* ctx = nullptr;
            if (dpy != EGL_NO_DISPLAY && tryDisplay(dpy, debug, why, ctx)) {
                auto r = finish(dpy, ctx, "EGL surfaceless");
                if (r) return r;
                why = r.error();
            }
            tried.push_back("EGL_MESA_platform_surfaceless: " + (dpy == EGL_NO_DISPLAY ? std::string("no display") : why));
        }
    }
    std::string msg = "no headless OpenGL 4.5 core context could be created; tried: ";
    for (size_t i = 0; i < tried.size(); ++i) msg += (i ? "; " : "") + tried[i];
    return makeError(msg);
}

}  // namespace tl::gl
