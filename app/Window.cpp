#include "Window.h"

#include <cstdio>

#include <epoxy/gl.h>
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include "GlContext.h"

namespace tl {

static void glfwError(int code, const char* msg) { std::fprintf(stderr, "[glfw %d] %s\n", code, msg); }

Result<Window*> Window::create(int width, int height, bool debug) {
    glfwSetErrorCallback(glfwError);
    if (!glfwInit()) return makeError("cannot open a window (GLFW init failed: no display?). Use --headless to render without one");
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 4);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 5);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    glfwWindowHint(GLFW_OPENGL_DEBUG_CONTEXT, debug ? GLFW_TRUE : GLFW_FALSE);
    glfwWindowHint(GLFW_SRGB_CAPABLE, GLFW_FALSE);
    GLFWwindow* w = glfwCreateWindow(width, height, "tilelab", nullptr, nullptr);
    if (!w) {
        glfwTerminate();
        return makeError("cannot create an OpenGL 4.5 core window: the driver offers no 4.5 core context");
    }
    glfwMakeContextCurrent(w);
    auto caps = gl::checkGlCapabilities("GLFW");
    if (!caps) {
        glfwDestroyWindow(w);
        glfwTerminate();
        return makeError(caps.error());
    }
    gl::installDebugOutput();
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = "tilelab-imgui.ini";
    ImGui::StyleColorsDark();
    ImGui_ImplGlfw_InitForOpenGL(w, true);
    ImGui_ImplOpenGL3_Init("#version 450 core");
    Window* win = new Window();
    win->mWindow = w;
    return win;
}

Window::~Window() {
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
    if (mWindow) glfwDestroyWindow(mWindow);
    glfwTerminate();
}

bool Window::shouldClose() const { return glfwWindowShouldClose(mWindow); }

void Window::setVsync(bool on) {
    if (mVsync == int(on)) return;
    glfwSwapInterval(on ? 1 : 0);
    mVsync = on;
}

void Window::framebufferSize(int& w, int& h) const { glfwGetFramebufferSize(mWindow, &w, &h); }

void Window::beginUi() {
    glfwPollEvents();
    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
}

void Window::endUi() {
    ImGui::Render();
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
}

void Window::swap() { glfwSwapBuffers(mWindow); }

}  // namespace tl
