// Pattern-backed frame sources, the streaming frame cache and velocity derivation.
#include "core/io/sequence.h"

#include <algorithm>
#include <filesystem>
#include <unordered_map>

#include "core/error.h"
#include "core/io/frame_pattern.h"
#include "core/io/frame_reader.h"
#include "core/io/gltf_source.h"

namespace mstamp::core {

namespace {

namespace fs = std::filesystem;

/// Frames read from files named by a pattern.
class PatternSource final : public FrameSource {
public:
    PatternSource(FramePattern pattern, const SequenceOptions& options) : m_pattern(std::move(pattern)) {
        if (!m_pattern.is_sequence()) {
            std::error_code ec;
            if (!fs::exists(m_pattern.pattern(), ec)) throw Error(m_pattern.pattern(), "no such file");
            m_first = m_last = 1;
            m_present = {1};
            return;
        }
        m_present = m_pattern.frames_on_disk();
        if (m_present.empty()) throw Error(m_pattern.pattern(), "no files match this pattern");
        m_first = m_present.front();
        m_last = m_present.back();
        if (options.first <= options.last) {
            m_first = options.first;
            m_last = options.last;
        }
    }

    int first_frame() const override { return m_first; }
    int last_frame() const override { return m_last; }
    std::vector<int> missing_frames() const override {
        std::vector<int> missing;
        for (int f = m_first; f <= m_last; ++f)
            if (!std::binary_search(m_present.begin(), m_present.end(), f)) missing.push_back(f);
        return missing;
    }
    Frame read(int frame, Frame reuse) const override {
        if (!m_pattern.is_sequence()) return read_frame_file(m_pattern.pattern(), std::move(reuse));
        const std::string path = m_pattern.path(frame);
        if (!std::binary_search(m_present.begin(), m_present.end(), frame))
            throw Error(path, "frame " + std::to_string(frame) + " is missing from the sequence " +
                                  m_pattern.pattern());
        return read_frame_file(path, std::move(reuse));
    }
    std::string where(int frame) const override { return m_pattern.path(frame); }

private:
    FramePattern m_pattern;
    std::vector<int> m_present;
    int m_first = 0;
    int m_last = -1;
};

}  // namespace

Sequence Sequence::open(const std::string& path, const SequenceOptions& options) {
    if (options.fps <= 0) throw Error(path, "fps must be > 0");
    if (is_gltf_path(path)) {
        Sequence seq(open_gltf_source(path, options.clip, options.fps), options.fps);
        if (options.first <= options.last) {
            if (options.first < seq.m_first || options.last > seq.m_last)
                throw Error(path, "frames " + std::to_string(options.first) + "-" + std::to_string(options.last) +
                                      " are outside the animation's " + std::to_string(seq.m_first) + "-" +
                                      std::to_string(seq.m_last));
            seq.m_first = options.first;
            seq.m_last = options.last;
        }
        return seq;
    }
    return Sequence(std::make_unique<PatternSource>(FramePattern(path), options), options.fps);
}

Sequence::Sequence(std::unique_ptr<FrameSource> source, double fps)
    : m_source(std::move(source)), m_fps(fps) {
    m_first = m_source->first_frame();
    m_last = m_source->last_frame();
}
Sequence::Sequence(Sequence&&) noexcept = default;
Sequence& Sequence::operator=(Sequence&&) noexcept = default;
Sequence::~Sequence() = default;

std::vector<int> Sequence::missing_frames() const { return m_source->missing_frames(); }

Frame Sequence::read_raw(int frame, Frame reuse) const {
    if (frame < m_first || frame > m_last)
        throw Error(m_source->where(frame), "frame " + std::to_string(frame) + " is outside the range " +
                                                std::to_string(m_first) + "-" + std::to_string(m_last));
    Frame f = m_source->read(frame, std::move(reuse));
    f.frame = frame;
    return f;
}

const Frame& Sequence::keep(int frame, Frame f) {
    // Keep the cache to the frames around this one: streaming never holds the sequence.
    for (auto c = m_cache.begin(); c != m_cache.end();)
        c = std::abs(c->first - frame) > 2 ? m_cache.erase(c) : std::next(c);
    return m_cache.emplace(frame, std::move(f)).first->second;
}

const Frame& Sequence::raw(int frame) {
    auto it = m_cache.find(frame);
    if (it != m_cache.end()) return it->second;
    return keep(frame, read_raw(frame));
}

Frame Sequence::frame(int frame, Frame reuse) {
    if (!m_cache.count(frame)) {
        // A frame that carries its velocities needs no neighbours: hand it over without a copy
        // in the cache (a neighbour without velocities reads it again should it need it).
        Frame read = read_raw(frame, std::move(reuse));
        if (read.has_velocities()) return read;
        keep(frame, std::move(read));
    }
    Frame current = raw(frame);
    if (current.has_velocities()) return current;
    const Frame* prev = frame > m_first ? &raw(frame - 1) : nullptr;
    const Frame* next = frame < m_last ? &raw(frame + 1) : nullptr;
    // raw() keeps every frame within two of its request, so prev stays valid after next.
    derive_velocities(current, prev, next, 1.0 / m_fps);
    return current;
}

namespace {

/// Whether `f` can give velocities to `current`: its points correspond by id or by index.
bool corresponds(const Frame& current, const Frame* f) {
    if (!f) return false;
    if (current.has_ids()) return f->has_ids();
    return f->size() == current.size();  // vertex index correspondence
}

}  // namespace

bool Sequence::has_velocities(int frame) {
    if (raw(frame).has_velocities() || raw(frame).size() == 0) return true;
    const Frame* prev = frame > m_first ? &raw(frame - 1) : nullptr;
    const Frame* next = frame < m_last ? &raw(frame + 1) : nullptr;
    const Frame& current = raw(frame);
    return corresponds(current, prev) || corresponds(current, next);
}

void derive_velocities(Frame& current, const Frame* previous, const Frame* next, double dt) {
    const size_t n = current.size();
    current.velocities.assign(n, glm::vec3(0.0f));
    auto usable = [&](const Frame* f) { return corresponds(current, f); };
    const Frame* p = usable(previous) ? previous : nullptr;
    const Frame* q = usable(next) ? next : nullptr;
    if (!p && !q) return;

    auto lookup = [&](const Frame* f) {
        std::unordered_map<int64_t, uint32_t> index;
        if (f && current.has_ids()) {
            index.reserve(f->size());
            for (size_t i = 0; i < f->size(); ++i) index.emplace(f->ids[i], uint32_t(i));
        }
        return index;
    };
    const auto p_index = lookup(p);
    const auto q_index = lookup(q);
    auto find = [&](const Frame* f, const std::unordered_map<int64_t, uint32_t>& index,
                    size_t i) -> const glm::vec3* {
        if (!f) return nullptr;
        if (!current.has_ids()) return &f->positions[i];
        auto it = index.find(current.ids[i]);
        return it == index.end() ? nullptr : &f->positions[it->second];
    };
    const float inv_dt = float(1.0 / dt);
    for (size_t i = 0; i < n; ++i) {
        const glm::vec3* a = find(p, p_index, i);
        const glm::vec3* b = find(q, q_index, i);
        if (a && b) current.velocities[i] = (*b - *a) * (0.5f * inv_dt);
        else if (b) current.velocities[i] = (*b - current.positions[i]) * inv_dt;
        else if (a) current.velocities[i] = (current.positions[i] - *a) * inv_dt;
    }
}

}  // namespace mstamp::core
