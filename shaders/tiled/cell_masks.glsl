// cell_masks.glsl: a run of depth cells as a 32-bit mask (the 2.5D culling's cells: the tile
// depth bounds' cells in tile_cull_common.glsl, the transparent fragments' log cells in
// log_cells.glsl).
#ifndef TL_CELL_MASKS_GLSL
#define TL_CELL_MASKS_GLSL

// Cells c0..c1 (inclusive, c0 <= c1 <= 31) as a mask.
uint cellSpanMask(uint c0, uint c1) {
    uint hi = c1 >= 31u ? 0xffffffffu : (1u << (c1 + 1u)) - 1u;
    return hi & ~((1u << c0) - 1u);
}

#endif
