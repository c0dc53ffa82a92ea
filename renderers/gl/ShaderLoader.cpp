#include "ShaderLoader.h"

#include <fstream>
#include <regex>
#include <sstream>
#include <unistd.h>

namespace tl::gl {
namespace fs = std::filesystem;

namespace {

fs::path gRootOverride;

bool readFile(const fs::path& p, std::string& out) {
    std::error_code ec;
    if (!fs::is_regular_file(p, ec)) return false;
    std::ifstream in(p, std::ios::binary);
    if (!in) return false;
    std::ostringstream ss;
    ss << in.rdbuf();
    out = ss.str();
    return true;
}

fs::path exeDir() {
    char buf[4096];
    ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
    if (n <= 0) return {};
    buf[n] = 0;
    return fs::path(buf).parent_path();
}

struct Expander {
    ShaderSource& src;
    std::vector<fs::path> stack;
    std::string error;

    int fileIndex(const fs::path& p) {
        for (size_t i = 0; i < src.files.size(); ++i)
            if (src.files[i] == p) return int(i);
        return -1;
    }

    std::string includeText;   // the #include's path as written (for its error)
    bool expand(const fs::path& file, std::string& out, const fs::path& includedFrom, int fromLine) {
        fs::path canon = fs::weakly_canonical(file);
        for (const fs::path& s : stack)
            if (s == canon) { error = includedFrom.string() + ":" + std::to_string(fromLine) + ": #include cycle through '" + file.string() + "'"; return false; }
        if (fileIndex(canon) >= 0) return true;  // once per program (headers are guarded too)
        std::string text;
        if (!readFile(canon, text)) {
            error = includedFrom.empty() ? "cannot read shader '" + file.string() + "'"
                                         : includedFrom.string() + ":" + std::to_string(fromLine) +
                                               ": cannot find #include '" + includeText + "'";
            return false;
        }
        int idx = int(src.files.size());
        src.files.push_back(canon);
        std::error_code ec;
        src.stamps.push_back(fs::last_write_time(canon, ec));
        stack.push_back(canon);
        std::istringstream in(text);
        std::string line;
        int lineNo = 0;
        out += "#line 1 " + std::to_string(idx) + "\n";
        // Only "quoted" includes are ours; <system> ones appear in C++-only blocks
        // (#ifdef __cplusplus) that the GLSL preprocessor skips, so they pass through.
        static const std::regex inc(R"re(^\s*#\s*include\s*"([^"]+)")re");
        while (std::getline(in, line)) {
            ++lineNo;
            std::smatch m;
            if (line.find("#include") != std::string::npos && std::regex_search(line, m, inc)) {
                fs::path rel = m[1].str();
                includeText = m[1].str();
                fs::path cand = canon.parent_path() / rel;
                if (!fs::exists(cand)) cand = shaderRoot() / rel;
                if (!fs::exists(cand)) cand = shaderRoot() / "shared" / rel;
                if (!fs::exists(cand)) cand = shaderRoot() / "common" / rel;
                if (!fs::exists(cand)) cand = shaderRoot() / "tiled" / rel;
                if (!expand(cand, out, canon, lineNo)) return false;
                out += "#line " + std::to_string(lineNo + 1) + " " + std::to_string(idx) + "\n";
            } else {
                out += line;
                out += '\n';
            }
        }
        stack.pop_back();
        return true;
    }
};

}  // namespace

void setShaderRoot(const fs::path& root) { gRootOverride = root; }

fs::path shaderRoot() {
    if (!gRootOverride.empty()) return gRootOverride;
    if (const char* env = std::getenv("TILELAB_SHADER_DIR"); env && *env) return env;
    std::error_code ec;
    fs::path exe = exeDir();
    for (const fs::path& c : {exe / "../share/tilelab/shaders", exe / "shaders", exe / "../shaders", exe / "../../shaders"})
        if (fs::exists(c / "shared/gpu_shared.h", ec)) return fs::weakly_canonical(c);
#ifdef TILELAB_SOURCE_SHADER_DIR
    return TILELAB_SOURCE_SHADER_DIR;
#else
    return "shaders";
#endif
}

Result<ShaderSource> loadShaderSource(const fs::path& file, const Defines& defines) {
    ShaderSource src;
    fs::path path = file.is_absolute() ? file : shaderRoot() / file;
    std::string text;
    if (!readFile(path, text)) return makeError("cannot read shader '" + path.string() + "'");
    // Split off the #version line: defines must come after it.
    size_t vpos = text.find("#version");
    if (vpos == std::string::npos) return makeError(path.string() + ":1: shader has no #version line");
    std::string out;
    out += "#version 450 core\n";
    for (const auto& [k, v] : defines) out += "#define " + k + (v.empty() ? "" : " " + v) + "\n";
    Expander ex{src, {}, {}};
    // The file itself: expand, then drop its own #version line (kept as a blank to preserve numbering).
    std::string body;
    if (!ex.expand(path, body, {}, 0)) return makeError(ex.error);
    size_t v2 = body.find("#version");
    if (v2 != std::string::npos) {
        size_t eol = body.find('\n', v2);
        body.replace(v2, eol - v2, "");
    }
    src.text = out + body;
    return src;
}

std::string mapLog(const std::string& log, const ShaderSource& src) {
    // Mesa: "0:12(5): error: ..."; NVIDIA: "0(12) : error C0000: ..."
    static const std::regex mesa(R"((\d+):(\d+)\((\d+)\))");
    static const std::regex nv(R"((^|\n)(\d+)\((\d+)\))");
    auto name = [&](int idx) {
        if (idx >= 0 && idx < int(src.files.size())) {
            std::error_code ec;
            fs::path rel = fs::relative(src.files[idx], shaderRoot().parent_path(), ec);
            return (ec || rel.empty() ? src.files[idx] : rel).string();
        }
        return std::string("?");
    };
    std::string out;
    std::istringstream in(log);
    std::string line;
    while (std::getline(in, line)) {
        std::smatch m;
        if (std::regex_search(line, m, mesa)) {
            line = m.prefix().str() + name(std::stoi(m[1])) + ":" + m[2].str() + ":" + m[3].str() + m.suffix().str();
        } else if (std::regex_search(line, m, nv)) {
            line = m.prefix().str() + m[1].str() + name(std::stoi(m[2])) + ":" + m[3].str() + m.suffix().str();
        }
        if (!line.empty()) out += line + "\n";
    }
    return out;
}

}  // namespace tl::gl
