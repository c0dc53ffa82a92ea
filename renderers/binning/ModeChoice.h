// ModeChoice.h: which of a few equivalent ways to run a frame the fast CPU tiler should use, chosen
// from what each actually took on this machine (CpuBinner). The modes give the same lists (the
// fast variant is deterministic across thread counts and band heights), so only the time changes.
//
// The modes (CpuBinner.cpp): bit 0 = all threads (else one), bit 1 = bands of 8 tile rows (else 4;
// the Drop path only).
// Why threads: a worker asleep on the futex takes tens of microseconds to wake (~50 us on the
// 2-core VM of docs/RESULTS.md), and a cache line passed between two cores there costs ~250 ns. A
// frame's binning at a few thousand lights takes ~80 us on one thread, so in the app -- one
// bin() per frame, the worker asleep in between -- the second thread joins late and mostly adds
// traffic: the 2-thread frames were slower than 1-thread ones (paced/landscape/fast: 108-152 us
// against 84 us). At 100k lights, or when frames come back to back, the workers pay off.
// Why bands: a band's rects are gathered once for all its rows, so taller bands gather less, but
// a band in which one tile saturates takes the slower saturated path as a whole; which wins
// depends on the scene, the light count and the tile size (docs/RESULTS.md, session 19: 8 rows
// 0.78-0.86x the time of 4 for unsaturated frames at 2000 lights, up to 1.4x for saturated ones).
//
// Policy, per class of light counts (the count's bit width: 2048-4095 lights is one class), over
// the modes a call allows: measure each once (the highest first), then use the fastest; every
// PERIOD calls of a class re-measure one of the others (the runner-up, every fourth time the next
// in turn). The mode in use keeps a
// smoothed wall time of its calls; a re-measurement replaces the other's (it was stale). A
// measurement is a burst of BURST consecutive calls of which only the last counts: frames that
// come back to back then find the workers awake, as they would if that mode were used, and
// frames paced by the app find them asleep again.
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>

namespace tl::binning {

class ModeChoice {
public:
    static constexpr int MODES = 4;
    static constexpr uint32_t PERIOD = 256, BURST = 3;   // (a burst of another mode: 1.2 % of the calls)
    static constexpr double SMOOTHING = 0.25;   // the mode in use: weight of its newest time
    static constexpr double OUTLIER = 2.0;      // ... which counts as at most this many times its smoothed one

    // The mode for this call of `lights` lights, one of those set in `allowed` (bit m: mode m;
    // at least one). Call record() after it.
    int next(size_t lights, uint32_t allowed)
    {
        allowed &= (1u << MODES) - 1u;
        if (allowed == 0) allowed = 1;
        mClass = std::bit_width(lights);
        Class& c = mClasses[mClass];
        ++c.calls;
        if (c.burst > 0 && !(allowed >> c.probing & 1u)) c.burst = 0;   // (no longer allowed)
        if (c.burst == 0) {
            int probe = -1;
            for (int m = MODES - 1; m >= 0 && probe < 0; --m)
                if ((allowed >> m & 1u) && c.samples[m] == 0) probe = m;
            if (probe < 0 && c.calls % PERIOD == 0) probe = other(c, allowed);
            if (probe >= 0) c.probing = probe, c.burst = BURST;
        }
        if (c.burst > 0) {
            mMode = c.probing;
            mRecord = --c.burst == 0;   // (the burst's last call)
            mProbe = true;
        } else {
            mMode = preferred(c, allowed);
            mRecord = true;
            mProbe = false;
        }
        return mMode;
    }

    // The wall time of the call next() chose for. (The mode in use takes a time at most OUTLIER
    // times its smoothed one: a frame the VM or the OS interrupted would otherwise lift it above
    // the others' older times, and the tiler would then use a slower mode until the next
    // re-measurement put the right one back; a real change still shows within a few frames.)
    void record(double ms)
    {
        if (mClass < 0 || !mRecord) return;
        Class& c = mClasses[mClass];
        c.ms[mMode] = c.samples[mMode] && !mProbe
                          ? (1.0 - SMOOTHING) * c.ms[mMode] + SMOOTHING * std::min(ms, OUTLIER * c.ms[mMode])
                          : ms;
        ++c.samples[mMode];
        mRecord = false;
    }

    // The smoothed time (ms) of `mode` for `lights` lights; 0 = not measured.
    double ms(size_t lights, int mode) const { return mClasses[std::bit_width(lights)].ms[mode]; }

private:
    struct Class {
        std::array<double, MODES> ms{};
        std::array<uint32_t, MODES> samples{};
        uint32_t calls = 0, burst = 0, turn = 0, rotor = 0;
        int probing = 0;
    };
    // The fastest measured allowed mode (ties: the lower).
    static int preferred(const Class& c, uint32_t allowed)
    {
        int best = -1;
        for (int m = 0; m < MODES; ++m)
            if ((allowed >> m & 1u) && c.samples[m] && (best < 0 || c.ms[m] < c.ms[best])) best = m;
        return best < 0 ? std::countr_zero(allowed) : best;
    }
    // The mode to re-measure (-1: none): the runner-up (the fastest measured allowed mode but the
    // preferred one), which is what the preferred one would lose to; every fourth time the next
    // allowed mode in turn, so that none stays unmeasured for long.
    static int other(Class& c, uint32_t allowed)
    {
        const int p = preferred(c, allowed);
        if (++c.turn % 4 != 0) {
            int best = -1;
            for (int m = 0; m < MODES; ++m)
                if ((allowed >> m & 1u) && m != p && c.samples[m] && (best < 0 || c.ms[m] < c.ms[best])) best = m;
            if (best >= 0) return best;
        }
        for (int k = 1; k <= MODES; ++k) {
            const int m = int((c.rotor + uint32_t(k)) % MODES);
            if ((allowed >> m & 1u) && m != p) {
                c.rotor = uint32_t(m);
                return m;
            }
        }
        return -1;
    }

    std::array<Class, 65> mClasses{};
    int mClass = -1, mMode = 0;
    bool mRecord = false, mProbe = false;
};

}  // namespace tl::binning
