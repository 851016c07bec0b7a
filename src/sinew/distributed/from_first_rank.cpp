#include <sinew/distributed/from_first_rank.hpp>

#include <cstdint>
#include <string>

namespace sinew::distributed {
namespace {

/// Sends values from rank 0 to the others with the same calls on every rank: rank 0's
/// arguments are read, the others' overwritten.
class FromFirstRank {
public:
    explicit FromFirstRank(const Session& session) : m_session(session) {}

    std::int64_t count(std::int64_t n) const
    {
        m_session.broadcast(&n, sizeof n);
        return n;
    }
    template <typename Matrix>
    void matrix(Matrix& m) const
    {
        const std::int64_t rows = count(m.rows());
        const std::int64_t cols = count(m.cols());
        if (m_session.rank() != 0) m.resize(rows, cols);
        m_session.broadcast(m.data(), sizeof(typename Matrix::Scalar) * static_cast<std::size_t>(rows * cols));
    }
    void text(std::string& s) const
    {
        s.resize(static_cast<std::size_t>(count(static_cast<std::int64_t>(s.size()))));
        m_session.broadcast(s.data(), s.size());
    }
    /// A map's entries, each sent by entry(key, value).
    template <typename Map, typename Entry>
    void map(Map& m, const Entry& entry) const
    {
        const std::int64_t n = count(static_cast<std::int64_t>(m.size()));
        if (m_session.rank() == 0) {
            for (auto& [key, value] : m) {
                typename Map::key_type k = key;
                entry(k, value);
            }
            return;
        }
        m.clear();
        for (std::int64_t i = 0; i < n; ++i) {
            typename Map::key_type key{};
            typename Map::mapped_type value{};
            entry(key, value);
            m.emplace(std::move(key), std::move(value));
        }
    }

private:
    const Session& m_session;
};

}  // namespace

mesh::TetMesh mesh_from_first_rank(const Session& session, const std::function<mesh::TetMesh()>& load)
{
    mesh::TetMesh mesh;
    session.on_first_rank([&] { mesh = load(); });
    const FromFirstRank send(session);
    send.matrix(mesh.X);
    send.matrix(mesh.T);
    send.matrix(mesh.region);
    send.map(mesh.region_names, [&](int& tag, std::string& name) {
        tag = static_cast<int>(send.count(tag));
        send.text(name);
    });
    send.map(mesh.cell_data, [&](std::string& name, VecX& values) {
        send.text(name);
        send.matrix(values);
    });
    send.map(mesh.point_data, [&](std::string& name, MatX& values) {
        send.text(name);
        send.matrix(values);
    });
    return mesh;
}

mesh::SurfaceMesh surface_from_first_rank(const Session& session, const std::function<mesh::SurfaceMesh()>& load)
{
    mesh::SurfaceMesh surface;
    session.on_first_rank([&] { surface = load(); });
    const FromFirstRank send(session);
    send.matrix(surface.V);
    send.matrix(surface.F);
    return surface;
}

simulation::ParameterFile parameter_file_from_first_rank(const Session& session,
                                                         const std::function<simulation::ParameterFile()>& load)
{
    simulation::ParameterFile file;
    session.on_first_rank([&] { file = load(); });
    const FromFirstRank send(session);
    std::string path = file.path.string();
    send.text(path);
    file.path = path;
    send.map(file.columns, [&](std::string& name, VecX& values) {
        send.text(name);
        send.matrix(values);
    });
    return file;
}

}  // namespace sinew::distributed
