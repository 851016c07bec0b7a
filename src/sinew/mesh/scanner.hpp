#pragma once
/// @file
/// The tokenizer every mesh reader shares: a cursor over a file held in memory that knows its
/// line number, reads ASCII tokens and numbers with std::from_chars, reads binary values with
/// bounds checks, and reports every problem as an InputError naming the file and line.
/// Internal to the mesh module (namespace detail): readers are the public interface.

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <string_view>
#include <type_traits>

#include <fmt/format.h>

#include <sinew/common/error.hpp>

namespace sinew::mesh::detail {

/// Reads the whole file at `path` into memory.
/// Throws InputError(path, 0, …) when the file is missing, is a folder or cannot be read,
/// saying which.
std::string read_file_contents(const std::filesystem::path& path);

/// `token` quoted for an error message: at most 40 characters, non-printable bytes shown as
/// '?', so that garbage from a binary file cannot flood or corrupt the message.
std::string quote_token(std::string_view token);

/// Cursor over the text of one file.
///
/// Usage (a line-based section):
///
///     Scanner s(path, text, '#');
///     const long long n = s.count(s.token(), "vertex count");
///     for (long long i = 0; i < n; ++i) {
///         s.skip_space();
///         std::string_view tok[5];
///         const std::size_t found = s.tokens_on_line(tok, 5);
///         ...
///     }
///
/// Lifetime: the Scanner and every token it returns are views of `text`, which must outlive them.
class Scanner {
public:
    /// @param file  the file name used in error messages
    /// @param text  the whole file contents
    /// @param comment  character that starts a comment running to the end of the line, or '\0'
    Scanner(std::filesystem::path file, std::string_view text, char comment = '\0');

    /// The file name given to the constructor.
    const std::filesystem::path& file() const { return m_file; }
    /// 1-based number of the current line, or 0 once binary data has been read (after binary
    /// bytes, newline counts no longer mean anything).
    long line() const { return m_binary ? 0 : m_line; }
    /// Whether the whole text has been consumed.
    bool at_end() const { return m_pos >= m_text.size(); }
    /// Offset of the cursor from the start of the text, in bytes.
    std::size_t position() const { return m_pos; }
    /// Bytes left after the cursor (the bound that hostile counts are checked against).
    std::size_t remaining() const { return m_text.size() - m_pos; }

    /// Skips blanks, newlines and comments.
    void skip_space();
    /// The next token (a run of non-blank characters), crossing lines; empty at end of file.
    std::string_view token();
    /// The next token of the current line; empty (and nothing consumed) at the end of the line.
    std::string_view token_on_line();
    /// Reads the tokens left on the current line, storing the first `max` in `out`; returns
    /// how many there were (possibly more than `max`). Leaves the cursor before the newline.
    std::size_t tokens_on_line(std::string_view* out, std::size_t max);
    /// Moves to the end of the current line (before its newline).
    void skip_rest_of_line();
    /// The rest of the current line without consuming it (for names in quotes).
    std::string_view rest_of_line() const;
    /// Skips blanks up to and including one newline: the boundary between a text header line
    /// and the binary data that follows it, where skip_space() could eat data bytes.
    /// Throws when something other than a newline comes first.
    void end_text_line();

    /// Moves just past the next occurrence of `marker`; false (cursor unchanged) when absent.
    bool skip_past(std::string_view marker);

    /// A saved cursor position, for looking ahead.
    struct Mark {
        std::size_t pos;  ///< byte offset
        long line;        ///< line number there
    };
    /// The current position, to come back to with reset().
    Mark mark() const { return {m_pos, m_line}; }
    /// Moves the cursor back to a position returned by mark().
    void reset(Mark saved)
    {
        m_pos = saved.pos;
        m_line = saved.line;
    }

    /// Marks the start of binary data: from now on line() reports 0.
    void begin_binary() { m_binary = true; }
    /// Binary values are byte-swapped from now on (file endianness differs from ours).
    void set_swap_bytes(bool swap) { m_swap = swap; }
    /// Throws unless `count` items of `item_bytes` bytes each fit in the rest of the file.
    /// @param section  where they are, e.g. "$Nodes"
    /// @param items  what they are, plural, e.g. "nodes"
    void require_bytes(std::uint64_t count, std::uint64_t item_bytes, std::string_view section,
                       std::string_view items);
    /// Reads one binary value of type T, byte-swapped if set_swap_bytes(true).
    template <typename T>
    T binary(std::string_view what)
    {
        static_assert(std::is_arithmetic_v<T>);
        if (remaining() < sizeof(T))
            fail("unexpected end of file while reading {} (binary data)", what);
        T value;
        if (m_swap) {
            unsigned char bytes[sizeof(T)];
            for (std::size_t i = 0; i < sizeof(T); ++i)
                bytes[i] = static_cast<unsigned char>(m_text[m_pos + sizeof(T) - 1 - i]);
            std::memcpy(&value, bytes, sizeof(T));
        } else {
            std::memcpy(&value, m_text.data() + m_pos, sizeof(T));
        }
        m_pos += sizeof(T);
        return value;
    }
    /// Skips `bytes` bytes of binary data (bounds checked).
    void skip_bytes(std::uint64_t bytes, std::string_view what);

    /// Parses `token` as an integer; `what` names it in the error ("vertex index").
    long long integer(std::string_view token, std::string_view what) const;
    /// Parses `token` as a finite floating-point number.
    double real(std::string_view token, std::string_view what) const;
    /// Parses a section size: an integer in [0, INT_MAX] (Sinew indexes with int).
    int count(std::string_view token, std::string_view what) const;

    /// Throws InputError(file(), line(), problem).
    [[noreturn]] void fail(const std::string& problem) const;
    /// Throws InputError(file(), line(), fmt::format(format, args...)).
    template <typename... Args>
    [[noreturn]] void fail(fmt::format_string<Args...> format, Args&&... args) const
    {
        fail(fmt::format(format, std::forward<Args>(args)...));
    }

private:
    /// "file" or "line": what an empty token ran into, for messages.
    const char* ending() const;

    std::filesystem::path m_file;
    std::string_view m_text;
    std::size_t m_pos = 0;
    long m_line = 1;
    char m_comment;
    bool m_binary = false;
    bool m_swap = false;
};

/// Whether `token` starts a MEDIT/Gmsh-style keyword (a letter or '$'), as opposed to a number;
/// "nan" and "inf" count as numbers so that they get the non-finite-number message.
bool is_keyword(std::string_view token);

}  // namespace sinew::mesh::detail
