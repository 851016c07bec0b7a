#include <sinew/mesh/tetrahedralize.hpp>

#include <fmt/format.h>

#include <sinew/common/error.hpp>

#ifdef SINEW_HAVE_TETGEN
#include <tetgen.h>
#endif

namespace sinew::mesh {

std::string TetrahedralizeOptions::switches() const
{
    // p: the input is a piecewise linear complex; z: 0-based indices; Q: quiet.
    std::string s = "pzQ";
    if (max_radius_edge_ratio > 0) {
        s += fmt::format("q{:g}", max_radius_edge_ratio);
        if (min_dihedral_degrees > 0) s += fmt::format("/{:g}", min_dihedral_degrees);
    }
    if (max_volume > 0) s += fmt::format("a{:g}", max_volume);
    if (preserve_surface) s += "Y";
    s += fmt::format("O{}", optimization_level);
    return s;
}

bool tetrahedralizer_available()
{
#ifdef SINEW_HAVE_TETGEN
    return true;
#else
    return false;
#endif
}

std::string tetrahedralizer_description()
{
#ifdef SINEW_HAVE_TETGEN
    return "TetGen 1.5 (AGPL-3.0-or-later; this build is a combined work under the AGPL)";
#else
    return "none: this build has no TetGen (configure with -DSINEW_WITH_TETGEN=ON and Debian's "
           "libtet1.5-dev)";
#endif
}

TetMesh tetrahedralize(const SurfaceMesh& surface, const TetrahedralizeOptions& options,
                       const std::filesystem::path& source)
{
    check_closed_surface(surface, source);
    if (options.max_radius_edge_ratio != 0 && options.max_radius_edge_ratio < 1)
        throw Error(fmt::format("the radius-edge ratio bound must be ≥ 1 (or 0 for none), not {}",
                                options.max_radius_edge_ratio));
    if (options.optimization_level < 0 || options.optimization_level > 10)
        throw Error("the optimization level must be in 0–10");
#ifndef SINEW_HAVE_TETGEN
    (void)options;
    throw Error(fmt::format("{}: cannot tetrahedralize the surface: {}", source.string(),
                            tetrahedralizer_description()));
#else
    tetgenio in;
    tetgenio out;
    in.firstnumber = 0;
    in.numberofpoints = surface.num_vertices();
    // tetgenio frees its arrays with delete[] in its destructor.
    in.pointlist = new REAL[3 * static_cast<std::size_t>(in.numberofpoints)];
    for (int i = 0; i < in.numberofpoints; ++i)
        for (int k = 0; k < 3; ++k) in.pointlist[3 * i + k] = surface.V(i, k);
    in.numberoffacets = surface.num_triangles();
    in.facetlist = new tetgenio::facet[static_cast<std::size_t>(in.numberoffacets)];
    in.facetmarkerlist = nullptr;
    for (int f = 0; f < in.numberoffacets; ++f) {
        tetgenio::facet& facet = in.facetlist[f];
        tetgenio::init(&facet);
        facet.numberofpolygons = 1;
        facet.polygonlist = new tetgenio::polygon[1];
        tetgenio::init(&facet.polygonlist[0]);
        facet.polygonlist[0].numberofvertices = 3;
        facet.polygonlist[0].vertexlist = new int[3];
        for (int k = 0; k < 3; ++k) facet.polygonlist[0].vertexlist[k] = surface.F(f, k);
    }
    std::string switches = options.switches();
    try {
        ::tetrahedralize(switches.data(), &in, &out);
    } catch (int code) {
        // terminatetetgen()'s codes (tetgen.h).
        const char* why = code == 1   ? "out of memory"
                          : code == 3 ? "the surface intersects itself"
                          : code == 4 ? "the surface has a feature too small for TetGen's tolerance"
                          : code == 5 ? "two facets of the surface are too close (try preserving the surface)"
                          : code == 10 ? "the input is not a valid piecewise linear complex"
                                       : "TetGen stopped with an internal error";
        throw InputError(source, 0, fmt::format("cannot tetrahedralize the surface (TetGen -{}): {} "
                                                "(code {})", switches, why, code));
    }
    if (out.numberoftetrahedra <= 0 || out.numberofcorners != 4)
        throw InputError(source, 0, "TetGen produced no tetrahedra (is the surface closed?)");
    TetMesh mesh;
    mesh.X.resize(out.numberofpoints, 3);
    for (int i = 0; i < out.numberofpoints; ++i)
        for (int k = 0; k < 3; ++k) mesh.X(i, k) = out.pointlist[3 * i + k];
    mesh.T.resize(out.numberoftetrahedra, 4);
    for (int e = 0; e < out.numberoftetrahedra; ++e)
        for (int k = 0; k < 4; ++k) mesh.T(e, k) = out.tetrahedronlist[4 * e + k];
    mesh.region = VecXi::Zero(out.numberoftetrahedra);
    return mesh;
#endif
}

}  // namespace sinew::mesh
