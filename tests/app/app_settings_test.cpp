// Settings field table: JSON round trip, CLI strings, validation messages, and the
// renderer choices agreeing with the renderer factory.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "Exporters.h"
#include "JsonFile.h"
#include "Renderer.h"
#include "Settings.h"

using namespace tl;

TEST(JsonFile, KeysOncePerObjectDepthBoundedNumbersInRange) {
    nlohmann::json j;
    // the same key in sibling and nested objects, and in objects inside arrays, is fine
    EXPECT_EQ(tl::parseJsonText(R"({"a": {"x": 1}, "b": {"x": 2, "c": {"x": 3}}, "d": [{"x": 1}, {"x": 2}], "x": 0})", j), "");
    EXPECT_EQ(j["d"][1]["x"], 2);
    // twice in one object is not, at any depth
    EXPECT_NE(tl::parseJsonText(R"({"a": {"x": 1, "x": 2}})", j).find("duplicate key 'x'"), std::string::npos);
    EXPECT_NE(tl::parseJsonText(R"([{"k": 1}, {"k": 2, "k": 3}])", j).find("duplicate key 'k'"), std::string::npos);
    // 64 levels parse, 65 do not
    EXPECT_EQ(tl::parseJsonText(std::string(64, '[') + std::string(64, ']'), j), "");
    EXPECT_NE(tl::parseJsonText(std::string(65, '[') + std::string(65, ']'), j).find("nested deeper than 64"), std::string::npos);
    EXPECT_NE(tl::parseJsonText(R"({"lights": 1e400})", j).find("number out of range at byte"), std::string::npos);
    EXPECT_NE(tl::parseJsonText(R"({"lights": )", j).find("JSON syntax error at byte"), std::string::npos);
    // values in messages: scalars as JSON, big structures by size
    EXPECT_EQ(tl::jsonBrief(nlohmann::json::parse("[1, 2]")), "[1,2]");
    EXPECT_EQ(tl::jsonBrief(nlohmann::json::parse("[[1], 2]")), "an array of 2 values");
    EXPECT_EQ(tl::jsonBrief(nlohmann::json::parse(R"({"a": {}})")), "an object of 1 key");
}

TEST(Settings, JsonRoundTripCoversEveryField) {
    Settings s;
    s.tileSize = 32;
    s.renderer = "forward";
    s.transparency = false;
    s.exposure = 2.5f;
    nlohmann::json j = toJson(s);
    EXPECT_EQ(j.size(), settingsFields().size());
    Settings back;
    ASSERT_EQ(applyJson(back, j), "");
    EXPECT_TRUE(back == s);
}

TEST(Settings, ErrorsNameKeyValueAndRange) {
    Settings s;
    EXPECT_EQ(setFromString(s, "lights", "-5"), "--lights: -5 is out of range [0, 1000000]");
    EXPECT_EQ(setFromString(s, "lights", "abc"), "--lights: 'abc' is not an integer");
    EXPECT_EQ(setFromString(s, "tile_size", "0"), "--tile-size: 0 is out of range [4, 128]");
    EXPECT_NE(setFromString(s, "renderer", "raytracer").find("unknown value 'raytracer'"), std::string::npos);
    EXPECT_NE(setFromString(s, "bounds", "box").find("allowed: sphere, aabb-corners, naive-corners"), std::string::npos);
    EXPECT_EQ(s.lights, Settings{}.lights) << "a refused value must not change the settings";
    EXPECT_EQ(applyJson(s, nlohmann::json{{"no_such_key", 1}}), "unknown settings key 'no_such_key'");
    EXPECT_EQ(applyJson(s, nlohmann::json{{"lights", "many"}}), "lights: expected an integer, got \"many\"");
    Settings m;
    m.msaa = 3;
    EXPECT_EQ(validate(m), "msaa: 3 is not one of 1, 2, 4, 8");
}

TEST(Settings, RendererChoicesMatchFactory) {
    const SettingsField* f = findField("renderer");
    ASSERT_NE(f, nullptr);
    EXPECT_EQ(f->choices, rendererNames());
}

TEST(Settings, CsvHasRequiredColumnsInOrder) {
    auto cols = csvColumns();
    std::vector<std::string> required = {"frame", "renderer", "scene", "lights", "tile_size", "tile_depth", "msaa", "width",
                                         "height", "cpu_tiling_ms", "upload_ms", "gpu_tiling_ms", "depth_prepass_ms",
                                         "shading_ms", "gpu_frame_ms", "cpu_frame_ms", "visible_lights", "max_tile_lights",
                                         "mean_tile_lights", "saturated_tiles", "dropped_refs"};
    size_t pos = 0;
    for (const std::string& r : required) {
        auto it = std::find(cols.begin() + long(pos), cols.end(), r);
        ASSERT_NE(it, cols.end()) << "missing or out of order: " << r;
        pos = size_t(it - cols.begin());
    }
    // Every csv-flagged settings field is a column.
    for (const SettingsField& f : settingsFields())
        if (f.csv) {
            EXPECT_NE(std::find(cols.begin(), cols.end(), f.key), cols.end()) << f.key;
        }
}

TEST(Settings, TileListsOverTheMemoryBudgetAreRefusedWithTheSize) {
    Settings s;
    s.width = 16384;
    s.height = 16384;
    s.tileSize = 4;
    s.tileDepth = 65535;
    std::string e = validate(s);
    EXPECT_NE(e.find("needs 4194304 MiB of tile lists, over the budget of 2048 MiB"), std::string::npos) << e;
    s.overflow = "unbounded";
    EXPECT_EQ(validate(s), "") << "unbounded lists grow with the refs and are not refused up front";
    Settings ok;
    EXPECT_EQ(validate(ok), "");
    // Through the same path as the CLI and presets: refused, settings unchanged.
    Settings t;
    EXPECT_NE(applyJson(t, nlohmann::json{{"width", 16384}, {"height", 16384}, {"tile_size", 4}, {"tile_depth", 65535}}), "");
    EXPECT_TRUE(t == Settings{});
}

TEST(Settings, ClusterHeadersOverTheBudgetAreRefusedWithTheSize) {
    Settings s;
    s.renderer = "clustered";
    s.width = s.height = 16384;
    s.tileSize = 4;
    s.clusterSlices = 64;
    std::string e = validate(s);
    EXPECT_NE(e.find("cluster_slices: 64 slices x 16777216 tiles need 20864 MiB"), std::string::npos) << e;
    s.tileSize = 64;
    EXPECT_EQ(validate(s), "");
}
