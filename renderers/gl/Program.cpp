#include "Program.h"

#include <cstdio>
#include <cstring>
#include <algorithm>

#include "GlUtil.h"

namespace tl::gl {

Program::Program(std::string name, std::vector<StageFile> stages, Defines defines)
    : mName(std::move(name)), mStages(std::move(stages)), mDefines(std::move(defines)) {}

Program::~Program() {
    if (mProgram) glDeleteProgram(mProgram);
}

Program::Program(Program&& o) noexcept { *this = std::move(o); }

Program& Program::operator=(Program&& o) noexcept {
    if (this == &o) return *this;
    if (mProgram) glDeleteProgram(mProgram);
    mName = std::move(o.mName);
    mStages = std::move(o.mStages);
    mDefines = std::move(o.mDefines);
    mProgram = std::exchange(o.mProgram, 0);
    mError = std::move(o.mError);
    mFiles = std::move(o.mFiles);
    mStamps = std::move(o.mStamps);
    return *this;
}

bool Program::build() {
    std::vector<GLuint> shaders;
    std::vector<std::filesystem::path> files;
    std::vector<std::filesystem::file_time_type> stamps;
    std::string err;
    auto cleanup = [&] { for (GLuint s : shaders) glDeleteShader(s); };
    for (const StageFile& sf : mStages) {
        auto src = loadShaderSource(sf.file, mDefines);
        if (!src) { err = src.error(); break; }
        files.insert(files.end(), src->files.begin(), src->files.end());
        stamps.insert(stamps.end(), src->stamps.begin(), src->stamps.end());
        GLuint sh = glCreateShader(sf.stage);
        shaders.push_back(sh);
        const char* text = src->text.c_str();
        glShaderSource(sh, 1, &text, nullptr);
        glCompileShader(sh);
        GLint ok = 0;
        glGetShaderiv(sh, GL_COMPILE_STATUS, &ok);
        if (!ok) {
            GLint len = 0;
            glGetShaderiv(sh, GL_INFO_LOG_LENGTH, &len);
            std::string log(size_t(std::max(len, 1)), '\0');
            glGetShaderInfoLog(sh, len, nullptr, log.data());
            log.resize(std::strlen(log.c_str()));
            err = mapLog(log, src.value());
            if (err.empty()) err = sf.file.string() + ": compile failed (no log)";
            break;
        }
    }
    if (err.empty()) {
        GLuint prog = glCreateProgram();
        for (GLuint s : shaders) glAttachShader(prog, s);
        glLinkProgram(prog);
        GLint ok = 0;
        glGetProgramiv(prog, GL_LINK_STATUS, &ok);
        if (!ok) {
            GLint len = 0;
            glGetProgramiv(prog, GL_INFO_LOG_LENGTH, &len);
            std::string log(size_t(std::max(len, 1)), '\0');
            glGetProgramInfoLog(prog, len, nullptr, log.data());
            err = mName + ": link failed: " + std::string(log.c_str());
            glDeleteProgram(prog);
        } else {
            if (mProgram) glDeleteProgram(mProgram);
            mProgram = prog;
            label(GL_PROGRAM, prog, mName);
        }
    }
    cleanup();
    // Remember the files even on failure so fixing the file triggers a rebuild.
    if (!files.empty()) { mFiles = files; mStamps = stamps; }
    if (!err.empty()) {
        mError = err.back() == '\n' ? err : err + "\n";   // (renderers join their programs' errors)
        std::fprintf(stderr, "[shader] %s: %s%s", mName.c_str(), err.c_str(), err.back() == '\n' ? "" : "\n");
        if (mFiles.empty())
            for (const StageFile& sf : mStages) { mFiles.push_back(shaderRoot() / sf.file); mStamps.push_back({}); }
        return false;
    }
    mError.clear();
    return true;
}

bool Program::changedOnDisk() const {
    std::error_code ec;
    for (size_t i = 0; i < mFiles.size(); ++i) {
        auto t = std::filesystem::last_write_time(mFiles[i], ec);
        if (!ec && t != mStamps[i]) return true;
    }
    return false;
}

bool Program::reloadIfChanged() {
    if (!changedOnDisk()) return false;
    build();
    return true;
}

}  // namespace tl::gl
