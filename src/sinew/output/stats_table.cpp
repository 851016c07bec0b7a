#include <sinew/output/stats_table.hpp>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <sinew/common/atomic_file.hpp>
#include <sinew/common/error.hpp>

namespace sinew::output {

StatsTable::StatsTable(std::vector<std::string> columns) : m_columns(std::move(columns)) {}

void StatsTable::add_row(std::vector<std::string> values)
{
    if (values.size() != m_columns.size())
        fail("stats row has {} values for {} columns", values.size(), m_columns.size());
    m_rows.push_back(std::move(values));
}

void StatsTable::write_csv(const std::filesystem::path& path) const
{
    std::string out = fmt::format("{}\n", fmt::join(m_columns, ","));
    for (const auto& row : m_rows) out += fmt::format("{}\n", fmt::join(row, ","));
    write_file_atomically(path, out);
}

std::string StatsTable::format_value(double value) { return fmt::format("{:.17g}", value); }

}  // namespace sinew::output
