// An animation opened from a file pattern (or one animated file), streamed frame by frame.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/frame.h"

namespace mstamp::core {

/// Where frames come from: files matching a pattern, or an animated asset evaluated per frame.
class FrameSource {
public:
    virtual ~FrameSource() = default;
    /// First and last frame numbers available.
    virtual int first_frame() const = 0;
    virtual int last_frame() const = 0;
    /// Frames inside [first, last] that cannot be read (gaps in a pattern).
    virtual std::vector<int> missing_frames() const = 0;
    /// The frame as stored; velocities may be absent. `reuse`: a frame no longer needed whose
    /// memory the source may refill (as read_ply's), or an empty one.
    virtual Frame read(int frame, Frame reuse) const = 0;
    /// How to name a frame in messages (its file path).
    virtual std::string where(int frame) const = 0;
};

/// Options for opening a sequence.
struct SequenceOptions {
    double fps = 24.0;  ///< frames per second (for velocities and glTF evaluation)
    int first = 0;      ///< optional frame range restriction (inclusive); ignored when first > last
    int last = -1;
    std::string clip{};  ///< glTF input: the animation to evaluate (empty: the first)
};

/// A streamed animation: at most a few frames are held in memory at once, never the sequence.
/// Velocities absent from the data are derived by central differences through ids (or vertex
/// index where the point count is constant and there are no ids), one-sided at the ends.
class Sequence {
public:
    /// Opens "water.####.ply", "cloth.%04d.obj", a single .ply/.obj/.vdb, or an animated
    /// .gltf/.glb. Throws mstamp::Error naming the path when nothing matches.
    static Sequence open(const std::string& path, const SequenceOptions& options = {});

    explicit Sequence(std::unique_ptr<FrameSource> source, double fps);
    Sequence(Sequence&&) noexcept;
    Sequence& operator=(Sequence&&) noexcept;
    ~Sequence();

    int first_frame() const { return m_first; }
    int last_frame() const { return m_last; }
    int frame_count() const { return m_last - m_first + 1; }
    double fps() const { return m_fps; }
    std::vector<int> missing_frames() const;
    std::string where(int frame) const { return m_source->where(frame); }

    /// The frame with velocities present. Throws mstamp::Error naming the file when the
    /// frame is missing or malformed. Sequential access reads each file once. `reuse`: a frame
    /// no longer needed whose memory a frame read from its file takes over (as read_ply's).
    Frame frame(int frame, Frame reuse = {});
    /// The frame as stored, without derived velocities.
    const Frame& raw(int frame);
    /// The frame as stored, read afresh and not cached: for one pass over the frames (which
    /// may run on another thread than the one that uses the sequence otherwise). `reuse`: as
    /// frame()'s.
    Frame read_raw(int frame, Frame reuse = {}) const;
    /// Whether frame() gives real velocities for `frame`: stored, or derivable from a
    /// neighbouring frame whose points correspond (by id, or by index at equal counts).
    bool has_velocities(int frame);

private:
    /// Caches `f` as frame `frame`, dropping frames more than two away.
    const Frame& keep(int frame, Frame f);

    std::unique_ptr<FrameSource> m_source;
    double m_fps;
    int m_first = 0;
    int m_last = -1;
    std::map<int, Frame> m_cache;  // a few raw frames around the last request
};

/// Derives velocities of `current` from its neighbours (either may be null) by central or
/// one-sided differences; `dt` is the time between successive frames.
void derive_velocities(Frame& current, const Frame* previous, const Frame* next, double dt);

}  // namespace mstamp::core
