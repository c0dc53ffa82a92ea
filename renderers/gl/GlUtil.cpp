#include "GlUtil.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstring>

namespace tl::gl {
namespace {
std::atomic<int> gLive{0};

// A fence after the commands issued so far, labelled "<owner> fence" for captures.
GLsync labelledFence(const std::string& owner) {
    GLsync f = glFenceSync(GL_SYNC_GPU_COMMANDS_COMPLETE, 0);
    const std::string n = owner + " fence";
    glObjectPtrLabel(f, GLsizei(n.size()), n.c_str());
    return f;
}
}  // namespace

int liveGlObjects() { return gLive.load(); }

void label(GLenum identifier, GLuint name, const std::string& text) {
    if (name) glObjectLabel(identifier, name, GLsizei(text.size()), text.c_str());
}

DebugGroup::DebugGroup(const char* name) { glPushDebugGroup(GL_DEBUG_SOURCE_APPLICATION, 0, -1, name); }
DebugGroup::~DebugGroup() { glPopDebugGroup(); }

template <Kind K>
void Handle<K>::reset() {
    if (!mId) return;
    switch (K) {
        case Kind::Buffer: glDeleteBuffers(1, &mId); break;
        case Kind::Texture: glDeleteTextures(1, &mId); break;
        case Kind::Framebuffer: glDeleteFramebuffers(1, &mId); break;
        case Kind::VertexArray: glDeleteVertexArrays(1, &mId); break;
        case Kind::Query: glDeleteQueries(1, &mId); break;
        case Kind::Sampler: glDeleteSamplers(1, &mId); break;
        case Kind::Renderbuffer: glDeleteRenderbuffers(1, &mId); break;
    }
    mId = 0;
    --gLive;
}

template class Handle<Kind::Buffer>;
template class Handle<Kind::Texture>;
template class Handle<Kind::Framebuffer>;
template class Handle<Kind::VertexArray>;
template class Handle<Kind::Query>;
template class Handle<Kind::Sampler>;
template class Handle<Kind::Renderbuffer>;

Buffer makeBuffer(const std::string& name, size_t bytes, const void* data, GLbitfield flags) {
    GLuint id = 0;
    glCreateBuffers(1, &id);
    ++gLive;
    glNamedBufferStorage(id, GLsizeiptr(std::max<size_t>(bytes, 16)), nullptr, flags | GL_DYNAMIC_STORAGE_BIT);
    if (data && bytes) glNamedBufferSubData(id, 0, GLsizeiptr(bytes), data);
    label(GL_BUFFER, id, name);
    return Buffer(id);
}

size_t growBuffer(Buffer& buf, size_t& have, size_t bytes, const std::string& name) {
    bytes = std::max<size_t>(bytes, 16);
    if (!buf || have < bytes) {
        buf = makeBuffer(name, bytes, nullptr, 0);
        have = bytes;
    }
    return have;
}

void clearBufferWords(GLuint buffer, size_t bytes) {
    glClearNamedBufferSubData(buffer, GL_R32UI, 0, GLsizeiptr(bytes), GL_RED_INTEGER, GL_UNSIGNED_INT, nullptr);
}

uint32_t readScanTotal(GLuint stats) {
    glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
    uint32_t words[2] = {0, 0};
    glGetNamedBufferSubData(stats, 0, sizeof words, words);
    return words[1];
}

void setUniform(GLuint program, const char* name, uint32_t v) {
    GLint loc = glGetUniformLocation(program, name);
    if (loc >= 0) glProgramUniform1ui(program, loc, v);
}

void setUniform(GLuint program, const char* name, uint32_t x, uint32_t y) {
    GLint loc = glGetUniformLocation(program, name);
    if (loc >= 0) glProgramUniform2ui(program, loc, x, y);
}

void readListHeaders(GLuint headers, GLuint indices, size_t indexBytes, uint32_t n, std::vector<uint32_t>& offset,
                     std::vector<uint32_t>& count, std::vector<uint32_t>& dropped, std::vector<uint32_t>& ids) {
    std::vector<uint32_t> h(size_t(n) * 4);
    if (n) glGetNamedBufferSubData(headers, 0, GLsizeiptr(h.size() * 4), h.data());
    offset.resize(n);
    count.resize(n);
    dropped.resize(n);
    size_t used = 0;
    for (uint32_t i = 0; i < n; ++i) {
        offset[i] = h[4 * i];
        count[i] = h[4 * i + 1];
        dropped[i] = h[4 * i + 2];
        used = std::max<size_t>(used, size_t(offset[i]) + count[i]);
    }
    used = std::min<size_t>(used, indexBytes / 4);
    ids.assign(used, 0u);
    if (used) glGetNamedBufferSubData(indices, 0, GLsizeiptr(used * 4), ids.data());
}

Texture makeTexture(GLenum target, const std::string& name) {
    GLuint id = 0;
    glCreateTextures(target, 1, &id);
    ++gLive;
    label(GL_TEXTURE, id, name);
    return Texture(id);
}

Framebuffer makeFramebuffer(const std::string& name) {
    GLuint id = 0;
    glCreateFramebuffers(1, &id);
    ++gLive;
    label(GL_FRAMEBUFFER, id, name);
    return Framebuffer(id);
}

VertexArray makeVertexArray(const std::string& name) {
    GLuint id = 0;
    glCreateVertexArrays(1, &id);
    ++gLive;
    label(GL_VERTEX_ARRAY, id, name);
    return VertexArray(id);
}

Sampler makeSampler(const std::string& name) {
    GLuint id = 0;
    glCreateSamplers(1, &id);
    ++gLive;
    label(GL_SAMPLER, id, name);
    return Sampler(id);
}

void DynamicBuffer::reserve(size_t bytes) {
    if (bytes <= mCapacity && mBuffer) return;
    size_t cap = std::max<size_t>({bytes, mCapacity + mCapacity / 2, 256});
    mBuffer = makeBuffer(mName, cap, nullptr, 0);
    mCapacity = cap;
}

size_t DynamicBuffer::upload(const void* data, size_t bytes) {
    if (!bytes) { reserve(16); return 0; }   // (a valid buffer to bind, even when empty)
    std::memcpy(map(bytes), data, bytes);
    return commit(bytes);
}

void* DynamicBuffer::map(size_t bytes) {
    bytes = std::max<size_t>(bytes, 16);
    void* p = mStaging.begin(bytes);
    mFallback = !p;
    if (p) return p;
    // No staging memory (a mapping the implementation refused): a client copy, uploaded by
    // glNamedBufferSubData at commit().
    mClientCopy.resize(std::max(mClientCopy.size(), bytes));
    return mClientCopy.data();
}

size_t DynamicBuffer::commit(size_t bytes) {
    reserve(bytes);
    if (bytes && mFallback) glNamedBufferSubData(mBuffer.id(), 0, GLsizeiptr(bytes), mClientCopy.data());
    else if (bytes) glCopyNamedBufferSubData(mStaging.buffer(), mBuffer.id(), 0, 0, GLsizeiptr(bytes));
    if (!mFallback) mStaging.end();
    return bytes;
}

double uploadThrough(UploadRing& ring, GLuint dst, const void* data, size_t bytes) {
    if (!bytes) return 0.0;
    if (void* p = ring.begin(bytes)) {
        std::memcpy(p, data, bytes);
        glCopyNamedBufferSubData(ring.buffer(), dst, 0, 0, GLsizeiptr(bytes));
        ring.end();
        return ring.waitMs();
    }
    glNamedBufferSubData(dst, 0, GLsizeiptr(bytes), data);
    return 0.0;
}

UploadRing::~UploadRing() {
    for (Slot& s : mSlots)
        if (s.fence) glDeleteSync(s.fence);
}

void* UploadRing::begin(size_t bytes) {
    mOpen = mNext;
    mNext = (mNext + 1) % SLOTS;
    Slot& s = mSlots[mOpen];
    mWaitMs = 0;
    bool fresh = !s.buffer || s.bytes < bytes;
    if (s.fence) {
        auto t0 = std::chrono::steady_clock::now();
        for (;;) {
            // 100 ms a try, up to 10 s: a GPU that never signals (a lost context) gets a fresh
            // slot instead of a hung app (the old buffer stays alive in the GL while in use).
            GLenum st = glClientWaitSync(s.fence, GL_SYNC_FLUSH_COMMANDS_BIT, 100'000'000);
            double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
            if (st == GL_ALREADY_SIGNALED || st == GL_CONDITION_SATISFIED) { mWaitMs = ms; break; }
            if (st == GL_WAIT_FAILED || ms > 10000.0) { mWaitMs = ms; fresh = true; break; }
        }
        glDeleteSync(s.fence);
        s.fence = nullptr;
    }
    if (fresh) {
        size_t cap = std::max<size_t>({bytes, s.bytes + s.bytes / 2, 65536});
        const GLbitfield flags = GL_MAP_WRITE_BIT | GL_MAP_PERSISTENT_BIT | GL_MAP_COHERENT_BIT;
        s.buffer = makeBuffer(mName + " slot " + std::to_string(mOpen), cap, nullptr, flags);
        s.ptr = glMapNamedBufferRange(s.buffer.id(), 0, GLsizeiptr(cap), flags);
        s.bytes = s.ptr ? cap : 0;
        if (!s.ptr) s.buffer = Buffer();   // out of memory: the caller falls back (nullptr)
    }
    return s.ptr;
}

void UploadRing::end() {
    if (mOpen < 0) return;
    mSlots[mOpen].fence = labelledFence(mName);
    mOpen = -1;
}

void GpuTimer::begin(uint64_t frame) {
    Slot& s = mSlots[mNext];
    if (s.pending) {  // ring overrun: the GPU is more than RING frames behind; drop the old result
        s.pending = false;
    }
    if (!s.begin) {
        GLuint q[2];
        glCreateQueries(GL_TIMESTAMP, 2, q);
        gLive += 2;
        s.begin = Query(q[0]);
        s.end = Query(q[1]);
    }
    glQueryCounter(s.begin.id(), GL_TIMESTAMP);
    s.frame = frame;
    mOpen = mNext;
}

void GpuTimer::end() {
    if (mOpen < 0) return;
    Slot& s = mSlots[mOpen];
    glQueryCounter(s.end.id(), GL_TIMESTAMP);
    s.pending = true;
    mNext = (mNext + 1) % RING;
    mOpen = -1;
}

bool GpuTimer::poll(Slot& s, double& ms) {
    GLint avail = 0;
    glGetQueryObjectiv(s.end.id(), GL_QUERY_RESULT_AVAILABLE, &avail);
    if (!avail) return false;
    GLuint64 t0 = 0, t1 = 0;
    glGetQueryObjectui64v(s.begin.id(), GL_QUERY_RESULT, &t0);
    glGetQueryObjectui64v(s.end.id(), GL_QUERY_RESULT, &t1);
    // A zero timestamp was never written (seen on an H200 when a frame's work did not complete):
    // report no measurement (NaN, an empty CSV cell) rather than 0 ms.
    ms = (t0 == 0 || t1 == 0 || t1 < t0) ? 0.0 / 0.0 : double(t1 - t0) * 1e-6;
    s.pending = false;
    return true;
}

ReadbackRing::~ReadbackRing() {
    for (Slot& s : mSlots)
        if (s.fence) glDeleteSync(s.fence);
}

GLuint ReadbackRing::begin(size_t bytes, const Tags& tags) {
    mOpen = mNext;
    mNext = (mNext + 1) % SLOTS;
    Slot& s = mSlots[mOpen];
    if (s.fence) { glDeleteSync(s.fence); s.fence = nullptr; }   // never collected: too slow, skip it
    if (!s.buffer || s.bytes < bytes) {
        s.buffer = makeBuffer(mName + " slot", bytes, nullptr, GL_CLIENT_STORAGE_BIT);
        s.bytes = bytes;
    }
    s.used = bytes;
    s.tags = tags;
    return s.buffer.id();
}

void ReadbackRing::end() {
    if (mOpen < 0) return;
    mSlots[mOpen].fence = labelledFence(mName);
    mOpen = -1;
}

bool ReadbackRing::finished(Slot& s) {
    GLenum st = glClientWaitSync(s.fence, GL_SYNC_FLUSH_COMMANDS_BIT, 0);
    if (st != GL_ALREADY_SIGNALED && st != GL_CONDITION_SATISFIED) return false;
    glDeleteSync(s.fence);
    s.fence = nullptr;
    return true;
}

std::vector<uint32_t> ReadbackRing::read(const Slot& s) const {
    std::vector<uint32_t> words(s.used / 4);
    glGetNamedBufferSubData(s.buffer.id(), 0, GLsizeiptr(words.size() * 4), words.data());
    return words;
}

}  // namespace tl::gl
