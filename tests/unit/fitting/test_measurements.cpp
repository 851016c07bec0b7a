// The measurement format (docs/fitting.md): what a good file reads as, a round trip through
// the writer, and bad files that must fail naming the file, the line or the JSON path.

#include <sinew/common/error.hpp>
#include <sinew/fitting/measurements.hpp>
#include <sinew/mesh/box_mesh.hpp>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <ostream>

#include "support/paths.hpp"

namespace sinew::testing {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const char* GOOD_CSV = "id,tet,b0,b1,b2,b3,x,y,z,sigma\nk0,3,0.25,0.25,0.25,0.25,0.1,0.2,0.3,0.001\n";

fs::path write_case(const std::string& name, const std::string& json, const std::string& csv)
{
    const fs::path dir = temp_dir("measurements_" + name);
    std::ofstream(dir / "markers.csv") << csv;
    std::ofstream(dir / "measurements.json") << json;
    return dir / "measurements.json";
}

std::string measurement(const std::string& extra)
{
    return R"({"measurements": [{"name": "p0", "contact": [0, 1, 0], "radius": 0.1, "direction": [0, -2, 0],
              "markers": "markers.csv")" + extra + "}]}";
}

TEST(Measurements, ReadsAGoodFile)
{
    const fs::path path = write_case("good", measurement(R"(, "displacement": 0.01, "force": 1.5, "force_sigma": 0.01)"),
                                     GOOD_CSV);
    const fitting::MeasurementSet set = fitting::read_measurements(path);
    ASSERT_EQ(set.measurements.size(), 1u);
    const fitting::Measurement& m = set.measurements[0];
    EXPECT_EQ(m.name, "p0");
    EXPECT_DOUBLE_EQ(m.direction.y(), -1.0);  // normalized
    EXPECT_DOUBLE_EQ(*m.displacement, 0.01);
    EXPECT_DOUBLE_EQ(*m.force, 1.5);
    ASSERT_EQ(m.markers.size(), 1u);
    EXPECT_EQ(m.markers[0].tet, 3);
    EXPECT_DOUBLE_EQ(m.markers[0].sigma, 0.001);
    EXPECT_EQ(m.markers[0].line, 2);
}

TEST(Measurements, WriteThenReadIsTheSame)
{
    const fs::path path = write_case("roundtrip", measurement(R"(, "displacement": 0.01)"), GOOD_CSV);
    const fitting::MeasurementSet set = fitting::read_measurements(path);
    const fs::path out = temp_dir("measurements_roundtrip_out");
    fitting::write_measurements(out, set);
    const fitting::MeasurementSet again = fitting::read_measurements(out / "measurements.json");
    ASSERT_EQ(again.measurements.size(), 1u);
    EXPECT_EQ(again.measurements[0].markers[0].measured, set.measurements[0].markers[0].measured);
    EXPECT_EQ(again.measurements[0].markers[0].barycentric, set.measurements[0].markers[0].barycentric);
    EXPECT_EQ(*again.measurements[0].displacement, *set.measurements[0].displacement);
}

TEST(Measurements, RestPositionsAreLocatedInTheirTet)
{
    const mesh::TetMesh box = mesh::box_mesh(Vec3(0, 0, 0), Vec3(1, 1, 1), Vec3i(2, 2, 2));
    const fs::path path = write_case("rest", measurement(R"(, "displacement": 0.01)"),
                                     "id,rest_x,rest_y,rest_z,x,y,z,sigma\nk0,0.3,1,0.7,0.3,0.98,0.7,0.001\n"
                                     "k1,5,5,5,0,0,0,0.001\n");
    fitting::MeasurementSet set = fitting::read_measurements(path);
    try {
        fitting::attach_markers(box.X, box.T, set);
        FAIL() << "a rest position far outside the mesh was accepted";
    } catch (const InputError& e) {
        EXPECT_THAT(e.what(), HasSubstr("markers.csv:3"));
        EXPECT_THAT(e.what(), HasSubstr("not on the mesh"));
    }
    set.measurements[0].markers.pop_back();
    fitting::attach_markers(box.X, box.T, set);
    const fitting::Marker& k = set.measurements[0].markers[0];
    Vec3 p = Vec3::Zero();
    for (int a = 0; a < 4; ++a) p += k.barycentric[static_cast<std::size_t>(a)] * box.X.row(box.T(k.tet, a)).transpose();
    EXPECT_NEAR((p - Vec3(0.3, 1, 0.7)).norm(), 0, 1e-12);
}

struct BadCase {
    std::string name;
    std::string json;
    std::string csv;
    std::vector<std::string> expected;  ///< substrings of the message
};

/// ctest shows the case's name instead of its bytes.
void PrintTo(const BadCase& c, std::ostream* os)
{
    *os << c.name;
}

class BadMeasurementFile : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadMeasurementFile, FailsNamingWhereAndWhat)
{
    const BadCase& c = GetParam();
    const fs::path path = write_case("bad_" + c.name, c.json, c.csv);
    try {
        fitting::read_measurements(path);
        FAIL() << "accepted: " << c.json;
    } catch (const InputError& e) {
        for (const std::string& s : c.expected) EXPECT_THAT(e.what(), HasSubstr(s));
    }
}

const std::string D = R"(, "displacement": 0.01)";

INSTANTIATE_TEST_SUITE_P(
    Measurements, BadMeasurementFile,
    ::testing::Values(
        BadCase{"syntax", "{\"measurements\": [\n{\"contact\": [0, 1, 0],,}]}", GOOD_CSV,
                {"measurements.json:2", "not valid JSON"}},
        BadCase{"no_list", R"({"probes": []})", GOOD_CSV, {"measurements.json", "/probes", "unknown key"}},
        BadCase{"empty_list", R"({"measurements": []})", GOOD_CSV, {"/measurements", "non-empty"}},
        BadCase{"unknown_key", measurement(D + R"(, "depth": 1)"), GOOD_CSV, {"/measurements/0/depth", "unknown key"}},
        BadCase{"short_contact", R"({"measurements": [{"contact": [0, 1], "radius": 0.1, "direction": [0, -1, 0],
                 "displacement": 0.01, "markers": "markers.csv"}]})", GOOD_CSV, {"/measurements/0/contact", "3 numbers"}},
        BadCase{"zero_direction", R"({"measurements": [{"contact": [0, 1, 0], "radius": 0.1, "direction": [0, 0, 0],
                 "displacement": 0.01, "markers": "markers.csv"}]})", GOOD_CSV, {"/measurements/0/direction", "zero"}},
        BadCase{"negative_radius", R"({"measurements": [{"contact": [0, 1, 0], "radius": -1, "direction": [0, 1, 0],
                 "displacement": 0.01, "markers": "markers.csv"}]})", GOOD_CSV, {"/measurements/0/radius", "> 0"}},
        BadCase{"no_load", measurement(""), GOOD_CSV, {"/measurements/0", "displacement, a force, or both"}},
        BadCase{"force_without_sigma", measurement(R"(, "force": 2)"), GOOD_CSV, {"/measurements/0/force_sigma", "missing"}},
        BadCase{"string_displacement", measurement(R"(, "displacement": "1 cm")"), GOOD_CSV,
                {"/measurements/0/displacement", "number"}},
        BadCase{"missing_csv", R"({"measurements": [{"contact": [0, 1, 0], "radius": 0.1, "direction": [0, 1, 0],
                 "displacement": 0.01, "markers": "nowhere.csv"}]})", GOOD_CSV, {"nowhere.csv", "cannot open"}},
        BadCase{"missing_column", measurement(D), "id,tet,b0,b1,b2,b3,x,y,sigma\n", {"markers.csv:1", "missing column 'z'"}},
        BadCase{"unknown_column", measurement(D), "id,tet,b0,b1,b2,b3,x,y,z,sigma,w\n", {"markers.csv:1", "unknown column 'w'"}},
        BadCase{"no_location", measurement(D), "id,x,y,z,sigma\nk0,0,0,0,1\n", {"markers.csv:1", "rest-mesh location"}},
        BadCase{"short_row", measurement(D), "id,tet,b0,b1,b2,b3,x,y,z,sigma\nk0,1,0.25,0.25\n", {"markers.csv:2", "4 cells"}},
        BadCase{"bad_number", measurement(D), "id,tet,b0,b1,b2,b3,x,y,z,sigma\nk0,1,0.25,0.25,0.25,0.25,0.1,abc,0,1\n",
                {"markers.csv:2", "column 'y'", "'abc'"}},
        BadCase{"zero_sigma", measurement(D), "id,tet,b0,b1,b2,b3,x,y,z,sigma\nk0,1,0.25,0.25,0.25,0.25,0,0,0,0\n",
                {"markers.csv:2", "sigma must be > 0"}},
        BadCase{"fractional_tet", measurement(D), "id,tet,b0,b1,b2,b3,x,y,z,sigma\nk0,1.5,0.25,0.25,0.25,0.25,0,0,0,1\n",
                {"markers.csv:2", "not a tet index"}},
        BadCase{"duplicate_id", measurement(D),
                "id,tet,b0,b1,b2,b3,x,y,z,sigma\nk0,1,0.25,0.25,0.25,0.25,0,0,0,1\nk0,2,0.25,0.25,0.25,0.25,0,0,0,1\n",
                {"markers.csv:3", "'k0' appears twice"}}),
    [](const ::testing::TestParamInfo<BadCase>& param_info) { return param_info.param.name; });

TEST(Measurements, MarkersThatDoNotFitTheMeshNameTheirLine)
{
    const mesh::TetMesh box = mesh::box_mesh(Vec3(0, 0, 0), Vec3(1, 1, 1), Vec3i(1, 1, 1));
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"k0,99,0.25,0.25,0.25,0.25,0,0,0,1\n", "tet 99 does not exist"},
        {"k0,0,0.5,0.5,0.5,0.5,0,0,0,1\n", "sum to 2"},
        {"k0,0,1.5,-0.5,0,0,0,0,0,1\n", "outside [0, 1]"},
    };
    for (const auto& [row, expected] : cases) {
        const fs::path path = write_case("attach", measurement(D), std::string("id,tet,b0,b1,b2,b3,x,y,z,sigma\n") + row);
        fitting::MeasurementSet set = fitting::read_measurements(path);
        try {
            fitting::attach_markers(box.X, box.T, set);
            FAIL() << "accepted " << row;
        } catch (const InputError& e) {
            EXPECT_THAT(e.what(), HasSubstr("markers.csv:2"));
            EXPECT_THAT(e.what(), HasSubstr(expected));
        }
    }
}

}  // namespace
}  // namespace sinew::testing
