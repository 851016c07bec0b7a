#include <sinew/common/resources.hpp>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <fstream>
#include <string>

#include <sys/resource.h>

#include <sinew/common/error.hpp>

namespace sinew {
namespace {

std::optional<double> meminfo_available()
{
    std::ifstream in("/proc/meminfo");
    std::string key;
    double kilobytes = 0;
    std::string unit;
    while (in >> key >> kilobytes >> unit)
        if (key == "MemAvailable:") return kilobytes * 1024;
    return std::nullopt;
}

std::optional<double> read_number(const char* path)
{
    std::ifstream in(path);
    std::string word;
    if (!(in >> word) || word == "max") return std::nullopt;
    char* end = nullptr;
    const double value = std::strtod(word.c_str(), &end);
    if (end == word.c_str()) return std::nullopt;
    return value;
}

// A container's limit is the cgroup's, which MemAvailable (the host's) does not show.
std::optional<double> cgroup_available()
{
    const std::optional<double> limit = read_number("/sys/fs/cgroup/memory.max");
    if (!limit) return std::nullopt;
    const double used = read_number("/sys/fs/cgroup/memory.current").value_or(0);
    return std::max(0.0, *limit - used);
}

std::optional<double> environment_cap()
{
    const char* text = std::getenv("SINEW_MAX_MEMORY");
    if (!text || !*text) return std::nullopt;
    char* end = nullptr;
    double value = std::strtod(text, &end);
    switch (std::toupper(static_cast<unsigned char>(*end))) {
    case 'K': value *= 1024.0; ++end; break;
    case 'M': value *= 1024.0 * 1024; ++end; break;
    case 'G': value *= 1024.0 * 1024 * 1024; ++end; break;
    default: break;
    }
    if (end == text || *end != '\0' || !(value > 0))
        fail("SINEW_MAX_MEMORY='{}' is not a positive number of bytes (a K, M or G suffix is allowed)", text);
    return value;
}

}  // namespace

double peak_resident_bytes()
{
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    return 1024.0 * static_cast<double>(usage.ru_maxrss);  // Linux reports KiB
}

std::optional<double> available_memory_bytes()
{
    std::optional<double> available;
    for (const std::optional<double>& bound : {meminfo_available(), cgroup_available(), environment_cap()})
        if (bound) available = available ? std::min(*available, *bound) : *bound;
    return available;
}

void check_memory(double bytes, std::string_view what, std::string_view hint)
{
    const std::optional<double> available = available_memory_bytes();
    if (!available || bytes <= *available) return;
    constexpr double GiB = 1024.0 * 1024 * 1024;
    fail("{} needs about {:.3g} GiB, more than the {:.3g} GiB available{}{}", what, bytes / GiB, *available / GiB,
         hint.empty() ? "" : "; ", hint);
}

}  // namespace sinew
