// libFuzzer target: arbitrary bytes as a settings preset (JSON) — parse, apply, validate.
// Every outcome must be a settings object that validates, or an error message.
#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "Settings.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    nlohmann::json j = nlohmann::json::parse(data, data + size, nullptr, false);
    if (j.is_discarded()) return 0;
    tl::Settings s;
    std::string e = tl::applyJson(s, j);
    if (e.empty() && !tl::validate(s).empty()) __builtin_trap();   // accepted means valid
    if (!e.empty() && !(s == tl::Settings{})) __builtin_trap();     // refused means unchanged
    // Every field also round-trips through its CLI string form.
    for (const tl::SettingsField& f : tl::settingsFields()) {
        tl::Settings t;
        if (!tl::setFromString(t, f.key, tl::fieldValueString(s, f)).empty() && e.empty()) __builtin_trap();
    }
    return 0;
}
