#include "TileGrid.h"

#include <algorithm>
#include <array>
#include <cassert>

namespace tl::binning {

TileGrid TileGrid::make(uint32_t width, uint32_t height, uint32_t tileSize)
{
    assert(width > 0 && height > 0 && tileSize > 0);
    TileGrid g;
    g.width = width;
    g.height = height;
    g.tileSize = tileSize;
    g.tilesX = (width + tileSize - 1) / tileSize;
    g.tilesY = (height + tileSize - 1) / tileSize;
    return g;
}

glm::vec4 TileGrid::tilePixelRect(uint32_t tx, uint32_t ty) const
{
    const uint32_t x0 = tx * tileSize, y0 = ty * tileSize;
    return {float(x0), float(y0), float(std::min(x0 + tileSize, width)), float(std::min(y0 + tileSize, height))};
}

namespace {
constexpr std::array<std::string_view, 3> OVERFLOW_NAMES = {"drop", "importance", "unbounded"};
}

std::string_view toString(OverflowPolicy p) { return OVERFLOW_NAMES[size_t(p)]; }

std::optional<OverflowPolicy> parseOverflowPolicy(std::string_view s)
{
    for (size_t i = 0; i < OVERFLOW_NAMES.size(); ++i)
        if (OVERFLOW_NAMES[i] == s) return OverflowPolicy(i);
    return std::nullopt;
}

std::span<const std::string_view> overflowPolicyNames() { return OVERFLOW_NAMES; }

std::string joinNames(std::span<const std::string_view> names)
{
    std::string s;
    for (size_t i = 0; i < names.size(); ++i) {
        if (i) s += ", ";
        s += names[i];
    }
    return s;
}

uint64_t TileLists::totalRefs() const
{
    uint64_t n = 0;
    for (uint32_t c : count) n += c;
    return n;
}

uint64_t TileLists::droppedRefs() const
{
    uint64_t n = 0;
    for (uint32_t d : dropped) n += d;
    return n;
}

uint32_t TileLists::maxCount() const
{
    return count.empty() ? 0 : *std::max_element(count.begin(), count.end());
}

double TileLists::meanCount() const { return count.empty() ? 0.0 : double(totalRefs()) / double(count.size()); }

uint32_t TileLists::saturatedTiles() const
{
    if (policy == OverflowPolicy::Unbounded) return 0;
    return uint32_t(std::count(count.begin(), count.end(), depth));
}

uint32_t TileLists::overflowedTiles() const
{
    return uint32_t(std::count_if(dropped.begin(), dropped.end(), [](uint32_t d) { return d > 0; }));
}

}  // namespace tl::binning
