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
    /// A map of named arrays (cell data, point data, parameter columns).
    template <typename Map>
    void named_arrays(Map& m) const
    {
        map(m, [&](std::string& name, auto& values) {
            text(name);
            matrix(values);
        });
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

/// load() on rank 0, then its result sent to every other rank by send_parts(send, value).
template <typename T, typename SendParts>
T loaded_on_first(const Session& session, const std::function<T()>& load, const SendParts& send_parts)
{
    T value;
    session.on_first_rank([&] { value = load(); });
    send_parts(FromFirstRank(session), value);
    return value;
}

}  // namespace

mesh::TetMesh mesh_from_first_rank(const Session& session, const std::function<mesh::TetMesh()>& load)
{
    return loaded_on_first(session, load, [](const FromFirstRank& send, mesh::TetMesh& mesh) {
        send.matrix(mesh.X);
        send.matrix(mesh.T);
        send.matrix(mesh.region);
        send.map(mesh.region_names, [&](int& tag, std::string& name) {
            tag = static_cast<int>(send.count(tag));
            send.text(name);
        });
        send.named_arrays(mesh.cell_data);
        send.named_arrays(mesh.point_data);
    });
}

mesh::SurfaceMesh surface_from_first_rank(const Session& session, const std::function<mesh::SurfaceMesh()>& load)
{
    return loaded_on_first(session, load, [](const FromFirstRank& send, mesh::SurfaceMesh& surface) {
        send.matrix(surface.V);
        send.matrix(surface.F);
    });
}

simulation::ParameterFile parameter_file_from_first_rank(const Session& session,
                                                         const std::function<simulation::ParameterFile()>& load)
{
    return loaded_on_first(session, load, [](const FromFirstRank& send, simulation::ParameterFile& file) {
        std::string path = file.path.string();
        send.text(path);
        file.path = path;
        send.named_arrays(file.columns);
    });
}

}  // namespace sinew::distributed
