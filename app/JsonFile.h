// Reading the user's JSON files (settings / presets, sweeps) without ever throwing on or recursing
// into what is in them: a folder is refused before it is opened (pipes are read: `<(jq ...)`), nesting deeper than 64 levels is refused before anything is built (nlohmann copies,
// prints and destroys values recursively), every parse error becomes a message (syntax errors
// with their byte, numbers past a double's range), a key given twice in one object is an error
// (nlohmann would keep the last silently), and values in messages are shown briefly (jsonBrief).
#pragma once
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unordered_set>
#include <vector>

#include <nlohmann/json.hpp>

namespace tl {

// A value for an error message: scalars as JSON (long strings cut), arrays and objects by size,
// their elements shown only when all are scalars and few (no recursion into the value).
template <class Json> std::string jsonBrief(const Json& v)
{
    auto cut = [](std::string s) { return s.size() > 60 ? s.substr(0, 57) + "..." : s; };
    if (!v.is_structured()) return cut(v.dump());
    bool flat = v.size() <= 8;
    for (auto it = v.begin(); flat && it != v.end(); ++it) flat = !it->is_structured();
    if (flat) return cut(v.dump());
    const bool one = v.size() == 1;
    return std::string(v.is_array() ? "an array of " : "an object of ") + std::to_string(v.size()) +
           (v.is_array() ? (one ? " value" : " values") : (one ? " key" : " keys"));
}

namespace detail {
// A SAX pass before the parse: refuses nesting deeper than kMaxJsonDepth (nlohmann copies, prints
// and compares values recursively) and a key given twice in one object, and turns parse errors
// (syntax, numbers past a double's range) into messages; nothing is built.
constexpr size_t kMaxJsonDepth = 64;
struct JsonCheck {
    std::vector<std::unordered_set<std::string>> objects;   // per open object, its keys (arrays: none)
    std::vector<bool> isObject;
    std::string error;
    bool open(bool object) {
        if (isObject.size() >= kMaxJsonDepth) {
            error = "nested deeper than " + std::to_string(kMaxJsonDepth) + " levels";
            return false;
        }
        isObject.push_back(object);
        if (object) objects.emplace_back();
        return true;
    }
    bool close() {
        if (!isObject.empty() && isObject.back()) objects.pop_back();
        if (!isObject.empty()) isObject.pop_back();
        return true;
    }
    bool null() { return true; }
    bool boolean(bool) { return true; }
    bool number_integer(int64_t) { return true; }
    bool number_unsigned(uint64_t) { return true; }
    bool number_float(double, const std::string&) { return true; }
    bool string(std::string&) { return true; }
    bool binary(nlohmann::json::binary_t&) { return true; }
    bool start_object(size_t) { return open(true); }
    bool end_object() { return close(); }
    bool start_array(size_t) { return open(false); }
    bool end_array() { return close(); }
    bool key(std::string& k) {
        if (!objects.empty() && !objects.back().insert(k).second) {
            error = "duplicate key '" + k + "' (each key once per object)";
            return false;
        }
        return true;
    }
    bool parse_error(size_t byte, const std::string&, const nlohmann::json::exception& e) {
        if (e.id >= 400 && e.id < 500) error = "number out of range at byte " + std::to_string(byte) + " (past a double's range)";
        else error = "JSON syntax error at byte " + std::to_string(byte);
        return false;
    }
};
}  // namespace detail

// Parses `text` into `out`; "" or the reason ("JSON syntax error at byte N", "duplicate key 'k'",
// "nested deeper than 64 levels", "number out of range ...").
template <class Json> std::string parseJsonText(const std::string& text, Json& out)
{
    detail::JsonCheck check;
    try {
        if (!nlohmann::json::sax_parse(text, &check)) return check.error.empty() ? "cannot parse" : check.error;
        out = Json::parse(text);
    } catch (const nlohmann::json::parse_error& e) {
        return "JSON syntax error at byte " + std::to_string(e.byte);
    } catch (const std::exception& e) {
        return std::string("cannot parse: ") + e.what();
    }
    return "";
}

// Reads the file at `path` into `text`; "" or a message naming the file (`what`: "settings file").
inline std::string readTextFile(const std::string& path, const std::string& what, std::string& text)
{
    std::error_code ec;
    const auto st = std::filesystem::status(path, ec);
    if (ec && ec != std::errc::no_such_file_or_directory) return "cannot open " + what + " '" + path + "': " + ec.message();
    if (!std::filesystem::exists(st)) return "cannot open " + what + " '" + path + "': no such file";
    // (a pipe is fine: `--settings <(jq ...)`; a folder is not)
    if (std::filesystem::is_directory(st)) return what + " '" + path + "' is a folder, not a file";
    errno = 0;
    std::ifstream in(path, std::ios::binary);
    if (!in) return "cannot open " + what + " '" + path + "': " + std::strerror(errno ? errno : EIO);
    std::stringstream ss;
    ss << in.rdbuf();
    if (in.bad()) return "cannot read " + what + " '" + path + "'";
    text = ss.str();
    return "";
}

// Reads and parses the file at `path`; "" or a message naming the file.
template <class Json> std::string readJsonFile(const std::string& path, const std::string& what, Json& out)
{
    std::string text;
    if (std::string e = readTextFile(path, what, text); !e.empty()) return e;
    if (std::string e = parseJsonText(text, out); !e.empty()) return what + " '" + path + "': " + e;
    return "";
}

}  // namespace tl
