#include <sinew/scene/spatial_expression.hpp>

#include <muParser.h>

#include <sinew/common/error.hpp>

namespace sinew::scene {

// muParser binds variables by address, so they live beside the parser, on the heap, where a
// move of the SpatialExpression leaves them in place.
struct SpatialExpression::Parser {
    mu::Parser parser;
    double x = 0, y = 0, z = 0;
};

SpatialExpression::SpatialExpression(const std::string& text) : m_text(text), m_parser(std::make_unique<Parser>())
{
    try {
        m_parser->parser.DefineVar("x", &m_parser->x);
        m_parser->parser.DefineVar("y", &m_parser->y);
        m_parser->parser.DefineVar("z", &m_parser->z);
        m_parser->parser.SetExpr(text);
        (void)m_parser->parser.Eval();  // parses now, so that syntax errors surface here
    } catch (const mu::Parser::exception_type& e) {
        fail("expression '{}': {} (at character {})", text, e.GetMsg(), e.GetPos() + 1);
    }
}

SpatialExpression::~SpatialExpression() = default;
SpatialExpression::SpatialExpression(SpatialExpression&&) noexcept = default;
SpatialExpression& SpatialExpression::operator=(SpatialExpression&&) noexcept = default;

double SpatialExpression::operator()(const Vec3& p) const
{
    m_parser->x = p.x();
    m_parser->y = p.y();
    m_parser->z = p.z();
    try {
        return m_parser->parser.Eval();
    } catch (const mu::Parser::exception_type& e) {
        fail("expression '{}' at ({}, {}, {}): {}", m_text, p.x(), p.y(), p.z(), e.GetMsg());
    }
}

}  // namespace sinew::scene
