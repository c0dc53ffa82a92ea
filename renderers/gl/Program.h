// Program: a linked GL program built from shader files through ShaderLoader.
// reload() rebuilds when any file it read changed (or when forced); a failed compile
// or link keeps the last good program and exposes the mapped log (file:line: message)
// for the console and the UI.
#pragma once
#include <epoxy/gl.h>

#include <filesystem>
#include <string>
#include <vector>

#include "ShaderLoader.h"

namespace tl::gl {

struct StageFile {
    GLenum stage;                 // GL_VERTEX_SHADER, GL_FRAGMENT_SHADER, GL_COMPUTE_SHADER
    std::filesystem::path file;   // relative to shaderRoot()
};

class Program {
public:
    Program() = default;
    Program(std::string name, std::vector<StageFile> stages, Defines defines = {});
    ~Program();
    Program(Program&&) noexcept;
    Program& operator=(Program&&) noexcept;
    Program(const Program&) = delete;
    Program& operator=(const Program&) = delete;

    bool build();                   // returns true on success; on failure keeps the old program
    bool reloadIfChanged();         // true if it rebuilt (successfully or not)
    bool changedOnDisk() const;

    GLuint id() const { return mProgram; }
    bool valid() const { return mProgram != 0; }
    const std::string& lastError() const { return mError; }   // empty after a good build
    const std::string& name() const { return mName; }
    void use() const { glUseProgram(mProgram); }

private:
    std::string mName;
    std::vector<StageFile> mStages;
    Defines mDefines;
    GLuint mProgram = 0;
    std::string mError;
    std::vector<std::filesystem::path> mFiles;
    std::vector<std::filesystem::file_time_type> mStamps;
};

}  // namespace tl::gl
