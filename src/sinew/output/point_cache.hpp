#pragma once
/// @file
/// Blender point caches: the .pc2 format (Mesh Cache modifier), which stores the positions of a
/// fixed set of vertices for a sequence of frames, in 32-bit floats.

#include <filesystem>
#include <vector>

#include <sinew/common/types.hpp>

namespace sinew::output {

/// The frames of one vertex set, kept in memory and written as a whole.
///
/// Usage:
///     PointCache cache(1.0, 1.0);     // frames 1, 2, 3, … in Blender's timeline
///     cache.add_frame(x0);            // #V×3, the same #V each time
///     cache.add_frame(x1);
///     cache.write("out/surface.pc2");
///
/// Format (little-endian): "POINTCACHE2\0", int32 version 1, int32 #V, float start frame,
/// float sample rate (frames between samples), int32 #samples, then #samples × #V × 3 floats.
class PointCache {
public:
    /// @param start_frame  the Blender frame of the first sample
    /// @param sample_rate  frames between samples
    explicit PointCache(double start_frame = 1.0, double sample_rate = 1.0)
        : m_start(start_frame), m_rate(sample_rate)
    {
    }

    /// Appends a frame; throws Error when its vertex count differs from the first frame's.
    void add_frame(const Points& x);
    /// Keeps the first `count` frames (resuming a run drops the frames after its checkpoint).
    void truncate(int count);
    int num_frames() const { return static_cast<int>(m_frames.size()); }
    int num_points() const { return m_points; }

    /// Writes every frame so far to `path` atomically.
    void write(const std::filesystem::path& path) const;

    /// Reads a .pc2 file (for resuming and tests); throws InputError when it is malformed.
    static PointCache read(const std::filesystem::path& path);
    /// The positions of frame `i` as doubles.
    Points frame(int i) const;

private:
    double m_start;
    double m_rate;
    int m_points = -1;
    std::vector<std::vector<float>> m_frames;
};

}  // namespace sinew::output
