#include <sinew/mesh/scanner.hpp>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <system_error>

namespace sinew::mesh::detail {
namespace {

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

// from_chars rejects a leading '+', which some writers put before exponents-only numbers
// ("+1.5e-3"); accept it when a digit or '.' follows.
std::string_view strip_plus(std::string_view token)
{
    if (token.size() > 1 && token[0] == '+' &&
        (std::isdigit(static_cast<unsigned char>(token[1])) || token[1] == '.'))
        return token.substr(1);
    return token;
}

struct FileCloser {
    void operator()(std::FILE* file) const { std::fclose(file); }
};

}  // namespace

std::string read_file_contents(const std::filesystem::path& path)
{
    std::error_code error;
    const auto status = std::filesystem::status(path, error);
    if (status.type() == std::filesystem::file_type::not_found)
        throw InputError(path, 0, "the file does not exist");
    if (error)
        throw InputError(path, 0, fmt::format("cannot access the file: {}", error.message()));
    if (std::filesystem::is_directory(status))
        throw InputError(path, 0, "this is a folder, not a mesh file");

    errno = 0;
    std::unique_ptr<std::FILE, FileCloser> file(std::fopen(path.c_str(), "rb"));
    if (!file)
        throw InputError(path, 0, fmt::format("cannot open the file: {}", std::strerror(errno)));
    // Read in chunks rather than trusting file_size(): special files report 0 or change size.
    std::string contents;
    const auto size = std::filesystem::file_size(path, error);
    if (!error) contents.reserve(size);
    char buffer[1 << 16];
    std::size_t got = 0;
    while ((got = std::fread(buffer, 1, sizeof(buffer), file.get())) > 0)
        contents.append(buffer, got);
    if (std::ferror(file.get()))
        throw InputError(path, 0, fmt::format("cannot read the file: {}", std::strerror(errno)));
    return contents;
}

std::string quote_token(std::string_view token)
{
    constexpr std::size_t limit = 40;
    std::string out = "'";
    for (std::size_t i = 0; i < token.size() && i < limit; ++i) {
        const auto c = static_cast<unsigned char>(token[i]);
        out += (c >= 32 && c < 127) ? static_cast<char>(c) : '?';
    }
    if (token.size() > limit) out += "...";
    out += "'";
    return out;
}

bool is_keyword(std::string_view token)
{
    if (token.empty()) return false;
    const auto c = static_cast<unsigned char>(token[0]);
    if (c == '$') return true;
    if (!std::isalpha(c)) return false;
    std::string lower;
    for (char ch : token.substr(0, 9))
        lower += static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    return lower != "nan" && lower != "inf" && lower != "infinity" && lower.rfind("nan(", 0) != 0;
}

Scanner::Scanner(std::filesystem::path file, std::string_view text, char comment)
    : m_file(std::move(file)), m_text(text), m_comment(comment)
{
}

void Scanner::skip_space()
{
    while (m_pos < m_text.size()) {
        const char c = m_text[m_pos];
        if (c == '\n') {
            ++m_line;
            ++m_pos;
        } else if (is_blank(c)) {
            ++m_pos;
        } else if (m_comment != '\0' && c == m_comment) {
            skip_rest_of_line();
        } else {
            break;
        }
    }
}

std::string_view Scanner::token()
{
    skip_space();
    const std::size_t start = m_pos;
    while (m_pos < m_text.size()) {
        const char c = m_text[m_pos];
        if (c == '\n' || is_blank(c) || (m_comment != '\0' && c == m_comment)) break;
        ++m_pos;
    }
    return m_text.substr(start, m_pos - start);
}

std::string_view Scanner::token_on_line()
{
    while (m_pos < m_text.size() && is_blank(m_text[m_pos])) ++m_pos;
    if (m_pos >= m_text.size() || m_text[m_pos] == '\n') return {};
    if (m_comment != '\0' && m_text[m_pos] == m_comment) {
        skip_rest_of_line();
        return {};
    }
    return token();
}

std::size_t Scanner::tokens_on_line(std::string_view* out, std::size_t max)
{
    std::size_t found = 0;
    for (;;) {
        const std::string_view tok = token_on_line();
        if (tok.empty()) return found;
        if (found < max) out[found] = tok;
        ++found;
    }
}

void Scanner::skip_rest_of_line()
{
    const std::size_t newline = m_text.find('\n', m_pos);
    m_pos = newline == std::string_view::npos ? m_text.size() : newline;
}

std::string_view Scanner::rest_of_line() const
{
    const std::size_t newline = m_text.find('\n', m_pos);
    const std::size_t end = newline == std::string_view::npos ? m_text.size() : newline;
    return m_text.substr(m_pos, end - m_pos);
}

void Scanner::end_text_line()
{
    while (m_pos < m_text.size() && is_blank(m_text[m_pos])) ++m_pos;
    if (m_pos >= m_text.size()) fail("unexpected end of file: binary data expected");
    if (m_text[m_pos] != '\n')
        fail("expected the end of the line before binary data, found {}",
             quote_token(m_text.substr(m_pos, 20)));
    ++m_pos;
    ++m_line;
}

bool Scanner::skip_past(std::string_view marker)
{
    const std::size_t found = m_text.find(marker, m_pos);
    if (found == std::string_view::npos) return false;
    const std::size_t end = found + marker.size();
    const std::string_view skipped = m_text.substr(m_pos, end - m_pos);
    m_line += static_cast<long>(std::count(skipped.begin(), skipped.end(), '\n'));
    m_pos = end;
    return true;
}

void Scanner::require_bytes(std::uint64_t count, std::uint64_t item_bytes,
                            std::string_view section, std::string_view items)
{
    // Compare by division so that a hostile count cannot overflow count × item_bytes.
    const std::uint64_t fit = item_bytes == 0 ? count : remaining() / item_bytes;
    if (count > fit)
        fail("unexpected end of file in {}: the file holds {} of the {} {} announced", section,
             fit, count, items);
}

void Scanner::skip_bytes(std::uint64_t bytes, std::string_view what)
{
    if (bytes > remaining()) fail("unexpected end of file while skipping {} (binary data)", what);
    m_pos += static_cast<std::size_t>(bytes);
}

long long Scanner::integer(std::string_view token, std::string_view what) const
{
    if (token.empty()) fail("expected {} (an integer), found the end of the {}", what, ending());
    const std::string_view digits = strip_plus(token);
    long long value = 0;
    const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
    if (error == std::errc::result_out_of_range)
        fail("{} is out of range: {}", what, quote_token(token));
    if (error != std::errc() || end != digits.data() + digits.size())
        fail("expected {} (an integer), found {}", what, quote_token(token));
    return value;
}

double Scanner::real(std::string_view token, std::string_view what) const
{
    if (token.empty()) fail("expected {} (a number), found the end of the {}", what, ending());
    const std::string_view digits = strip_plus(token);
    double value = 0;
    const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
    if (error == std::errc::result_out_of_range && end == digits.data() + digits.size()) {
        // from_chars reports underflow (1e-400) as out of range; strtod gives the nearest
        // double (0 or a subnormal), which is what the file means. Overflow stays an error.
        const std::string copy(digits);
        value = std::strtod(copy.c_str(), nullptr);
        if (!std::isfinite(value)) fail("{} is out of range: {}", what, quote_token(token));
        return value;
    }
    if (error != std::errc() || end != digits.data() + digits.size())
        fail("expected {} (a number), found {}", what, quote_token(token));
    // Only "nan", "inf" and their spellings get here, so the token is printable as it is.
    if (!std::isfinite(value)) fail("{} is not a finite number: {}", what, token.substr(0, 40));
    return value;
}

int Scanner::count(std::string_view token, std::string_view what) const
{
    const long long value = integer(token, what);
    if (value < 0) fail("{} is negative: {}", what, value);
    if (value > INT_MAX) fail("{} is too large: {} (at most {})", what, value, INT_MAX);
    return static_cast<int>(value);
}

const char* Scanner::ending() const { return at_end() ? "file" : "line"; }

void Scanner::fail(const std::string& problem) const { throw InputError(m_file, line(), problem); }

}  // namespace sinew::mesh::detail
