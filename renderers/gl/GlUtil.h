// GlUtil: small RAII owners for GL objects, KHR_debug labels and debug groups,
// and GPU timers. Every object we create gets a label, every pass a debug group,
// so a RenderDoc capture reads like the frame graph in docs/ARCHITECTURE.md.
#pragma once
#include <epoxy/gl.h>

#include <array>
#include <cstdint>
#include <string>
#include <vector>
#include <utility>

namespace tl::gl {

void label(GLenum identifier, GLuint name, const std::string& text);

// RAII debug group: glPushDebugGroup / glPopDebugGroup.
class DebugGroup {
public:
    explicit DebugGroup(const char* name);
    ~DebugGroup();
    DebugGroup(const DebugGroup&) = delete;
    DebugGroup& operator=(const DebugGroup&) = delete;
};

// Move-only owner of one GL name. Deleter chosen by Kind.
enum class Kind { Buffer, Texture, Framebuffer, VertexArray, Query, Sampler, Renderbuffer };

template <Kind K>
class Handle {
public:
    Handle() = default;
    explicit Handle(GLuint id) : mId(id) {}
    ~Handle() { reset(); }
    Handle(Handle&& o) noexcept : mId(std::exchange(o.mId, 0)) {}
    Handle& operator=(Handle&& o) noexcept { if (this != &o) { reset(); mId = std::exchange(o.mId, 0); } return *this; }
    Handle(const Handle&) = delete;
    Handle& operator=(const Handle&) = delete;
    GLuint id() const { return mId; }
    explicit operator bool() const { return mId != 0; }
    void reset();

private:
    GLuint mId = 0;
};

using Buffer = Handle<Kind::Buffer>;
using Texture = Handle<Kind::Texture>;
using Framebuffer = Handle<Kind::Framebuffer>;
using VertexArray = Handle<Kind::VertexArray>;
using Query = Handle<Kind::Query>;
using Sampler = Handle<Kind::Sampler>;
using Renderbuffer = Handle<Kind::Renderbuffer>;

Buffer makeBuffer(const std::string& name, size_t bytes, const void* data, GLbitfield flags);
Texture makeTexture(GLenum target, const std::string& name);
Framebuffer makeFramebuffer(const std::string& name);
VertexArray makeVertexArray(const std::string& name);
Sampler makeSampler(const std::string& name);

// Grows `buf` to hold at least `bytes` (>= 16; never shrinks, contents not kept); `have` is its
// size in bytes. Returns the size.
size_t growBuffer(Buffer& buf, size_t& have, size_t bytes, const std::string& name);
// Sets every 32-bit word of the first `bytes` of a buffer to 0.
void clearBufferWords(GLuint buffer, size_t bytes);
// Synchronous readback (waits for the GPU) of the references a list scan kept in total
// (cullStats.y of the stats buffer tile_scan.comp writes), after the scan's dispatch.
uint32_t readScanTotal(GLuint stats);
// glProgramUniform* by name; uniforms the program does not use are skipped.
void setUniform(GLuint program, const char* name, uint32_t v);
void setUniform(GLuint program, const char* name, uint32_t x, uint32_t y);
// Synchronous readback (waits for the GPU) of `n` list headers uvec4(offset, count, dropped, -)
// and of the part of the index buffer (indexBytes long) they address.
void readListHeaders(GLuint headers, GLuint indices, size_t indexBytes, uint32_t n, std::vector<uint32_t>& offset,
                     std::vector<uint32_t>& count, std::vector<uint32_t>& dropped, std::vector<uint32_t>& ids);

// Live-object counter (all Handles): the soak test checks it stays flat.
int liveGlObjects();

// Host -> GPU streaming without stalls: a ring of persistently mapped, coherent, write-only
// staging buffers, one per frame in flight (SLOTS). begin(bytes) takes the next slot, waiting
// first for the fence of the commands that read it SLOTS frames ago -- time the GPU ran behind,
// not upload work, reported by waitMs() -- and growing it (a new buffer; the GL keeps the old one
// until the GPU is done with it) when it is too small; the caller writes its bytes, issues the
// commands that read the slot (buffer(), from offset 0: a buffer copy, a PBO texture upload) and
// calls end(), which fences them. begin() returns nullptr if the implementation cannot map the
// memory (then the caller uploads from client memory and need not call end()).
class UploadRing {
public:
    static constexpr int SLOTS = 3;
    explicit UploadRing(std::string name) : mName(std::move(name)) {}
    ~UploadRing();
    UploadRing(const UploadRing&) = delete;
    UploadRing& operator=(const UploadRing&) = delete;
    void* begin(size_t bytes);
    GLuint buffer() const { return mSlots[mOpen < 0 ? 0 : mOpen].buffer.id(); }
    void end();
    double waitMs() const { return mWaitMs; }   // of the last begin()

private:
    struct Slot { Buffer buffer; void* ptr = nullptr; size_t bytes = 0; GLsync fence = nullptr; };
    std::string mName;
    std::array<Slot, SLOTS> mSlots;
    int mNext = 0, mOpen = -1;
    double mWaitMs = 0;
};

// Uploads 'bytes' of data into dst (from offset 0) through ring: a staging slot, then a GPU copy
// (glNamedBufferSubData where the ring cannot map). Returns the ring's wait (ms).
double uploadThrough(UploadRing& ring, GLuint dst, const void* data, size_t bytes);

// A growable GPU buffer (immutable device storage re-created when too small), written through
// its own UploadRing: the bytes go into a mapped staging slot and a GPU copy moves them into the
// buffer, so the CPU never waits for the GPU to finish reading the last frame's contents (it
// waits only when the GPU is a whole ring behind: waitMs()).
class DynamicBuffer {
public:
    explicit DynamicBuffer(std::string name = "buffer") : mName(std::move(name)), mStaging(mName + " (staging)") {}
    // Makes room for 'bytes' (grows by 1.5x), uploads data. Returns bytes uploaded.
    size_t upload(const void* data, size_t bytes);
    // The same in two steps, for writers that fill the staging memory themselves: map(bytes)
    // returns it (at least 'bytes' long), commit(bytes) copies its first 'bytes' into the buffer.
    void* map(size_t bytes);
    size_t commit(size_t bytes);
    void reserve(size_t bytes);
    GLuint id() const { return mBuffer.id(); }
    size_t capacity() const { return mCapacity; }
    double waitMs() const { return mStaging.waitMs(); }

private:
    std::string mName;
    Buffer mBuffer;
    size_t mCapacity = 0;
    UploadRing mStaging;
    bool mFallback = false;
    std::vector<unsigned char> mClientCopy;
};

// Delayed GPU -> CPU readback without stalls: a ring of small client-storage buffers, each filled
// by GPU copies and fenced. begin(bytes, tags) returns the next slot's buffer to copy into (a slot
// whose fence never signalled is dropped: it was too slow), end() fences it; collect(fn) reads the
// finished slots oldest first and calls fn(words, tags), stopping at the first unfinished one.
// `tags` carry what the consumer needs to interpret the slot (tile count, depth, ...).
class ReadbackRing {
public:
    static constexpr int SLOTS = 4;
    using Tags = std::array<uint32_t, 4>;
    explicit ReadbackRing(std::string name) : mName(std::move(name)) {}
    ~ReadbackRing();
    ReadbackRing(const ReadbackRing&) = delete;
    ReadbackRing& operator=(const ReadbackRing&) = delete;
    GLuint begin(size_t bytes, const Tags& tags);
    void end();
    template <class F>
    void collect(F&& fn) {
        for (int k = 0; k < SLOTS; ++k) {
            Slot& s = mSlots[(mNext + k) % SLOTS];
            if (!s.fence) continue;
            if (!finished(s)) break;
            fn(read(s), s.tags);
        }
    }

private:
    struct Slot { Buffer buffer; size_t bytes = 0, used = 0; GLsync fence = nullptr; Tags tags{}; };
    static bool finished(Slot& s);   // deletes the fence when it has signalled
    std::vector<uint32_t> read(const Slot& s) const;
    std::string mName;
    std::array<Slot, SLOTS> mSlots;
    int mNext = 0, mOpen = -1;
};

// GPU timer: a ring of timestamp-query pairs per named pass, read back a few frames
// late (never waits on the GPU). begin()/end() bracket a pass; latestMs() is the last
// finished measurement, NaN until one arrives.
class GpuTimer {
public:
    static constexpr int RING = 6;
    GpuTimer() = default;
    void begin(uint64_t frame);
    void end();
    // Polls finished queries (oldest first) and calls sink(frame, ms) for each.
    template <class F>
    void collect(F&& sink) {
        for (int k = 0; k < RING; ++k) {
            Slot& s = mSlots[(mNext + k) % RING];
            if (!s.pending) continue;
            double ms = 0;
            if (!poll(s, ms)) break;
            mLatestMs = ms;
            mLatestFrame = s.frame;
            sink(s.frame, ms);
        }
    }
    double latestMs() const { return mLatestMs; }
    uint64_t frameOfLatest() const { return mLatestFrame; }

private:
    struct Slot { Query begin, end; bool pending = false; uint64_t frame = 0; };
    static bool poll(Slot& s, double& ms);
    std::array<Slot, RING> mSlots;
    int mNext = 0;
    int mOpen = -1;
    double mLatestMs = 0.0 / 0.0;
    uint64_t mLatestFrame = 0;
};

}  // namespace tl::gl
