// ThreadChoice: whether the fast CPU tiler should run a frame on one thread or on all of them,
// chosen from what the two actually took on this machine (CpuBinner with threads = 0).
//
// Why: a worker asleep on the futex takes tens of microseconds to wake (~50 us on the 2-core
// VM of docs/RESULTS.md), and a cache line passed between two cores there costs ~250 ns. A
// frame's binning at a few thousand lights takes ~80 us on one thread, so in the app -- one
// bin() per frame, the worker asleep in between -- the second thread joins late and mostly adds
// traffic: the 2-thread frames were slower than 1-thread ones (paced/landscape/fast: 108-152 us
// against 84 us). At 100k lights, or when frames come back to back, the workers pay off.
// The lists are the same either way (the fast variant is deterministic across thread counts),
// so only the time changes.
//
// Policy, per class of light counts (the count's bit width: 2048-4095 lights is one class):
// measure both modes once, then use the faster; every PERIOD calls of a class re-measure the
// other mode. The mode in use keeps a smoothed wall time of its calls; a re-measurement replaces
// the other's (it was stale). A measurement is a burst of BURST consecutive calls of which only
// the last counts: frames that come back to back then find the workers awake, as they would if
// that mode were used, and frames paced by the app find them asleep again.
#pragma once

#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>

namespace tl::binning {

class ThreadChoice {
public:
    static constexpr uint32_t PERIOD = 256, BURST = 3;   // (a burst of the other mode: 1.2 % of the calls)
    static constexpr double SMOOTHING = 0.25;   // the mode in use: weight of its newest time

    // The mode for this call of `lights` lights: true = all threads. Call record() after it.
    bool next(size_t lights)
    {
        mClass = std::bit_width(lights);
        Class& c = mClasses[mClass];
        ++c.calls;
        if (c.burst == 0) {
            int probe = -1;
            if (c.samples[1] == 0) probe = 1;
            else if (c.samples[0] == 0) probe = 0;
            else if (c.calls % PERIOD == 0) probe = preferred(c) ? 0 : 1;
            if (probe >= 0) c.probing = probe, c.burst = BURST;
        }
        if (c.burst > 0) {
            mMode = c.probing;
            mRecord = --c.burst == 0;   // (the burst's last call)
            mProbe = true;
        } else {
            mMode = preferred(c) ? 1 : 0;
            mRecord = true;
            mProbe = false;
        }
        return mMode == 1;
    }

    // The wall time of the call next() chose for.
    void record(double ms)
    {
        if (mClass < 0 || !mRecord) return;
        Class& c = mClasses[mClass];
        c.ms[mMode] = c.samples[mMode] && !mProbe ? (1.0 - SMOOTHING) * c.ms[mMode] + SMOOTHING * ms : ms;
        ++c.samples[mMode];
        mRecord = false;
    }

    // The smoothed times (ms) of one thread and of all, for `lights` lights; 0 = not measured.
    double serialMs(size_t lights) const { return mClasses[std::bit_width(lights)].ms[0]; }
    double parallelMs(size_t lights) const { return mClasses[std::bit_width(lights)].ms[1]; }

private:
    struct Class {
        double ms[2] = {0.0, 0.0};
        uint32_t samples[2] = {0, 0};
        uint32_t calls = 0, burst = 0;
        int probing = 0;
    };
    static bool preferred(const Class& c) { return c.ms[1] < c.ms[0]; }   // true: all threads

    std::array<Class, 65> mClasses{};
    int mClass = -1, mMode = 0;
    bool mRecord = false, mProbe = false;
};

}  // namespace tl::binning
