#include <sinew/scene/json_reader.hpp>

#include <fstream>
#include <set>
#include <sstream>
#include <vector>

#include <fmt/format.h>

#include <sinew/common/error.hpp>

namespace sinew::scene {
namespace {

using nlohmann::json;

/// Tracks where the parser is (object keys, array indices) to name duplicate keys' paths.
class PathTracker {
public:
    bool on_event(int, json::parse_event_t event, json& parsed)
    {
        switch (event) {
        case json::parse_event_t::object_start:
            enter_value();
            m_frames.push_back({false, {}, {}, -1});
            break;
        case json::parse_event_t::array_start:
            enter_value();
            m_frames.push_back({true, {}, {}, -1});
            break;
        case json::parse_event_t::object_end:
        case json::parse_event_t::array_end:
            m_frames.pop_back();
            break;
        case json::parse_event_t::key: {
            Frame& frame = m_frames.back();
            const std::string key = parsed.get<std::string>();
            frame.key = key;
            if (!frame.keys.insert(key).second)
                throw SceneError(path(), fmt::format("duplicate key '{}' (JSON keeps only one of them)", key));
            break;
        }
        case json::parse_event_t::value:
            enter_value();
            break;
        }
        return true;
    }

private:
    struct Frame {
        bool is_array;
        std::set<std::string> keys;
        std::string key;
        long index;
    };

    void enter_value()
    {
        if (!m_frames.empty() && m_frames.back().is_array) ++m_frames.back().index;
    }

    std::string path() const
    {
        std::string out;
        for (const Frame& f : m_frames) out += "/" + (f.is_array ? std::to_string(f.index) : f.key);
        return out;
    }

    std::vector<Frame> m_frames;
};

}  // namespace

json parse_json(const std::string& text, const std::string& source)
{
    PathTracker tracker;
    try {
        return json::parse(text, [&](int depth, json::parse_event_t event, json& parsed) {
            return tracker.on_event(depth, event, parsed);
        });
    } catch (const json::parse_error& e) {
        // e.byte is the 1-based offset of the failure; turn it into line and column.
        const std::size_t offset = std::min<std::size_t>(e.byte == 0 ? 0 : e.byte - 1, text.size());
        long line = 1;
        std::size_t line_start = 0;
        for (std::size_t i = 0; i < offset; ++i)
            if (text[i] == '\n') {
                ++line;
                line_start = i + 1;
            }
        std::string what = e.what();
        // nlohmann's message starts "[json.exception.parse_error.101] parse error at line …: ";
        // keep its description after the last ": ".
        const auto colon = what.rfind(": ");
        if (colon != std::string::npos) what = what.substr(colon + 2);
        throw InputError(source, line,
                         fmt::format("column {}: invalid JSON: {}", offset - line_start + 1, what));
    }
}

json read_json_file(const std::filesystem::path& path)
{
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path, 0, "cannot open file (does it exist and is it readable?)");
    std::ostringstream buffer;
    buffer << in.rdbuf();
    return parse_json(buffer.str(), path.string());
}

}  // namespace sinew::scene
