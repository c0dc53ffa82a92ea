#include "LabUi.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <imgui.h>

namespace tl::ui {
namespace {

const char* GROUPS[] = {"Renderer", "Scene", "Lights", "Tiling", "Clustered", "Overlay", "Quality"};

void tooltip(const char* text) {
    if (ImGui::IsItemHovered()) {
        ImGui::BeginTooltip();
        ImGui::PushTextWrapPos(ImGui::GetFontSize() * 30);
        ImGui::TextUnformatted(text);
        ImGui::PopTextWrapPos();
        ImGui::EndTooltip();
    }
}

bool fieldWidget(Settings& s, const SettingsField& f) {
    bool changed = false;
    ImGui::PushID(f.key);
    std::visit([&](auto m) {
        using T = std::decay_t<decltype(s.*m)>;
        if constexpr (std::is_same_v<T, std::string>) {
            std::string& v = s.*m;
            if (!f.choices.empty()) {
                if (ImGui::BeginCombo(f.key, v.c_str())) {
                    for (const std::string& c : f.choices)
                        if (ImGui::Selectable(c.c_str(), c == v)) { v = c; changed = true; }
                    ImGui::EndCombo();
                }
            } else {
                ImGui::TextDisabled("%s: %s", f.key, v.c_str());
            }
        } else if constexpr (std::is_same_v<T, bool>) {
            changed = ImGui::Checkbox(f.key, &(s.*m));
        } else if constexpr (std::is_same_v<T, int>) {
            int v = s.*m;
            if (f.max - f.min > 1e7) {   // sliders cannot span the whole int range: type it
                if (ImGui::InputInt(f.key, &v)) { s.*m = int(std::clamp<double>(v, f.min, f.max)); changed = true; }
                return;
            }
            ImGuiSliderFlags fl = ImGuiSliderFlags_AlwaysClamp | (f.logScale ? ImGuiSliderFlags_Logarithmic : 0);
            if (ImGui::SliderInt(f.key, &v, int(f.min), int(f.max), "%d", fl)) { s.*m = v; changed = true; }
        } else {
            float v = s.*m;
            if (ImGui::SliderFloat(f.key, &v, float(f.min), float(std::min(f.max, 100.0)), "%.3f",
                                   ImGuiSliderFlags_AlwaysClamp | ImGuiSliderFlags_Logarithmic)) { s.*m = v; changed = true; }
        }
    }, f.member);
    tooltip(f.help);
    ImGui::PopID();
    return changed;
}

double meanOf(const std::vector<const FrameStats*>& v, double FrameStats::*m, double* p95 = nullptr) {
    std::vector<double> xs;
    for (const FrameStats* s : v) if (!std::isnan(s->*m)) xs.push_back(s->*m);
    if (xs.empty()) { if (p95) *p95 = FrameStats::NA; return FrameStats::NA; }
    double sum = 0;
    for (double x : xs) sum += x;
    if (p95) { std::sort(xs.begin(), xs.end()); *p95 = xs[std::min(xs.size() - 1, size_t(xs.size() * 0.95))]; }
    return sum / double(xs.size());
}

struct Series { const char* name; double FrameStats::*m; ImU32 color; };
const Series SERIES[] = {
    {"gpu frame", &FrameStats::gpuFrameMs, IM_COL32(240, 240, 240, 255)},
    {"cpu frame", &FrameStats::cpuFrameMs, IM_COL32(150, 150, 150, 255)},
    {"shading", &FrameStats::shadingMs, IM_COL32(90, 170, 255, 255)},
    {"depth", &FrameStats::depthPrepassMs, IM_COL32(120, 220, 120, 255)},
    {"cpu tiling", &FrameStats::cpuTilingMs, IM_COL32(255, 170, 60, 255)},
    {"gpu tiling", &FrameStats::gpuTilingMs, IM_COL32(230, 90, 200, 255)},
    {"upload", &FrameStats::uploadMs, IM_COL32(255, 230, 80, 255)},
};

// tilingOnly: the CPU-vs-compute plot (cpu tiling, gpu tiling, upload) on its own scale.
void drawGraph(const std::vector<const FrameStats*>& recent, UiState& st, bool tilingOnly) {
    auto shown = [&](const Series& se) {
        bool tiling = se.m == &FrameStats::cpuTilingMs || se.m == &FrameStats::gpuTilingMs || se.m == &FrameStats::uploadMs;
        return tilingOnly ? tiling : true;
    };
    ImGui::PushID(tilingOnly ? "tiling" : "frame");
    ImVec2 size(ImGui::GetContentRegionAvail().x, tilingOnly ? 110 : 150);
    ImVec2 p0 = ImGui::GetCursorScreenPos();
    ImDrawList* dl = ImGui::GetWindowDrawList();
    dl->AddRectFilled(p0, ImVec2(p0.x + size.x, p0.y + size.y), IM_COL32(20, 20, 24, 255));
    double ymax = 1.0;
    for (const FrameStats* s : recent)
        for (const Series& se : SERIES) if (shown(se) && !std::isnan(s->*se.m)) ymax = std::max(ymax, s->*se.m);
    ymax = std::pow(2.0, std::ceil(std::log2(ymax)));
    float left = 44, bottom = 14;
    ImVec2 a(p0.x + left, p0.y + 4), b(p0.x + size.x - 4, p0.y + size.y - bottom);
    for (int k = 0; k <= 4; ++k) {
        float y = b.y - (b.y - a.y) * k / 4.0f;
        dl->AddLine(ImVec2(a.x, y), ImVec2(b.x, y), IM_COL32(60, 60, 70, 255));
        char buf[32];
        std::snprintf(buf, sizeof buf, ymax >= 100 ? "%.0f" : "%.3g", ymax * k / 4.0);
        dl->AddText(ImVec2(p0.x + 2, y - 7), IM_COL32(170, 170, 170, 255), buf);
    }
    dl->AddText(ImVec2(p0.x + 2, b.y + 1), IM_COL32(170, 170, 170, 255), "ms");
    size_t n = recent.size();
    if (n >= 2) {
        for (const Series& se : SERIES) {
            if (!shown(se)) continue;
            for (size_t i = 1; i < n; ++i) {
                double y0 = recent[i - 1]->*se.m, y1 = recent[i]->*se.m;
                if (std::isnan(y0) || std::isnan(y1)) continue;
                float x0 = a.x + (b.x - a.x) * float(i - 1) / float(n - 1);
                float x1 = a.x + (b.x - a.x) * float(i) / float(n - 1);
                dl->AddLine(ImVec2(x0, b.y - float(y0 / ymax) * (b.y - a.y)), ImVec2(x1, b.y - float(y1 / ymax) * (b.y - a.y)),
                            se.color, 1.5f);
            }
        }
    }
    // Tiler comparison / tiled-auto: mark every switch of the active tiler.
    for (size_t i = 1; i < n; ++i) {
        double a0 = recent[i - 1]->activeTiler, a1 = recent[i]->activeTiler;
        if (std::isnan(a0) || std::isnan(a1) || a0 == a1) continue;
        float x = a.x + (b.x - a.x) * float(i) / float(n - 1);
        dl->AddLine(ImVec2(x, a.y), ImVec2(x, b.y), IM_COL32(255, 80, 80, 220), 2.0f);
        dl->AddText(ImVec2(x + 2, a.y), IM_COL32(255, 80, 80, 255), a1 > 0.5 ? "-> GPU" : "-> CPU");
    }
    ImGui::InvisibleButton("graph", size);
    if (ImGui::IsItemHovered() && n >= 2) {
        float mx = ImGui::GetIO().MousePos.x;
        size_t i = size_t(std::clamp((mx - a.x) / (b.x - a.x), 0.0f, 1.0f) * float(n - 1) + 0.5f);
        dl->AddLine(ImVec2(a.x + (b.x - a.x) * float(i) / float(n - 1), a.y), ImVec2(a.x + (b.x - a.x) * float(i) / float(n - 1), b.y),
                    IM_COL32(255, 255, 255, 80));
        ImGui::BeginTooltip();
        ImGui::Text("frame %llu", (unsigned long long)recent[i]->frame);
        for (const Series& se : SERIES)
            if (shown(se) && !std::isnan(recent[i]->*se.m)) ImGui::TextColored(ImColor(se.color), "%-10s %7.3f ms", se.name, recent[i]->*se.m);
        ImGui::EndTooltip();
    }
    // Legend with mean and p95
    if (ImGui::BeginTable("legend", 3, ImGuiTableFlags_SizingFixedFit)) {
        ImGui::TableSetupColumn("series");
        ImGui::TableSetupColumn("mean ms");
        ImGui::TableSetupColumn("p95 ms");
        ImGui::TableHeadersRow();
        for (const Series& se : SERIES) {
            double p95 = 0, mean = meanOf(recent, se.m, &p95);
            if (std::isnan(mean) || !shown(se)) continue;
            ImGui::TableNextRow();
            ImGui::TableNextColumn(); ImGui::TextColored(ImColor(se.color), "%s", se.name);
            ImGui::TableNextColumn(); ImGui::Text("%.3f", mean);
            ImGui::TableNextColumn(); ImGui::Text("%.3f", p95);
        }
        ImGui::EndTable();
    }
    if (!tilingOnly) {
        ImGui::SliderInt("frames shown", &st.graphFrames, 30, 2000);
        ImGui::SameLine();
        ImGui::Checkbox("pause", &st.pauseGraphs);
    }
    ImGui::PopID();
}

void drawHistogram(const TileSummary& t) {
    if (!t.valid || t.histogram.empty()) { ImGui::TextDisabled("(no tile lists this frame)"); return; }
    int maxv = 1;
    for (int v : t.histogram) maxv = std::max(maxv, v);
    ImVec2 size(ImGui::GetContentRegionAvail().x, 90);
    ImVec2 p0 = ImGui::GetCursorScreenPos();
    ImDrawList* dl = ImGui::GetWindowDrawList();
    dl->AddRectFilled(p0, ImVec2(p0.x + size.x, p0.y + size.y), IM_COL32(20, 20, 24, 255));
    float bw = size.x / float(t.histogram.size());
    for (size_t i = 0; i < t.histogram.size(); ++i) {
        float h = (size.y - 12) * float(t.histogram[i]) / float(maxv);
        dl->AddRectFilled(ImVec2(p0.x + bw * i, p0.y + size.y - 12 - h), ImVec2(p0.x + bw * (i + 1) - 1, p0.y + size.y - 12),
                          IM_COL32(90, 170, 255, 255));
    }
    char buf[64];
    std::snprintf(buf, sizeof buf, "0");
    dl->AddText(ImVec2(p0.x, p0.y + size.y - 12), IM_COL32(170, 170, 170, 255), buf);
    std::snprintf(buf, sizeof buf, "%d lights/tile", int(t.histogram.size()) * t.binWidth);
    dl->AddText(ImVec2(p0.x + size.x - ImGui::CalcTextSize(buf).x, p0.y + size.y - 12), IM_COL32(170, 170, 170, 255), buf);
    ImGui::InvisibleButton("histogram", size);
    if (ImGui::IsItemHovered()) {
        size_t i = size_t(std::clamp((ImGui::GetIO().MousePos.x - p0.x) / bw, 0.0f, float(t.histogram.size() - 1)));
        ImGui::SetTooltip("%d-%d lights: %d tiles", int(i) * t.binWidth, int(i + 1) * t.binWidth - 1, t.histogram[i]);
    }
    ImGui::Text("tiles %d, at the cap %d (%.1f%%), dropping lights %d (%.1f%%)", t.tiles, t.saturated,
                100.0 * t.saturated / std::max(t.tiles, 1), t.overflowed, 100.0 * t.overflowed / std::max(t.tiles, 1));
}

}  // namespace

void drawTileInspector(const UiState& st) {
    ImDrawList* bg = ImGui::GetBackgroundDrawList();
    if (st.pinned.valid) {
        for (const auto& r : st.pinned.lightRects)
            bg->AddRect(ImVec2(r[0], r[1]), ImVec2(r[2], r[3]), IM_COL32(255, 220, 0, 200), 0, 0, 1.5f);
    }
    if (st.hoverTiles && st.hovered.valid && !ImGui::GetIO().WantCaptureMouse) {
        const TileInfo& t = st.hovered;
        ImGui::BeginTooltip();
        ImGui::Text("tile %d (%d, %d)", t.index, t.tx, t.ty);
        ImGui::Text(t.slices.empty() ? "lights %d / depth %d" : "lights %d (all its clusters) / depth %d per cluster", t.count, t.depth);
        if (!t.slices.empty()) ImGui::TextWrapped("slice:lights %s", t.slices.c_str());
        if (t.dropped > 0) ImGui::TextColored(ImVec4(1, 0.4f, 0.3f, 1), "dropped %d", t.dropped);
        std::string ids;
        for (unsigned id : t.firstIds) ids += std::to_string(id) + " ";
        if (!ids.empty()) ImGui::TextWrapped("first ids: %s%s", ids.c_str(), t.count > int(t.firstIds.size()) ? "..." : "");
        ImGui::TextDisabled("click: pin and show its lights");
        ImGui::EndTooltip();
    }
}

bool drawSettingsFields(Settings& s, const char* group) {
    bool changed = false;
    for (const SettingsField& f : settingsFields())
        if (!group || !*group || std::string(group) == f.group) changed |= fieldWidget(s, f);
    return changed;
}

UiRequests drawLabUi(Settings& s, UiState& st, const std::vector<const FrameStats*>& recent,
                     const std::vector<std::string>& cameraNames) {
    UiRequests req;
    ImGui::SetNextWindowPos(ImVec2(10, 10), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowSize(ImVec2(460, 0), ImGuiCond_FirstUseEver);
    ImGui::Begin("tilelab");
    // Widgets leave room for the widest label (the settings keys), whatever the font.
    float labelWidth = 0.0f;
    for (const SettingsField& f : settingsFields()) labelWidth = std::max(labelWidth, ImGui::CalcTextSize(f.key).x);
    ImGui::PushItemWidth(-(labelWidth + ImGui::GetStyle().ItemInnerSpacing.x + ImGui::GetFontSize() * 0.5f));
    if (!st.gpuName.empty()) ImGui::TextDisabled("%s", st.gpuName.c_str());
    double gpuMs = meanOf(recent, &FrameStats::gpuFrameMs), cpuMs = meanOf(recent, &FrameStats::cpuFrameMs);
    ImGui::Text("%.1f FPS (GPU %.2f ms, CPU %.2f ms)", ImGui::GetIO().Framerate, gpuMs, cpuMs);
    if (!recent.empty()) {
        const FrameStats& l = *recent.back();
        if (!std::isnan(l.visibleLights))
            ImGui::Text("visible lights %.0f   per tile: mean %.1f max %.0f", l.visibleLights, l.meanTileLights, l.maxTileLights);
        if (!std::isnan(l.tileMemoryBytes) || !std::isnan(l.uploadBytes))
            ImGui::Text("tile structures %.2f MiB   uploaded %.2f MiB/frame", std::isnan(l.tileMemoryBytes) ? 0.0 : l.tileMemoryBytes / 1048576.0,
                        std::isnan(l.uploadBytes) ? 0.0 : l.uploadBytes / 1048576.0);
        double waitMs = meanOf(recent, &FrameStats::uploadWaitMs);
        if (waitMs >= 0.05)   // the uploads waited for staging slots: the GPU runs 3 frames behind
            ImGui::TextDisabled("uploads waited %.2f ms/frame for the GPU (3 frames behind)", waitMs);
        if (!std::isnan(l.saturatedTiles))
            ImGui::TextColored(l.droppedRefs > 0 ? ImVec4(1, 0.4f, 0.3f, 1) : ImVec4(0.6f, 0.9f, 0.6f, 1),
                               "saturated tiles %.0f   dropped light refs %.0f", l.saturatedTiles, l.droppedRefs);
    }
    if (std::string note = rendererNote(s); !note.empty()) {
        ImGui::PushTextWrapPos(0.0f);
        ImGui::TextColored(ImVec4(0.95f, 0.8f, 0.4f, 1), "%s", note.c_str());
        ImGui::PopTextWrapPos();
    }
    ImGui::Separator();
    for (const char* g : GROUPS) {
        const std::string group = g;
        if (group == "Clustered" && s.renderer != "clustered") continue;   // only its own settings
        if (group == "Clustered") ImGui::SetNextItemOpen(true, ImGuiCond_Once);
        if (ImGui::CollapsingHeader(g, group == "Renderer" || group == "Tiling" ? ImGuiTreeNodeFlags_DefaultOpen : 0)) {
            if (std::string(g) == "Tiling") {
                for (int ts : {8, 16, 32, 64}) {
                    char lbl[16];
                    std::snprintf(lbl, sizeof lbl, "%d px", ts);
                    if (ImGui::RadioButton(lbl, s.tileSize == ts)) s.tileSize = ts;
                    ImGui::SameLine();
                }
                ImGui::NewLine();
            }
            if (std::string(g) == "Scene") {
                for (const char* b : {"atrium", "landscape"}) {
                    if (ImGui::Button(b)) s.scene = b;
                    ImGui::SameLine();
                }
                ImGui::NewLine();
                ImGui::InputText("glTF path", st.scenePath, sizeof st.scenePath);
                ImGui::SameLine();
                if (ImGui::Button("Open")) req.loadScene = true;
                if (ImGui::BeginCombo("camera", s.camera.c_str())) {
                    for (const std::string& c : cameraNames)
                        if (ImGui::Selectable(c.c_str(), c == s.camera)) { s.camera = c; req.resetCamera = true; }
                    ImGui::EndCombo();
                }
                if (ImGui::Button("Reset camera to bookmark")) req.resetCamera = true;
            }
            if (std::string(g) == "Overlay") {
                ImGui::TextColored(ImVec4(0, 0, 0, 1), "\xe2\x96\xa0");  // not all fonts have it; legend text follows
                ImGui::SameLine(); ImGui::TextUnformatted("count: black = 0 lights, dark blue -> yellow = up to the tile depth (unbounded lists: the fullest tile),");
                ImGui::TextColored(ImVec4(1, 0, 1, 1), "magenta = exactly at the cap"); ImGui::SameLine();
                ImGui::TextUnformatted(", white = over the cap (dropped)");
                ImGui::TextColored(ImVec4(1, 0.6f, 0.1f, 1), "saturation: yellow 1 dropped -> red 64+ dropped");
                ImGui::TextColored(ImVec4(0.3f, 0.9f, 0.3f, 1), "waste: share of a tile's listed lights that reach none of its pixels, green 0%% -> red 100%%");
                if (!recent.empty() && !std::isnan(recent.back()->wasteShare))
                    ImGui::Text("wasted list entries: %.1f%% of all", 100.0 * recent.back()->wasteShare);
                ImGui::TextColored(ImVec4(1, 0.3f, 0.1f, 1), "error: pixels off the forward image by > 1/255, yellow -> red = 1..32/255");
                if (!recent.empty() && !std::isnan(recent.back()->errorPixels))
                    ImGui::Text("wrong pixels %.0f, worst %.0f/255, cost %.1f ms (forward render + compare)",
                                recent.back()->errorPixels, recent.back()->errorMax, recent.back()->errorMs);
            }
            if (std::string(g) == "Quality") ImGui::Checkbox("render size follows window", &st.matchWindow);
            drawSettingsFields(s, g);
        }
    }
    if (ImGui::CollapsingHeader("Graphs", ImGuiTreeNodeFlags_DefaultOpen)) {
        bool both = !recent.empty() && !std::isnan(recent.back()->cpuTilingMs) && !std::isnan(recent.back()->gpuTilingMs);
        if (both || s.compareTilers || s.renderer == "tiled-auto") {
            ImGui::TextUnformatted("tiling: CPU binning + upload vs compute culling (ms)");
            drawGraph(recent, st, true);
        }
        drawGraph(recent, st, false);
    }
    if (ImGui::CollapsingHeader("Tiles")) {
        ImGui::Checkbox("hover readout", &st.hoverTiles);
        ImGui::SameLine();
        ImGui::Checkbox("read back GPU lists (stalls)", &st.readBackGpuLists);
        if (st.pinned.valid) {
            ImGui::Text("pinned tile %d (%d, %d): %d lights, %d dropped", st.pinned.index, st.pinned.tx, st.pinned.ty,
                        st.pinned.count, st.pinned.dropped);
            ImGui::SameLine();
            if (ImGui::SmallButton("unpin")) st.pinned.valid = false;
        }
        ImGui::TextUnformatted("lights per tile");
        drawHistogram(st.summary);
    }
    if (ImGui::CollapsingHeader("Export")) {
        ImGui::InputText("folder", st.outFolder, sizeof st.outFolder);
        ImGui::SliderInt("frames", &st.recordFrames, 1, 10000, "%d", ImGuiSliderFlags_Logarithmic);
        ImGui::SameLine();
        if (st.recordingLeft > 0) ImGui::Text("recording... %d left", st.recordingLeft);
        else if (ImGui::Button("Record CSV + JSON")) req.startRecording = true;
        ImGui::InputText("preset", st.presetPath, sizeof st.presetPath);
        if (ImGui::Button("Save preset")) req.savePreset = true;
        ImGui::SameLine();
        if (ImGui::Button("Load preset")) req.loadPreset = true;
        ImGui::InputText("bookmark name", st.bookmarkName, sizeof st.bookmarkName);
        ImGui::SameLine();
        if (ImGui::Button("Save camera")) req.saveBookmark = true;
    }
    ImGui::Separator();
    if (ImGui::Button("Screenshot (F12)")) req.screenshot = true;
    ImGui::SameLine();
    if (ImGui::Button("Screenshot with UI")) req.screenshotUi = true;
    ImGui::SameLine();
    if (ImGui::Button("Reload shaders (F5)")) req.reloadShaders = true;
    if (!st.message.empty())
        ImGui::TextColored(st.messageIsError ? ImVec4(1, 0.4f, 0.3f, 1) : ImVec4(0.6f, 0.9f, 0.6f, 1), "%s", st.message.c_str());
    if (!st.shaderErrors.empty()) {
        ImGui::TextColored(ImVec4(1, 0.4f, 0.3f, 1), "Shader errors (last good program kept):");
        ImGui::TextWrapped("%s", st.shaderErrors.c_str());
    }
    ImGui::PopItemWidth();
    ImGui::End();
    return req;
}

}  // namespace tl::ui
