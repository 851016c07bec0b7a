#include <sinew/mesh/boundary_faces.hpp>

#include <algorithm>
#include <array>
#include <climits>
#include <cstdint>
#include <utility>
#include <vector>

#include <tbb/enumerable_thread_specific.h>

#include <sinew/common/error.hpp>
#include <sinew/common/parallel.hpp>

namespace sinew::mesh {
namespace {

// A face keyed by its two larger vertex indices; the smallest one is the bucket it sits in.
struct FaceKey {
    int b;
    int c;
    int face;  // 4 × tet + local face
};

}  // namespace

Triangles boundary_faces(const Tets& T)
{
    const Eigen::Index nt = T.rows();
    if (nt == 0) return Triangles(0, 3);
    if (T.minCoeff() < 0) fail("boundary_faces: the tets hold a negative vertex index");
    const std::size_t num_vertices = static_cast<std::size_t>(T.maxCoeff()) + 1;
    const std::size_t num_faces = 4 * static_cast<std::size_t>(nt);
    if (num_faces > INT_MAX)
        fail("boundary_faces: {} tets are more than this function handles", nt);

    // Bucket the faces by their smallest vertex (a counting sort, O(#T)); equal faces land in
    // the same bucket, and buckets are small (a vertex is the smallest of a few dozen faces),
    // so sorting each one is cheap and cache-friendly, and buckets are sorted in parallel.
    const auto sorted_face = [&](std::size_t f) {
        const Eigen::Index t = static_cast<Eigen::Index>(f / 4);
        const int* local = TET_FACES[f % 4];
        int v[3] = {T(t, local[0]), T(t, local[1]), T(t, local[2])};
        if (v[0] > v[1]) std::swap(v[0], v[1]);
        if (v[1] > v[2]) std::swap(v[1], v[2]);
        if (v[0] > v[1]) std::swap(v[0], v[1]);
        return std::array<int, 3>{v[0], v[1], v[2]};
    };
    // bucket_end[v] ends the run of faces whose smallest vertex is v (it starts where the run
    // of v − 1 ends). Only face ids are bucketed: on large meshes the memory touched, not the
    // arithmetic, is what costs.
    std::vector<int> bucket_end(num_vertices + 1, 0);
    for (std::size_t f = 0; f < num_faces; ++f) ++bucket_end[sorted_face(f)[0] + 1];
    for (std::size_t v = 0; v < num_vertices; ++v) bucket_end[v + 1] += bucket_end[v];
    std::vector<int> bucketed(num_faces);
    for (std::size_t f = 0; f < num_faces; ++f)
        bucketed[bucket_end[sorted_face(f)[0]]++] = static_cast<int>(f);
    // Now bucket_end[v] is where the bucket of v ends: each fill pushed it one bucket forward.

    std::vector<unsigned char> on_boundary(num_faces, 0);
    tbb::enumerable_thread_specific<std::vector<FaceKey>> buffers;
    parallel_for(
        num_vertices,
        [&](std::size_t v) {
            const int first = v == 0 ? 0 : bucket_end[v - 1];
            const int last = bucket_end[v];
            std::vector<FaceKey>& keys = buffers.local();
            keys.clear();
            for (int i = first; i < last; ++i) {
                const auto key = sorted_face(static_cast<std::size_t>(bucketed[i]));
                keys.push_back({key[1], key[2], bucketed[i]});
            }
            std::sort(keys.begin(), keys.end(), [](const FaceKey& x, const FaceKey& y) {
                return x.b != y.b ? x.b < y.b : x.c < y.c;
            });
            for (auto run = keys.begin(); run != keys.end();) {
                auto end = run + 1;
                while (end != keys.end() && end->b == run->b && end->c == run->c) ++end;
                if (end - run == 1) on_boundary[static_cast<std::size_t>(run->face)] = 1;
                run = end;
            }
        },
        1024);

    const auto count = static_cast<Eigen::Index>(
        std::count(on_boundary.begin(), on_boundary.end(), static_cast<unsigned char>(1)));
    Triangles F(count, 3);
    Eigen::Index row = 0;
    for (std::size_t f = 0; f < num_faces; ++f) {
        if (!on_boundary[f]) continue;
        const Eigen::Index t = static_cast<Eigen::Index>(f / 4);
        const int* local = TET_FACES[f % 4];
        F.row(row++) << T(t, local[0]), T(t, local[1]), T(t, local[2]);
    }
    return F;
}

VecXi boundary_vertices(const Tets& T)
{
    const Triangles F = boundary_faces(T);
    if (F.rows() == 0) return VecXi(0);
    std::vector<unsigned char> used(static_cast<std::size_t>(F.maxCoeff()) + 1, 0);
    for (Eigen::Index i = 0; i < F.size(); ++i) used[static_cast<std::size_t>(F.data()[i])] = 1;
    VecXi vertices(std::count(used.begin(), used.end(), static_cast<unsigned char>(1)));
    Eigen::Index n = 0;
    for (std::size_t v = 0; v < used.size(); ++v)
        if (used[v]) vertices(n++) = static_cast<int>(v);
    return vertices;
}

}  // namespace sinew::mesh
