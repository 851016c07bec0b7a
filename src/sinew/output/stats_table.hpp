#pragma once
/// @file
/// Per-step statistics as a CSV table (one header line, one row per step), rewritten
/// atomically so a reader never sees a half-written row.

#include <filesystem>
#include <string>
#include <vector>

namespace sinew::output {

class StatsTable {
public:
    /// @param columns  column names, in order
    explicit StatsTable(std::vector<std::string> columns);

    /// Appends a row; `values` has one entry per column (numbers as text, see format_value).
    void add_row(std::vector<std::string> values);
    std::size_t num_rows() const { return m_rows.size(); }
    const std::vector<std::string>& columns() const { return m_columns; }
    /// The rows so far, in order (for checkpoints).
    const std::vector<std::vector<std::string>>& rows() const { return m_rows; }

    /// Writes the whole table to `path` atomically.
    void write_csv(const std::filesystem::path& path) const;

    /// Round-trip formatting of a double (17 significant digits, "inf"/"nan" spelt out).
    static std::string format_value(double value);

private:
    std::vector<std::string> m_columns;
    std::vector<std::vector<std::string>> m_rows;
};

}  // namespace sinew::output
