// Window: GLFW window with an OpenGL 4.5 core context (debug context in debug builds),
// vsync, resize, and Dear ImGui (GLFW + OpenGL3 backends) on top.
#pragma once
#include <string>

#include "Result.h"

struct GLFWwindow;

namespace tl {

class Window {
public:
    ~Window();
    static Result<Window*> create(int width, int height, bool debug);
    GLFWwindow* handle() const { return mWindow; }
    bool shouldClose() const;
    void setVsync(bool on);
    void framebufferSize(int& w, int& h) const;
    void beginUi();       // poll events + ImGui new frame
    void endUi();         // ImGui render into the default framebuffer
    void swap();

private:
    Window() = default;
    GLFWwindow* mWindow = nullptr;
    int mVsync = -1;
};

}  // namespace tl
