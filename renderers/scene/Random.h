// Random: a small, platform-independent PRNG for procedural content.
//
// SplitMix64 (Steele, Lea, Flood 2014) with explicit float conversions, so the same seed gives
// bit-identical scenes and lights with every compiler and standard library (std::*_distribution
// is implementation-defined and is never used for generated content).
#pragma once
#include <cstdint>

namespace tl {

// One SplitMix64 mixing step: a good 64-bit hash of x.
inline uint64_t mix64(uint64_t x) {
    x += 0x9E3779B97F4A7C15ull;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
    return x ^ (x >> 31);
}

// Hash of several values (order matters), for per-item independent streams.
inline uint64_t hashCombine(uint64_t a, uint64_t b) { return mix64(a ^ (mix64(b) + 0x632BE59BD9B4E019ull)); }

class Rng {
public:
    explicit Rng(uint64_t seed) : mState(seed) {}
    uint64_t next() {
        mState += 0x9E3779B97F4A7C15ull;
        uint64_t z = mState;
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        return z ^ (z >> 31);
    }
    // Uniform in [0, 1): the top 24 bits scaled by an exact power of two.
    float unit() { return float(uint32_t(next() >> 40)) * (1.0f / 16777216.0f); }
    float range(float lo, float hi) { return lo + (hi - lo) * unit(); }
    // Uniform integer in [0, n) (n > 0); multiply-shift, no modulo bias worth noting.
    uint32_t below(uint32_t n) { return uint32_t((uint64_t(uint32_t(next() >> 32)) * n) >> 32); }
    // Approximately standard normal: Irwin-Hall sum of four uniforms, rescaled to unit variance.
    // (Each draw is its own statement: operand evaluation order is unspecified in C++.)
    float gaussian() {
        float s = unit();
        s += unit();
        s += unit();
        s += unit();
        return (s - 2.0f) * 1.7320508f;
    }

private:
    uint64_t mState;
};

}  // namespace tl
