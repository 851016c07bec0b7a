#include <sinew/output/point_cache.hpp>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>

#include <fmt/format.h>

#include <sinew/common/atomic_file.hpp>
#include <sinew/common/error.hpp>

namespace sinew::output {
namespace {

constexpr char MAGIC[12] = {'P', 'O', 'I', 'N', 'T', 'C', 'A', 'C', 'H', 'E', '2', '\0'};
constexpr std::size_t HEADER_BYTES = 12 + 4 + 4 + 4 + 4 + 4;

// The format is little-endian, as are the machines Sinew runs on (x86-64, arm64).
template <typename T>
void append(std::string& out, T value)
{
    char bytes[sizeof(T)];
    std::memcpy(bytes, &value, sizeof(T));
    out.append(bytes, sizeof(T));
}

template <typename T>
T take(const std::string& in, std::size_t at)
{
    T value;
    std::memcpy(&value, in.data() + at, sizeof(T));
    return value;
}

}  // namespace

void PointCache::add_frame(const Points& x)
{
    if (m_points < 0) m_points = static_cast<int>(x.rows());
    if (x.rows() != m_points) fail("point cache: a frame of {} points after frames of {}", x.rows(), m_points);
    std::vector<float> frame(static_cast<std::size_t>(x.size()));
    for (Eigen::Index i = 0; i < x.size(); ++i) frame[static_cast<std::size_t>(i)] = static_cast<float>(x.data()[i]);
    m_frames.push_back(std::move(frame));
}

void PointCache::truncate(int count)
{
    if (count >= 0 && count < num_frames()) m_frames.resize(static_cast<std::size_t>(count));
}

void PointCache::write(const std::filesystem::path& path) const
{
    std::string out;
    const int points = std::max(m_points, 0);
    out.reserve(HEADER_BYTES + m_frames.size() * 12 * static_cast<std::size_t>(points));
    out.append(MAGIC, sizeof MAGIC);
    append<std::int32_t>(out, 1);
    append<std::int32_t>(out, points);
    append<float>(out, static_cast<float>(m_start));
    append<float>(out, static_cast<float>(m_rate));
    append<std::int32_t>(out, static_cast<std::int32_t>(m_frames.size()));
    for (const std::vector<float>& frame : m_frames)
        out.append(reinterpret_cast<const char*>(frame.data()), frame.size() * sizeof(float));
    write_file_atomically(path, out);
}

PointCache PointCache::read(const std::filesystem::path& path)
{
    std::ifstream file(path, std::ios::binary);
    if (!file) throw InputError(path, 0, "cannot open the point cache");
    const std::string in{std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()};
    if (in.size() < HEADER_BYTES || std::memcmp(in.data(), MAGIC, sizeof MAGIC) != 0)
        throw InputError(path, 0, "not a .pc2 point cache (no POINTCACHE2 header)");
    const auto points = take<std::int32_t>(in, 16);
    const auto samples = take<std::int32_t>(in, 28);
    if (points < 0 || samples < 0 ||
        (in.size() - HEADER_BYTES) / 12 / static_cast<std::size_t>(std::max(points, 1)) <
            static_cast<std::size_t>(samples))
        throw InputError(path, 0, fmt::format("byte offset 16: {} points × {} samples do not fit in the file",
                                              points, samples));
    PointCache cache(take<float>(in, 20), take<float>(in, 24));
    cache.m_points = points;
    const std::size_t floats = 3 * static_cast<std::size_t>(points);
    for (int s = 0; s < samples; ++s) {
        std::vector<float> frame(floats);
        std::memcpy(frame.data(), in.data() + HEADER_BYTES + s * floats * sizeof(float), floats * sizeof(float));
        cache.m_frames.push_back(std::move(frame));
    }
    return cache;
}

Points PointCache::frame(int i) const
{
    const std::vector<float>& f = m_frames.at(static_cast<std::size_t>(i));
    Points x(m_points, 3);
    for (std::size_t k = 0; k < f.size(); ++k) x.data()[k] = f[k];
    return x;
}

}  // namespace sinew::output
