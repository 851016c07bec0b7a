#include <sinew/common/log.hpp>

#include <atomic>
#include <cstdio>
#include <memory>
#include <mutex>

namespace sinew {
namespace {

std::mutex& sink_mutex()
{
    static std::mutex mutex;
    return mutex;
}

void print_to_stderr(LogLevel level, const std::string& message)
{
    const char* prefix = level == LogLevel::WARNING ? "warning: " : "";
    std::fprintf(stderr, "%s%s\n", prefix, message.c_str());
}

LogSink& sink()
{
    static LogSink current = print_to_stderr;
    return current;
}

std::atomic<LogLevel>& level_threshold()
{
    static std::atomic<LogLevel> threshold{LogLevel::INFO};
    return threshold;
}

}  // namespace

LogSink set_log_sink(LogSink new_sink)
{
    std::lock_guard lock(sink_mutex());
    LogSink previous = std::move(sink());
    sink() = new_sink ? std::move(new_sink) : LogSink(print_to_stderr);
    return previous;
}

void set_log_level(LogLevel level) { level_threshold() = level; }
LogLevel log_level() { return level_threshold(); }

void log_message(LogLevel level, const std::string& message)
{
    if (level < level_threshold()) return;
    std::lock_guard lock(sink_mutex());
    sink()(level, message);
}

ScopedLogCapture::ScopedLogCapture() : m_text(std::make_shared<std::string>())
{
    m_previous = set_log_sink([text = m_text](LogLevel level, const std::string& message) {
        if (level == LogLevel::WARNING) *text += "warning: ";
        *text += message;
        *text += '\n';
    });
}

ScopedLogCapture::~ScopedLogCapture() { set_log_sink(std::move(m_previous)); }

}  // namespace sinew
