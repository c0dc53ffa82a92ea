// RunWindowed: the interactive lab. Each frame: events -> UI edits a pending Settings
// copy -> Lab::apply when it differs (errors shown, previous state kept) -> camera
// input -> Lab::frame -> blit the final image -> ImGui on top -> optional screenshots.
#include <algorithm>
#include <chrono>
#include <cstring>
#include <cstdio>
#include <ctime>
#include <memory>

#include <epoxy/gl.h>
#include <GLFW/glfw3.h>
#include <imgui.h>

#include "ClusterBinner.h"

#include <fstream>

#include <nlohmann/json.hpp>

#include "Lab.h"
#include "ScreenBounds.h"
#include "TileGrid.h"
#include "LabUi.h"
#include "Run.h"
#include "Window.h"

namespace tl {
namespace {

std::string timestampedName(const Settings& s, const char* suffix) {
    std::time_t t = std::time(nullptr);
    char buf[64];
    std::strftime(buf, sizeof buf, "%Y%m%d-%H%M%S", std::localtime(&t));
    return std::string("tilelab-") + buf + "-" + s.renderer + "-" + std::to_string(s.lights) + "L-" +
           std::to_string(s.tileSize) + "px" + suffix + ".png";
}

std::vector<uint8_t> readDefaultFramebuffer(int w, int h) {
    std::vector<uint8_t> px(size_t(w) * h * 4), out(px.size());
    glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, px.data());
    size_t row = size_t(w) * 4;
    for (int y = 0; y < h; ++y) std::memcpy(&out[y * row], &px[(h - 1 - y) * row], row);
    for (size_t i = 3; i < out.size(); i += 4) out[i] = 255;
    return out;
}

void cameraInput(GLFWwindow* w, Camera& cam, double dt, const SceneData& scene) {
    ImGuiIO& io = ImGui::GetIO();
    if (!io.WantCaptureMouse) {
        static double lx = 0, ly = 0;
        static bool dragging = false;
        double x, y;
        glfwGetCursorPos(w, &x, &y);
        bool right = glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS;
        bool middle = glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_MIDDLE) == GLFW_PRESS;
        if ((right || middle) && dragging) {
            float dx = float(x - lx) * 0.2f, dy = float(y - ly) * 0.2f;
            if (right) { cam.yawDeg += dx; cam.pitchDeg = std::clamp(cam.pitchDeg - dy, -89.0f, 89.0f); }
            else cam.orbit(cam.position + cam.forward() * 10.0f, dx, -dy);   // orbit a point 10 m ahead
        }
        dragging = right || middle;
        lx = x; ly = y;
    }
    if (!io.WantCaptureKeyboard) {
        float speed = float(dt) * std::max(2.0f, glm::length(scene.bounds.size()) * 0.05f);
        if (glfwGetKey(w, GLFW_KEY_LEFT_SHIFT) == GLFW_PRESS || glfwGetKey(w, GLFW_KEY_RIGHT_SHIFT) == GLFW_PRESS) speed *= 4;
        glm::vec3 f = cam.forward(), r = cam.right();
        if (glfwGetKey(w, GLFW_KEY_W) == GLFW_PRESS) cam.position += f * speed;
        if (glfwGetKey(w, GLFW_KEY_S) == GLFW_PRESS) cam.position -= f * speed;
        if (glfwGetKey(w, GLFW_KEY_D) == GLFW_PRESS) cam.position += r * speed;
        if (glfwGetKey(w, GLFW_KEY_A) == GLFW_PRESS) cam.position -= r * speed;
        if (glfwGetKey(w, GLFW_KEY_E) == GLFW_PRESS) cam.position.y += speed;
        if (glfwGetKey(w, GLFW_KEY_Q) == GLFW_PRESS) cam.position.y -= speed;
    }
}

// Tile under the cursor, the pinned tile's light rectangles, the histogram — from the lists
// of the last frame. GPU tilers read their lists back (a stall) only when asked.
void inspectTiles(GLFWwindow* w, Lab& lab, ui::UiState& ui, int fbw, int fbh) {
    ui.hovered.valid = false;
    ui.summary.valid = false;
    const Settings& st = lab.settings();
    const bool clustered = st.renderer == "clustered";
    bool cpuLists = st.renderer == "tiled-cpu" || (clustered && st.clusterBuilder == "cpu");
    if (!cpuLists && !ui.readBackGpuLists) { ui.pinned.valid = false; return; }
    // clustered: a tile's list here is the union of its clusters' lists (what its pixels may see).
    static binning::TileLists clusterView;
    const binning::ClusterLists* C = clustered ? lab.renderer().clusterLists() : nullptr;
    if (C) {
        const auto& cg = C->grid;
        clusterView.grid = cg.tiles;
        clusterView.depth = C->depth;
        clusterView.policy = C->policy;
        clusterView.visibleLights = C->visibleLights;
        const uint32_t tiles = cg.tiles.tileCount();
        clusterView.offset.assign(tiles, 0);
        clusterView.count.assign(tiles, 0);
        clusterView.dropped.assign(tiles, 0);
        clusterView.indices.clear();
        std::vector<uint32_t> u;
        for (uint32_t t = 0; t < tiles; ++t) {
            u.clear();
            for (uint32_t k = 0; k < cg.slices; ++k) {
                auto l = C->list(cg.index(t, k));
                u.insert(u.end(), l.begin(), l.end());
                clusterView.dropped[t] += C->dropped[cg.index(t, k)];
            }
            std::sort(u.begin(), u.end());
            u.erase(std::unique(u.begin(), u.end()), u.end());
            clusterView.offset[t] = uint32_t(clusterView.indices.size());
            clusterView.count[t] = uint32_t(u.size());
            clusterView.indices.insert(clusterView.indices.end(), u.begin(), u.end());
        }
    }
    const binning::TileLists* L = clustered ? (C ? &clusterView : nullptr) : lab.renderer().tileLists();
    if (!L || L->count.empty()) { ui.pinned.valid = false; return; }
    const auto& g = L->grid;
    // Histogram: 32 bins up to the largest count.
    uint32_t maxc = std::max<uint32_t>(L->maxCount(), 1);
    int bins = 32, bw = int((maxc + bins) / bins);
    ui.summary.histogram.assign(size_t(bins), 0);
    ui.summary.binWidth = bw;
    for (uint32_t c : L->count) ui.summary.histogram[std::min<size_t>(c / bw, size_t(bins - 1))]++;
    ui.summary.tiles = int(g.tileCount());
    ui.summary.saturated = int(L->saturatedTiles());
    ui.summary.overflowed = int(L->overflowedTiles());
    ui.summary.valid = true;

    int winW, winH;
    glfwGetWindowSize(w, &winW, &winH);
    double mx, my;
    glfwGetCursorPos(w, &mx, &my);
    float sx = float(g.width) / float(std::max(winW, 1)), sy = float(g.height) / float(std::max(winH, 1));
    int px = int(mx * sx), py = int(g.height) - 1 - int(my * sy);
    auto fill = [&](ui::TileInfo& t, uint32_t tx, uint32_t ty) {
        t.valid = true;
        t.tx = int(tx); t.ty = int(ty);
        t.index = int(g.index(tx, ty));
        t.count = int(L->count[t.index]);
        t.dropped = int(L->dropped[t.index]);
        t.depth = L->policy == binning::OverflowPolicy::Unbounded ? 0 : int(L->depth);
        auto list = L->list(uint32_t(t.index));
        t.firstIds.assign(list.begin(), list.begin() + std::min<size_t>(16, list.size()));
        t.slices.clear();
        if (C)
            for (uint32_t k = 0; k < C->grid.slices; ++k)
                if ((C->occupancy[uint32_t(t.index)] >> k) & 1u)
                    t.slices += std::to_string(k) + ":" + std::to_string(C->count[C->grid.index(uint32_t(t.index), k)]) +
                                (C->dropped[C->grid.index(uint32_t(t.index), k)] ? "+" + std::to_string(C->dropped[C->grid.index(uint32_t(t.index), k)]) : "") + " ";
    };
    if (px >= 0 && py >= 0 && px < int(g.width) && py < int(g.height)) {
        fill(ui.hovered, uint32_t(px) / g.tileSize, uint32_t(py) / g.tileSize);
        ImGuiIO& io = ImGui::GetIO();
        if (!io.WantCaptureMouse && ImGui::IsMouseClicked(ImGuiMouseButton_Left)) ui.pinned = ui.hovered;
    }
    if (ui.pinned.valid) {
        if (ui.pinned.tx >= int(g.tilesX) || ui.pinned.ty >= int(g.tilesY)) { ui.pinned.valid = false; return; }
        fill(ui.pinned, uint32_t(ui.pinned.tx), uint32_t(ui.pinned.ty));
        ui.pinned.lightRects.clear();
        auto method = binning::parseBoundsMethod(lab.settings().bounds).value_or(binning::BoundsMethod::Sphere);
        auto v = binning::ViewSetup::make(lab.viewMatrix(), lab.projMatrix(), glm::vec2(g.width, g.height));
        auto list = L->list(uint32_t(ui.pinned.index));
        float kx = float(fbw) / float(g.width), ky = float(fbh) / float(g.height);
        float wx = float(winW) / float(std::max(fbw, 1)), wy = float(winH) / float(std::max(fbh, 1));
        for (size_t i = 0; i < list.size() && i < 256; ++i) {
            glm::vec4 r = binning::screenBounds(method, lab.lightsWorld()[list[i]], v);
            if (!(r.x <= r.z && r.y <= r.w)) continue;
            ui.pinned.lightRects.push_back({r.x * kx * wx, (float(g.height) - r.w) * ky * wy, r.z * kx * wx,
                                            (float(g.height) - r.y) * ky * wy});
        }
        // The pinned tile itself, in white.
        glm::vec4 tr = g.tilePixelRect(uint32_t(ui.pinned.tx), uint32_t(ui.pinned.ty));
        ImGui::GetBackgroundDrawList()->AddRect(ImVec2(tr.x * kx * wx, (float(g.height) - tr.w) * ky * wy),
                                                ImVec2(tr.z * kx * wx, (float(g.height) - tr.y) * ky * wy),
                                                IM_COL32(255, 255, 255, 255), 0, 0, 2.0f);
    }
}

std::string writeRecording(Lab& lab, const std::string& folder, size_t first) {
    lab.finishTimings();
    const auto& h = lab.history();
    std::vector<FrameRecord> rows(h.begin() + long(std::min(first, h.size())), h.end());
    std::string base = folder + "/" + timestampedName(lab.settings(), "");
    base = base.substr(0, base.size() - 4);   // drop ".png"
    if (std::string e = writeCsv(base + ".csv", rows); !e.empty()) return e;
    nlohmann::json j;
    j["settings"] = toJson(lab.settings());
    j["gpu"] = (const char*)glGetString(GL_RENDERER);
    j["driver"] = (const char*)glGetString(GL_VERSION);
    j["frames"] = rows.size();
    std::ofstream out(base + ".json");   // (writeCsv made the folder)
    out << j.dump(2);
    if (!out) return "cannot write '" + base + ".json'";
    return "saved " + base + ".csv and .json (" + std::to_string(rows.size()) + " frames)";
}

}  // namespace

int runWindowed(const CliResult& cli) {
#ifdef NDEBUG
    bool debug = cli.run.debugGl;
#else
    bool debug = true;
#endif
    auto wr = Window::create(cli.settings.width, cli.settings.height, debug);
    if (!wr) {
        std::fprintf(stderr, "tilelab: %s\n", wr.error().c_str());
        return 3;
    }
    std::unique_ptr<Window> win(wr.value());
    try {
        Lab lab;
        if (std::string e = lab.apply(cli.settings); !e.empty()) {
            std::fprintf(stderr, "tilelab: %s\n", e.c_str());
            return 2;
        }
        ui::UiState ui;
        ui.gpuName = (const char*)glGetString(GL_RENDERER);
        ui.shaderErrors = lab.shaderErrors();
        Settings pending = lab.settings();
        auto last = std::chrono::steady_clock::now();
        double reloadTimer = 0;
        int frame = 0;
        bool f5Prev = false, f12Prev = false;
        while (!win->shouldClose()) {
            auto now = std::chrono::steady_clock::now();
            double dt = std::chrono::duration<double>(now - last).count();
            last = now;
            win->beginUi();
            win->setVsync(lab.settings().vsync);
            int fbw = 0, fbh = 0;
            win->framebufferSize(fbw, fbh);
            if (ui.matchWindow && fbw >= 16 && fbh >= 16) { pending.width = fbw; pending.height = fbh; }

            std::vector<const FrameStats*> recent;
            const auto& h = lab.history();
            size_t n = std::min(h.size(), size_t(ui.graphFrames));
            static std::vector<const FrameStats*> frozen;
            for (size_t i = h.size() - n; i < h.size(); ++i) recent.push_back(&h[i].stats);
            std::vector<std::string> cams;
            for (const CameraBookmark& b : lab.scene().bookmarks) cams.push_back(b.name);
            ui::UiRequests req = ui::drawLabUi(pending, ui, ui.pauseGraphs && !frozen.empty() ? frozen : recent, cams);
            if (!ui.pauseGraphs) frozen = recent;

            if (req.loadScene) pending.scene = ui.scenePath;
            if (req.savePreset) {
                const std::string dirErr = makeParentDirs(ui.presetPath);
                std::ofstream out;
                if (dirErr.empty()) {
                    out.open(ui.presetPath);
                    out << toJson(lab.settings()).dump(2) << "\n";
                }
                ui.messageIsError = !dirErr.empty() || !out;
                ui.message = !dirErr.empty() ? dirErr
                           : out ? std::string("saved preset ") + ui.presetPath : std::string("cannot write '") + ui.presetPath + "'";
            }
            if (req.loadPreset) {
                Settings p = pending;
                std::string e = loadSettingsFile(ui.presetPath, p);
                ui.messageIsError = !e.empty();
                ui.message = e.empty() ? std::string("loaded preset ") + ui.presetPath : e;
                if (e.empty()) { ui.matchWindow = false; pending = p; }
            }
            if (req.saveBookmark) {
                lab.saveBookmark(ui.bookmarkName);
                ui.message = std::string("saved camera bookmark '") + ui.bookmarkName + "'";
                ui.messageIsError = false;
            }
            static size_t recordStart = 0;
            if (req.startRecording) { recordStart = lab.history().size(); ui.recordingLeft = ui.recordFrames; }
            if (req.resetCamera) {
                if (const CameraBookmark* b = lab.scene().bookmark(pending.camera)) lab.camera().setBookmark(*b);
            }
            if (pending != lab.settings()) {
                std::string e = lab.apply(pending);
                if (!e.empty()) { ui.message = e; ui.messageIsError = true; }
                pending = lab.settings();   // what was refused snaps back
                ui.shaderErrors = lab.shaderErrors();
            }
            bool f5 = glfwGetKey(win->handle(), GLFW_KEY_F5) == GLFW_PRESS;
            reloadTimer += dt;
            if (req.reloadShaders || (f5 && !f5Prev)) ui.shaderErrors = lab.reloadShaders(true);
            else if (reloadTimer > 0.5) { reloadTimer = 0; ui.shaderErrors = lab.reloadShaders(false); }
            f5Prev = f5;

            cameraInput(win->handle(), lab.camera(), dt, lab.scene());
            lab.frame(dt);
            if (ui.recordingLeft > 0 && --ui.recordingLeft == 0) {
                std::string m = writeRecording(lab, ui.outFolder, recordStart);
                ui.messageIsError = m.rfind("saved", 0) != 0;
                ui.message = m;
            }
            inspectTiles(win->handle(), lab, ui, fbw, fbh);
            ui::drawTileInspector(ui);

            // Final image, scaled to the window.
            glBindFramebuffer(GL_FRAMEBUFFER, 0);
            glViewport(0, 0, fbw, fbh);
            glClearColor(0, 0, 0, 1);
            glClear(GL_COLOR_BUFFER_BIT);
            glBlitNamedFramebuffer(lab.targets().ldrFbo(), 0, 0, 0, lab.targets().width(), lab.targets().height(), 0, 0, fbw,
                                   fbh, GL_COLOR_BUFFER_BIT, GL_LINEAR);
            bool f12 = glfwGetKey(win->handle(), GLFW_KEY_F12) == GLFW_PRESS;
            if (req.screenshot || (f12 && !f12Prev)) {
                std::string name = std::string(ui.outFolder) + "/" + timestampedName(lab.settings(), "");
                auto px = lab.targets().readLdr();
                std::string e = writePng(name, lab.targets().width(), lab.targets().height(), px);
                ui.message = e.empty() ? "saved " + name : e;
                ui.messageIsError = !e.empty();
            }
            f12Prev = f12;
            win->endUi();
            if (req.screenshotUi) {
                std::string name = std::string(ui.outFolder) + "/" + timestampedName(lab.settings(), "-ui");
                std::string e = writePng(name, fbw, fbh, readDefaultFramebuffer(fbw, fbh));
                ui.message = e.empty() ? "saved " + name : e;
                ui.messageIsError = !e.empty();
            }
            ++frame;
            if (cli.settings.frames > 0 && frame >= cli.settings.frames) {
                if (!cli.run.screenshotUi.empty()) {
                    std::string e = writePng(cli.run.screenshotUi, fbw, fbh, readDefaultFramebuffer(fbw, fbh));
                    if (!e.empty()) std::fprintf(stderr, "tilelab: %s\n", e.c_str());
                }
                win->swap();
                break;
            }
            win->swap();
        }
        if (std::string e = writeOutputs(lab, cli.run); !e.empty()) {
            std::fprintf(stderr, "tilelab: %s\n", e.c_str());
            return 2;
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "tilelab: %s\n", e.what());
        return 1;
    }
    return 0;
}

}  // namespace tl
