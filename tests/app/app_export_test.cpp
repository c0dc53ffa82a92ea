// PNG and CSV round trips, and unwritable paths giving a message instead of a crash.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "Exporters.h"

using namespace tl;
namespace fs = std::filesystem;

TEST(Export, PngRoundTrip) {
    int w = 37, h = 21;
    std::vector<uint8_t> px(size_t(w) * h * 4);
    for (size_t i = 0; i < px.size(); ++i) px[i] = uint8_t((i * 7919) % 251);
    for (size_t i = 3; i < px.size(); i += 4) px[i] = 255;
    fs::path p = fs::temp_directory_path() / "tilelab-roundtrip.png";
    ASSERT_EQ(writePng(p.string(), w, h, px), "");
    int rw = 0, rh = 0;
    std::vector<uint8_t> back;
    ASSERT_EQ(readPng(p.string(), rw, rh, back), "");
    EXPECT_EQ(rw, w);
    EXPECT_EQ(rh, h);
    EXPECT_EQ(back, px);
    fs::remove(p);
}

TEST(Export, CsvRoundTrip) {
    std::vector<FrameRecord> rows(3);
    for (int i = 0; i < 3; ++i) {
        rows[i].stats.frame = uint64_t(i);
        rows[i].stats.gpuFrameMs = 1.5 + i;
        rows[i].settings.lights = 100 * (i + 1);
    }
    fs::path p = fs::temp_directory_path() / "tilelab-roundtrip.csv";
    ASSERT_EQ(writeCsv(p.string(), rows), "");
    std::ifstream in(p);
    std::string header, line;
    std::getline(in, header);
    auto split = [](const std::string& s) {
        std::vector<std::string> out;
        std::stringstream ss(s);
        std::string c;
        while (std::getline(ss, c, ',')) out.push_back(c);
        if (!s.empty() && s.back() == ',') out.push_back("");
        return out;
    };
    auto cols = split(header);
    EXPECT_EQ(cols, csvColumns());
    auto col = [&](const std::string& n) { return size_t(std::find(cols.begin(), cols.end(), n) - cols.begin()); };
    for (int i = 0; i < 3; ++i) {
        ASSERT_TRUE(std::getline(in, line));
        auto cells = split(line);
        ASSERT_EQ(cells.size(), cols.size()) << line;
        EXPECT_EQ(cells[col("frame")], std::to_string(i));
        EXPECT_EQ(cells[col("lights")], std::to_string(100 * (i + 1)));
        EXPECT_DOUBLE_EQ(std::stod(cells[col("gpu_frame_ms")]), 1.5 + i);
        EXPECT_EQ(cells[col("cpu_tiling_ms")], "") << "not measured must be an empty cell";
    }
    fs::remove(p);
}

TEST(Export, UnwritablePathGivesMessage) {
    // A folder that cannot be made (its would-be parent is a plain file; root can't either).
    const fs::path file = fs::temp_directory_path() / "tilelab-not-a-folder";
    { std::ofstream(file) << "x"; }
    const std::string png = (file / "sub" / "x.png").string(), csv = (file / "x.csv").string();
    std::vector<uint8_t> px(4 * 4 * 4, 255);
    std::string e = writePng(png, 4, 4, px);
    EXPECT_NE(e.find("'" + png + "'"), std::string::npos) << e;
    EXPECT_NE(e.find("cannot"), std::string::npos) << e;
    e = writeCsv(csv, {});
    EXPECT_NE(e.find("'" + csv + "'"), std::string::npos) << e;
    fs::remove(file);
}

TEST(Export, MissingFoldersAreCreated) {
    const fs::path root = fs::temp_directory_path() / "tilelab-made-dirs";
    fs::remove_all(root);
    std::vector<uint8_t> px(4 * 4 * 4, 255);
    EXPECT_EQ(writePng((root / "a" / "b" / "x.png").string(), 4, 4, px), "");
    EXPECT_EQ(writeCsv((root / "c" / "x.csv").string(), {}), "");
    EXPECT_TRUE(fs::is_regular_file(root / "a" / "b" / "x.png"));
    EXPECT_TRUE(fs::is_regular_file(root / "c" / "x.csv"));
    EXPECT_EQ(makeParentDirs("plain-name.csv"), "");   // no folder part: nothing to make
    fs::remove_all(root);
}
