#pragma once
/// @file
/// Warnings and information for the user. The library never prints directly: messages go to a
/// replaceable sink (stderr by default) so the CLI, tests and Python bindings can route them.

#include <functional>
#include <memory>
#include <string>

#include <fmt/format.h>

namespace sinew {

enum class LogLevel { DEBUG, INFO, WARNING };

/// Receives every message at or above the current level.
using LogSink = std::function<void(LogLevel, const std::string&)>;

/// Replaces the sink; returns the previous one. Thread-safe.
LogSink set_log_sink(LogSink sink);
/// Messages below `level` are dropped. Default: INFO.
void set_log_level(LogLevel level);
LogLevel log_level();

/// Sends one message to the sink (thread-safe).
void log_message(LogLevel level, const std::string& message);

template <typename... Args>
void warn(fmt::format_string<Args...> format, Args&&... args)
{
    log_message(LogLevel::WARNING, fmt::format(format, std::forward<Args>(args)...));
}

template <typename... Args>
void info(fmt::format_string<Args...> format, Args&&... args)
{
    if (log_level() <= LogLevel::INFO)
        log_message(LogLevel::INFO, fmt::format(format, std::forward<Args>(args)...));
}

/// Captures messages into a string for the lifetime of the object (tests, bindings).
class ScopedLogCapture {
public:
    ScopedLogCapture();
    ~ScopedLogCapture();
    ScopedLogCapture(const ScopedLogCapture&) = delete;
    ScopedLogCapture& operator=(const ScopedLogCapture&) = delete;

    /// Everything logged since construction, one message per line.
    const std::string& text() const { return *m_text; }

private:
    std::shared_ptr<std::string> m_text;
    LogSink m_previous;
};

}  // namespace sinew
