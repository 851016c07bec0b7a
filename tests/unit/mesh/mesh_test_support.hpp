#pragma once
/// @file
/// Helpers shared by the mesh module's tests: the reference two-tet mesh that the small
/// fixtures encode, a builder of binary Gmsh files, and small file and region helpers.

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <string_view>
#include <utility>

#include <sinew/mesh/tet_mesh.hpp>

namespace sinew::mesh::fixtures {

/// The mesh that two_tets.mesh, two_tets.node/.ele, parametric_41.msh and the generated binary
/// files encode: the unit corner tet and a second tet on its slanted face.
inline Points two_tets_X()
{
    Points X(5, 3);
    X << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 1;
    return X;
}

inline Tets two_tets_T()
{
    Tets T(2, 4);
    T << 0, 1, 2, 3, 1, 2, 3, 4;
    return T;
}

/// Number of tets per region tag.
inline std::map<int, int> region_counts(const TetMesh& mesh)
{
    std::map<int, int> counts;
    for (Eigen::Index t = 0; t < mesh.region.size(); ++t) ++counts[mesh.region(t)];
    return counts;
}

/// Writes `contents` to `path` byte for byte and returns the path.
inline std::filesystem::path write_bytes(const std::filesystem::path& path,
                                         std::string_view contents)
{
    std::ofstream out(path, std::ios::binary);
    out.write(contents.data(), static_cast<std::streamsize>(contents.size()));
    return path;
}

/// Builds binary file contents: text as is, numbers in the chosen byte order.
class Bytes {
public:
    explicit Bytes(bool big_endian = false) : m_big_endian(big_endian) {}

    Bytes& text(std::string_view s)
    {
        m_data += s;
        return *this;
    }
    Bytes& i32(std::int32_t v) { return value(v); }
    Bytes& u64(std::uint64_t v) { return value(v); }
    Bytes& f64(double v) { return value(v); }

    const std::string& str() const { return m_data; }

private:
    template <typename T>
    Bytes& value(T v)
    {
        char bytes[sizeof(T)];
        std::memcpy(bytes, &v, sizeof(T));
        // Tests run on little-endian machines (x86-64, arm64), like the files they emulate.
        if (m_big_endian)
            for (std::size_t i = 0; i < sizeof(T) / 2; ++i)
                std::swap(bytes[i], bytes[sizeof(T) - 1 - i]);
        m_data.append(bytes, sizeof(T));
        return *this;
    }

    bool m_big_endian;
    std::string m_data;
};

/// Gmsh 2.2 binary encoding of the two-tet mesh (physical tags 5 and 6), with a triangle
/// block before the tets to be skipped.
/// @param check  the endianness check integer written after the header
/// @param data_size  the data size written in the header
inline std::string two_tets_msh22_binary(bool big_endian = false, std::int32_t check = 1,
                                         int data_size = 8)
{
    Bytes b(big_endian);
    b.text("$MeshFormat\n2.2 1 " + std::to_string(data_size) + "\n").i32(check);
    b.text("\n$EndMeshFormat\n$Nodes\n5\n");
    const Points X = two_tets_X();
    for (int v = 0; v < 5; ++v) b.i32(v + 1).f64(X(v, 0)).f64(X(v, 1)).f64(X(v, 2));
    b.text("\n$EndNodes\n$Elements\n3\n");
    b.i32(2).i32(1).i32(2);  // one triangle with two tags
    b.i32(1).i32(31).i32(1).i32(1).i32(2).i32(3);
    b.i32(4).i32(2).i32(2);  // two tets with two tags
    b.i32(2).i32(5).i32(1).i32(1).i32(2).i32(3).i32(4);
    b.i32(3).i32(6).i32(1).i32(2).i32(3).i32(4).i32(5);
    b.text("\n$EndElements\n");
    return b.str();
}

/// Gmsh 4.1 binary encoding of the two-tet mesh: one volume entity with physical tag 5, a
/// bounding surface entity with physical tag 31 and one triangle on it.
inline std::string two_tets_msh41_binary(bool big_endian = false)
{
    Bytes b(big_endian);
    b.text("$MeshFormat\n4.1 1 8\n").i32(1).text("\n$EndMeshFormat\n");
    b.text("$PhysicalNames\n2\n2 31 \"skin\"\n3 5 \"jelly\"\n$EndPhysicalNames\n");
    b.text("$Entities\n").u64(0).u64(0).u64(1).u64(1);
    b.i32(1);  // surface 1: bounding box, 1 physical tag, 1 bounding curve
    for (int k = 0; k < 6; ++k) b.f64(k < 3 ? 0.0 : 1.0);
    b.u64(1).i32(31).u64(1).i32(-1);
    b.i32(1);  // volume 1: bounding box, 1 physical tag, 1 bounding surface
    for (int k = 0; k < 6; ++k) b.f64(k < 3 ? 0.0 : 1.0);
    b.u64(1).i32(5).u64(1).i32(1);
    b.text("\n$EndEntities\n$Nodes\n").u64(1).u64(5).u64(1).u64(5);
    b.i32(3).i32(1).i32(0).u64(5);
    for (int v = 0; v < 5; ++v) b.u64(static_cast<std::uint64_t>(v + 1));
    const Points X = two_tets_X();
    for (int v = 0; v < 5; ++v) b.f64(X(v, 0)).f64(X(v, 1)).f64(X(v, 2));
    b.text("\n$EndNodes\n$Elements\n").u64(2).u64(3).u64(1).u64(3);
    b.i32(2).i32(1).i32(2).u64(1).u64(1).u64(1).u64(2).u64(3);
    b.i32(3).i32(1).i32(4).u64(2);
    b.u64(2).u64(1).u64(2).u64(3).u64(4);
    b.u64(3).u64(2).u64(3).u64(4).u64(5);
    b.text("\n$EndElements\n");
    return b.str();
}

}  // namespace sinew::mesh::fixtures
