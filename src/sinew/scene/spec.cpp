#include <sinew/scene/spec.hpp>

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <sinew/common/error.hpp>

namespace sinew::scene {
namespace {

std::string child_path(const std::string& path, const std::string& key) { return path + "/" + key; }

std::string kind_of(const json& value)
{
    switch (value.type()) {
    case json::value_t::null: return "null";
    case json::value_t::object: return "an object";
    case json::value_t::array: return "a list";
    case json::value_t::string: return "a string";
    case json::value_t::boolean: return "a boolean";
    case json::value_t::number_integer:
    case json::value_t::number_unsigned: return "an integer";
    case json::value_t::number_float: return "a number";
    default: return "an unsupported value";
    }
}

/// Levenshtein distance, for "did you mean" hints on misspelt keys.
std::size_t edit_distance(const std::string& a, const std::string& b)
{
    std::vector<std::size_t> row(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
        std::size_t diagonal = row[0];
        row[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j) {
            const std::size_t above = row[j];
            row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
            diagonal = above;
        }
    }
    return row[b.size()];
}

std::string format_bound(double value) { return fmt::format("{}", value); }

}  // namespace

Spec Spec::array(std::string doc, Spec item)
{
    Spec spec(Type::ARRAY, std::move(doc));
    spec.m_item.push_back(std::move(item));
    return spec;
}

Spec& Spec::field(std::string name, Spec spec)
{
    m_fields.emplace_back(std::move(name), std::move(spec));
    return *this;
}

Spec& Spec::required()
{
    m_required = true;
    return *this;
}

Spec& Spec::default_value(json value)
{
    m_default = std::move(value);
    return *this;
}

Spec& Spec::minimum(double bound, bool exclusive)
{
    m_minimum = {bound, exclusive};
    return *this;
}

Spec& Spec::maximum(double bound, bool exclusive)
{
    m_maximum = {bound, exclusive};
    return *this;
}

Spec& Spec::choices(std::vector<std::string> values)
{
    m_choices = std::move(values);
    return *this;
}

Spec& Spec::min_items(std::size_t n)
{
    m_min_items = n;
    return *this;
}

Spec& Spec::exactly_one_of(std::vector<std::string> keys)
{
    m_exactly_one_of = std::move(keys);
    return *this;
}

Spec& Spec::exactly_one_pair_of(std::vector<std::pair<std::string, std::string>> pairs)
{
    m_pairs = std::move(pairs);
    return *this;
}

json Spec::validate(const json& input, const std::string& path) const
{
    auto check_number = [&](double value) {
        if (!std::isfinite(value)) throw SceneError(path, "must be a finite number");
        if (m_minimum) {
            const auto [bound, exclusive] = *m_minimum;
            if (exclusive ? !(value > bound) : !(value >= bound))
                throw SceneError(path, fmt::format("must be {} {}, got {}", exclusive ? ">" : "≥",
                                                   format_bound(bound), value));
        }
        if (m_maximum) {
            const auto [bound, exclusive] = *m_maximum;
            if (exclusive ? !(value < bound) : !(value <= bound))
                throw SceneError(path, fmt::format("must be {} {}, got {}", exclusive ? "<" : "≤",
                                                   format_bound(bound), value));
        }
    };

    switch (m_type) {
    case Type::NUMBER:
        if (!input.is_number()) throw SceneError(path, "expected a number, got " + kind_of(input));
        check_number(input.get<double>());
        return input;
    case Type::INTEGER:
        if (!input.is_number_integer())
            throw SceneError(path, "expected an integer, got " + kind_of(input));
        if (!input.is_number_unsigned() && input.get<long long>() < -2'000'000'000)
            throw SceneError(path, "integer out of range");
        if (input.is_number_unsigned() && input.get<unsigned long long>() > 2'000'000'000ull)
            throw SceneError(path, "integer out of range");
        check_number(input.get<double>());
        return input;
    case Type::BOOLEAN:
        if (!input.is_boolean()) throw SceneError(path, "expected true or false, got " + kind_of(input));
        return input;
    case Type::STRING:
        if (!input.is_string()) throw SceneError(path, "expected a string, got " + kind_of(input));
        if (!m_choices.empty() &&
            std::find(m_choices.begin(), m_choices.end(), input.get<std::string>()) == m_choices.end())
            throw SceneError(path, fmt::format("'{}' is not one of: {}", input.get<std::string>(),
                                               fmt::join(m_choices, ", ")));
        return input;
    case Type::ANY_SCALAR:
        if (!input.is_string() && !input.is_number_integer())
            throw SceneError(path, "expected an integer or a string, got " + kind_of(input));
        return input;
    case Type::FIELD:
        if (input.is_number()) {
            check_number(input.get<double>());
        } else if (input.is_string()) {
            if (input.get<std::string>().find_first_not_of(" \t") == std::string::npos)
                throw SceneError(path, "the expression is empty");
        } else if (input.is_object()) {
            if (input.size() != 1 || !input.contains("cell_data") || !input["cell_data"].is_string())
                throw SceneError(path, "expected {\"cell_data\": \"array name\"}, a number or an expression");
        } else {
            throw SceneError(path, "expected a number, an expression (a string) or {\"cell_data\": \"name\"}, got " +
                                       kind_of(input));
        }
        return input;
    case Type::VEC3: {
        if (!input.is_array() || input.size() != 3)
            throw SceneError(path, "expected a list of 3 numbers [x, y, z], got " +
                                       (input.is_array() ? fmt::format("a list of {}", input.size())
                                                         : kind_of(input)));
        for (std::size_t i = 0; i < 3; ++i) {
            if (!input[i].is_number())
                throw SceneError(child_path(path, std::to_string(i)), "expected a number, got " + kind_of(input[i]));
            if (!std::isfinite(input[i].get<double>()))
                throw SceneError(child_path(path, std::to_string(i)), "must be a finite number");
        }
        return input;
    }
    case Type::ARRAY: {
        if (!input.is_array()) throw SceneError(path, "expected a list, got " + kind_of(input));
        if (input.size() < m_min_items)
            throw SceneError(path, fmt::format("needs at least {} entr{}, got {}", m_min_items,
                                               m_min_items == 1 ? "y" : "ies", input.size()));
        json out = json::array();
        for (std::size_t i = 0; i < input.size(); ++i)
            out.push_back(m_item.front().validate(input[i], child_path(path, std::to_string(i))));
        return out;
    }
    case Type::OBJECT: {
        if (!input.is_object()) throw SceneError(path, "expected an object, got " + kind_of(input));
        for (auto it = input.begin(); it != input.end(); ++it) {
            const bool known = std::any_of(m_fields.begin(), m_fields.end(),
                                           [&](const auto& f) { return f.first == it.key(); });
            if (known) continue;
            std::string hint;
            std::size_t best = 3;
            for (const auto& [name, spec] : m_fields) {
                const std::size_t d = edit_distance(name, it.key());
                if (d < best) {
                    best = d;
                    hint = fmt::format(" (did you mean '{}'?)", name);
                }
            }
            std::vector<std::string> names;
            for (const auto& f : m_fields) names.push_back(f.first);
            throw SceneError(child_path(path, it.key()),
                             fmt::format("unknown key{}; known keys here: {}", hint, fmt::join(names, ", ")));
        }
        if (!m_exactly_one_of.empty()) {
            std::vector<std::string> present;
            for (const auto& key : m_exactly_one_of)
                if (input.contains(key)) present.push_back(key);
            if (present.size() != 1)
                throw SceneError(path, fmt::format("needs exactly one of {}, got {}",
                                                   fmt::join(m_exactly_one_of, ", "),
                                                   present.empty() ? "none" : fmt::format("{}", fmt::join(present, " and "))));
        }
        if (!m_pairs.empty()) {
            int complete = 0;
            std::vector<std::string> names;
            for (const auto& [a, b] : m_pairs) {
                names.push_back(a + " + " + b);
                const bool has_a = input.contains(a), has_b = input.contains(b);
                if (has_a != has_b)
                    throw SceneError(path, fmt::format("'{}' needs '{}' beside it", has_a ? a : b, has_a ? b : a));
                complete += has_a ? 1 : 0;
            }
            if (complete != 1)
                throw SceneError(path, fmt::format("needs exactly one of: {}{}", fmt::join(names, "; or "),
                                                   complete > 1 ? " (several were given)" : ""));
        }
        json out = json::object();
        for (const auto& [name, spec] : m_fields) {
            const std::string sub = child_path(path, name);
            if (input.contains(name))
                out[name] = spec.validate(input.at(name), sub);
            else if (spec.m_required)
                throw SceneError(sub, "required key is missing: " + spec.m_doc);
            else if (spec.m_default)
                out[name] = spec.validate(*spec.m_default, sub);
        }
        return out;
    }
    }
    return input;
}

std::string Spec::type_name() const
{
    switch (m_type) {
    case Type::OBJECT: return "object";
    case Type::NUMBER: return "number";
    case Type::INTEGER: return "integer";
    case Type::BOOLEAN: return "boolean";
    case Type::STRING: return "string";
    case Type::VEC3: return "[x, y, z]";
    case Type::ANY_SCALAR: return "integer or string";
    case Type::FIELD: return "number, expression or {cell_data}";
    case Type::ARRAY: return "list of " + m_item.front().type_name();
    }
    return "";
}

std::string Spec::constraint_text() const
{
    std::vector<std::string> parts;
    if (m_minimum) parts.push_back(fmt::format("{} {}", m_minimum->second ? ">" : "≥", format_bound(m_minimum->first)));
    if (m_maximum) parts.push_back(fmt::format("{} {}", m_maximum->second ? "<" : "≤", format_bound(m_maximum->first)));
    if (!m_choices.empty()) {
        std::vector<std::string> quoted;
        for (const auto& c : m_choices) quoted.push_back("`" + c + "`");
        parts.push_back(fmt::format("one of {}", fmt::join(quoted, ", ")));
    }
    if (m_min_items > 0) parts.push_back(fmt::format("at least {} entries", m_min_items));
    return fmt::format("{}", fmt::join(parts, "; "));
}

void Spec::write_markdown(std::string& out, const std::string& path) const
{
    const Spec* object = this;
    std::string heading = path.empty() ? "/" : path;
    if (m_type == Type::ARRAY && m_item.front().m_type == Type::OBJECT) {
        object = &m_item.front();
        heading += "/[i]";
    }
    if (object->m_type != Type::OBJECT) return;
    out += fmt::format("\n### `{}`\n\n{}\n", heading, object->m_doc);
    if (!object->m_exactly_one_of.empty()) {
        std::vector<std::string> quoted;
        for (const auto& k : object->m_exactly_one_of) quoted.push_back("`" + k + "`");
        out += fmt::format("\nExactly one of {}.\n", fmt::join(quoted, ", "));
    }
    if (!object->m_pairs.empty()) {
        std::vector<std::string> pairs;
        for (const auto& [a, b] : object->m_pairs) pairs.push_back(fmt::format("`{}` with `{}`", a, b));
        out += fmt::format("\nExactly one pair: {}.\n", fmt::join(pairs, "; or "));
    }
    out += "\n| key | type | default | constraints | description |\n|---|---|---|---|---|\n";
    for (const auto& [name, spec] : object->m_fields) {
        std::string default_text = spec.m_required ? "**required**" : "–";
        if (spec.m_default) {
            default_text = spec.m_default->is_object() ? "{}" : "`" + spec.m_default->dump() + "`";
        }
        std::string doc = spec.m_doc;
        std::replace(doc.begin(), doc.end(), '\n', ' ');
        std::string escaped;
        for (char c : doc) escaped += (c == '|') ? std::string("\\|") : std::string(1, c);
        out += fmt::format("| `{}` | {} | {} | {} | {} |\n", name, spec.type_name(), default_text,
                           spec.constraint_text(), escaped);
    }
    const std::string prefix = heading == "/" ? "" : heading;
    for (const auto& [name, spec] : object->m_fields) spec.write_markdown(out, prefix + "/" + name);
}

std::string Spec::markdown(const std::string& title, const std::string& intro) const
{
    std::string out = "# " + title + "\n\n" + intro;
    write_markdown(out, "");
    return out;
}

}  // namespace sinew::scene
