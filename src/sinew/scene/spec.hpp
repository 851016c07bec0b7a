#pragma once
/// @file
/// One description of every key of a JSON document — type, default, constraints, doc — that
/// validates input (naming the JSON path of every error), fills in defaults, and generates the
/// reference page. Adding a key to the scene means adding it here, once.
///
/// Example:
///     Spec solver = Spec::object("Newton solver settings.")
///         .field("tolerance", Spec::number("Stopping tolerance.").default_value(1e-8).minimum(0, true))
///         .field("method", Spec::string("Descent method.").choices({"newton", "gradient_descent"})
///                              .default_value("newton"));
///     nlohmann::json filled = solver.validate(input, "/solver");   // throws SceneError

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace sinew::scene {

using nlohmann::json;

class Spec {
public:
    enum class Type { OBJECT, NUMBER, INTEGER, BOOLEAN, STRING, ARRAY, VEC3, ANY_SCALAR, FIELD };

    static Spec object(std::string doc) { return Spec(Type::OBJECT, std::move(doc)); }
    static Spec number(std::string doc) { return Spec(Type::NUMBER, std::move(doc)); }
    static Spec integer(std::string doc) { return Spec(Type::INTEGER, std::move(doc)); }
    static Spec boolean(std::string doc) { return Spec(Type::BOOLEAN, std::move(doc)); }
    static Spec string(std::string doc) { return Spec(Type::STRING, std::move(doc)); }
    /// A list whose entries all follow `item`.
    static Spec array(std::string doc, Spec item);
    /// Three finite numbers [x, y, z].
    static Spec vec3(std::string doc) { return Spec(Type::VEC3, std::move(doc)); }
    /// An integer or a string (e.g. a region given by tag or by name).
    static Spec integer_or_string(std::string doc) { return Spec(Type::ANY_SCALAR, std::move(doc)); }
    /// A per-element quantity: a number (minimum/maximum apply to it), a non-empty string (an
    /// expression of the element centroid x, y, z, checked where it is evaluated), or
    /// {"cell_data": "name"} (a per-element array of the mesh file).
    static Spec scalar_field(std::string doc) { return Spec(Type::FIELD, std::move(doc)); }

    /// Adds a key to an object (keys are documented in the order added).
    Spec& field(std::string name, Spec spec);
    Spec& required();
    Spec& default_value(json value);
    /// Lower bound; `exclusive` makes it strict.
    Spec& minimum(double bound, bool exclusive = false);
    Spec& maximum(double bound, bool exclusive = false);
    /// The only strings accepted.
    Spec& choices(std::vector<std::string> values);
    Spec& min_items(std::size_t n);
    /// An object must have exactly one of these keys.
    Spec& exactly_one_of(std::vector<std::string> keys);
    /// An object must have exactly one of these pairs of keys, both keys of it, and no key of
    /// another pair (e.g. Young's modulus with Poisson's ratio, or μ with λ).
    Spec& exactly_one_pair_of(std::vector<std::pair<std::string, std::string>> pairs);

    /// Validates `input` against this spec and returns it with defaults filled in.
    /// @param path  JSON pointer of `input` in the document, used in error messages
    /// Throws SceneError naming the path of the first problem.
    json validate(const json& input, const std::string& path) const;

    /// Markdown reference: a title, an introduction, one table per object.
    std::string markdown(const std::string& title, const std::string& intro) const;

    Type type() const { return m_type; }
    const std::string& doc() const { return m_doc; }

private:
    Spec(Type type, std::string doc) : m_type(type), m_doc(std::move(doc)) {}
    void write_markdown(std::string& out, const std::string& path) const;
    std::string type_name() const;
    std::string constraint_text() const;

    Type m_type;
    std::string m_doc;
    bool m_required = false;
    std::optional<json> m_default;
    std::optional<std::pair<double, bool>> m_minimum;
    std::optional<std::pair<double, bool>> m_maximum;
    std::vector<std::string> m_choices;
    std::size_t m_min_items = 0;
    std::vector<std::pair<std::string, Spec>> m_fields;
    std::vector<Spec> m_item;  // the array item spec (0 or 1 entries)
    std::vector<std::string> m_exactly_one_of;
    std::vector<std::pair<std::string, std::string>> m_pairs;
};

}  // namespace sinew::scene
