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

/// The 1-based line holding byte `offset` of `text`, and its column.
std::pair<long, std::size_t> line_and_column(const std::string& text, std::size_t offset)
{
    long line = 1;
    std::size_t line_start = 0;
    for (std::size_t i = 0; i < std::min(offset, text.size()); ++i)
        if (text[i] == '\n') {
            ++line;
            line_start = i + 1;
        }
    return {line, offset - line_start + 1};
}

/// nlohmann's description without its "[json.exception…] parse error at line L, column C: "
/// prefix, with bytes that are not printable ASCII shown as \xNN.
std::string describe_parse_error(const std::string& what)
{
    std::string text = what;
    const auto column = text.find("column ");
    if (column != std::string::npos) {
        const auto colon = text.find(": ", column);
        if (colon != std::string::npos) text = text.substr(colon + 2);
    } else if (const auto bracket = text.find("] "); bracket != std::string::npos) {
        text = text.substr(bracket + 2);
    }
    std::string clean;
    for (unsigned char c : text) {
        if (c >= 32 && c < 127)
            clean += static_cast<char>(c);
        else if (c == '\n')
            clean += "\\n";
        else
            clean += fmt::format("\\x{:02x}", c);
    }
    return clean;
}

}  // namespace

json parse_json(const std::string& text, const std::string& source)
{
    PathTracker tracker;
    try {
        return json::parse(text, [&](int depth, json::parse_event_t event, json& parsed) {
            return tracker.on_event(depth, event, parsed);
        });
    } catch (const json::parse_error& e) {
        // e.byte is the 1-based offset of the failure.
        const auto [line, column] = line_and_column(text, e.byte == 0 ? 0 : e.byte - 1);
        throw InputError(source, line, fmt::format("column {}: invalid JSON: {}", column, describe_parse_error(e.what())));
    } catch (const json::out_of_range& e) {
        // A number too large for a double (e.g. 1e999): nlohmann names the token but not its
        // place, so find the token in the text.
        const std::string what = e.what();
        const auto open = what.find('\'');
        const auto close = what.rfind('\'');
        std::string token = (open != std::string::npos && close > open) ? what.substr(open + 1, close - open - 1) : "";
        const std::size_t at = token.empty() ? std::string::npos : text.find(token);
        const long line = at == std::string::npos ? 0 : line_and_column(text, at).first;
        throw InputError(source, line, fmt::format("number {} is out of range (beyond ±1.8e308)",
                                                   token.empty() ? "" : "'" + token + "'"));
    } catch (const json::exception& e) {
        throw InputError(source, 0, "invalid JSON: " + describe_parse_error(e.what()));
    }
}

json read_json_file(const std::filesystem::path& path)
{
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) throw InputError(path, 0, "is a folder, not a scene file");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path, 0, "cannot open file (does it exist and is it readable?)");
    std::ostringstream buffer;
    buffer << in.rdbuf();
    return parse_json(buffer.str(), path.string());
}

}  // namespace sinew::scene
