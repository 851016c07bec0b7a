#include <sinew/simulation/checkpoint.hpp>

#include <cstring>
#include <type_traits>
#include <fstream>
#include <iterator>

#include <fmt/format.h>

#include <sinew/common/atomic_file.hpp>
#include <sinew/common/error.hpp>

namespace sinew::simulation {
namespace {

constexpr char MAGIC[8] = {'S', 'I', 'N', 'E', 'W', 'C', 'K', 'P'};

std::uint64_t fnv1a(std::string_view bytes)
{
    std::uint64_t hash = 14695981039346656037ULL;
    for (const char c : bytes) {
        hash ^= static_cast<unsigned char>(c);
        hash *= 1099511628211ULL;
    }
    return hash;
}

class Writer {
public:
    template <typename T>
    void put(T v)
    {
        static_assert(std::is_trivially_copyable_v<T>);
        m_out.append(reinterpret_cast<const char*>(&v), sizeof v);
    }
    void text(const std::string& s)
    {
        put<std::uint64_t>(s.size());
        m_out += s;
    }
    void vector(const VecX& v)
    {
        put<std::int64_t>(v.size());
        m_out.append(reinterpret_cast<const char*>(v.data()), sizeof(double) * static_cast<std::size_t>(v.size()));
    }
    std::string& bytes() { return m_out; }

private:
    std::string m_out;
};

class Reader {
public:
    Reader(const std::filesystem::path& path, std::string_view bytes) : m_path(path), m_in(bytes) {}
    template <typename T>
    T get(const char* what)
    {
        need(sizeof(T), what);
        T v;
        std::memcpy(&v, m_in.data() + m_pos, sizeof v);
        m_pos += sizeof v;
        return v;
    }
    std::uint64_t count(const char* what)
    {
        const auto n = get<std::uint64_t>(what);
        // Each counted item takes at least a byte: a larger count is damage, not data.
        if (n > m_in.size() - m_pos) fail(fmt::format("{} count {} exceeds the file", what, n));
        return n;
    }
    std::string text(const char* what)
    {
        const std::uint64_t n = count(what);
        std::string s(m_in.substr(m_pos, n));
        m_pos += n;
        return s;
    }
    VecX vector(const char* what)
    {
        const auto n = get<std::int64_t>(what);
        if (n < 0 || static_cast<std::uint64_t>(n) > (m_in.size() - m_pos) / sizeof(double))
            fail(fmt::format("{} of {} values exceeds the file", what, n));
        VecX v(n);
        std::memcpy(v.data(), m_in.data() + m_pos, sizeof(double) * static_cast<std::size_t>(n));
        m_pos += sizeof(double) * static_cast<std::size_t>(n);
        return v;
    }
    std::size_t position() const { return m_pos; }
    [[noreturn]] void fail(const std::string& problem) const
    {
        throw InputError(m_path, 0, fmt::format("byte offset {}: {}", m_pos, problem));
    }

private:
    void need(std::size_t bytes, const char* what)
    {
        if (m_in.size() - m_pos < bytes) fail(fmt::format("the checkpoint ends inside {} (truncated)", what));
    }
    std::filesystem::path m_path;
    std::string_view m_in;
    std::size_t m_pos = 0;
};

}  // namespace

void write_checkpoint(const std::filesystem::path& path, const Checkpoint& c)
{
    Writer w;
    w.bytes().append(MAGIC, sizeof MAGIC);
    w.put<std::uint32_t>(Checkpoint::VERSION);
    w.text(c.integrator);
    w.put<std::int64_t>(c.num_vertices);
    w.vector(c.q);
    w.vector(c.v);
    w.put<double>(c.t);
    w.put<std::int64_t>(c.steps_taken);
    w.put<std::int64_t>(c.frames_written);
    w.put<std::uint64_t>(c.pvd_frames.size());
    for (const auto& [time, name] : c.pvd_frames) {
        w.put<double>(time);
        w.text(name);
    }
    w.put<std::uint64_t>(c.stats_columns.size());
    for (const std::string& column : c.stats_columns) w.text(column);
    w.put<std::uint64_t>(c.stats_rows.size());
    for (const auto& row : c.stats_rows) {
        w.put<std::uint64_t>(row.size());
        for (const std::string& value : row) w.text(value);
    }
    w.put<std::uint64_t>(c.handles.size());
    for (const auto& [id, handle] : c.handles) {
        w.put<std::int64_t>(id);
        w.put<std::int64_t>(handle.vertex);
        for (int k = 0; k < 3; ++k) w.put<double>(handle.target[k]);
        w.put<double>(handle.stiffness);
    }
    w.text(c.integrator_history);
    w.put<std::uint8_t>(c.contact ? 1 : 0);
    if (c.contact) {
        w.put<double>(c.contact->barrier_stiffness);
        w.put<std::uint8_t>(c.contact->had_contact ? 1 : 0);
        w.put<double>(c.contact->previous_min_distance);
        w.put<double>(c.contact->min_distance_seen);
        w.put<std::int64_t>(c.contact->infeasible_evaluations);
    }
    w.put<std::uint64_t>(fnv1a(w.bytes()));
    write_file_atomically(path, w.bytes());
}

Checkpoint read_checkpoint(const std::filesystem::path& path)
{
    std::ifstream file(path, std::ios::binary);
    if (!file) throw InputError(path, 0, "cannot open the checkpoint (does the run folder have checkpoint.bin?)");
    const std::string bytes{std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()};
    if (bytes.size() < sizeof MAGIC + 4 + 8 || std::memcmp(bytes.data(), MAGIC, sizeof MAGIC) != 0)
        throw InputError(path, 0, "not a Sinew checkpoint (no SINEWCKP header)");
    std::uint64_t stored = 0;
    std::memcpy(&stored, bytes.data() + bytes.size() - 8, 8);
    if (stored != fnv1a(std::string_view(bytes).substr(0, bytes.size() - 8)))
        throw InputError(path, 0, "the checkpoint is damaged (its checksum does not match)");

    Reader r(path, std::string_view(bytes).substr(sizeof MAGIC, bytes.size() - sizeof MAGIC - 8));
    const auto version = r.get<std::uint32_t>("the version");
    if (version != Checkpoint::VERSION && version != 1)
        throw InputError(path, 0, fmt::format("checkpoint format version {} (this Sinew reads versions 1 to {})",
                                              version, Checkpoint::VERSION));
    Checkpoint c;
    c.integrator = r.text("the integrator name");
    c.num_vertices = r.get<std::int64_t>("the vertex count");
    c.q = r.vector("the positions");
    c.v = r.vector("the velocities");
    c.t = r.get<double>("the time");
    c.steps_taken = static_cast<int>(r.get<std::int64_t>("the step count"));
    c.frames_written = static_cast<int>(r.get<std::int64_t>("the frame count"));
    for (std::uint64_t i = 0, n = r.count("frame"); i < n; ++i) {
        const double time = r.get<double>("a frame time");
        c.pvd_frames.emplace_back(time, r.text("a frame name"));
    }
    for (std::uint64_t i = 0, n = r.count("stats column"); i < n; ++i) c.stats_columns.push_back(r.text("a column"));
    for (std::uint64_t i = 0, n = r.count("stats row"); i < n; ++i) {
        std::vector<std::string> row;
        for (std::uint64_t k = 0, m = r.count("stats value"); k < m; ++k) row.push_back(r.text("a stats value"));
        c.stats_rows.push_back(std::move(row));
    }
    for (std::uint64_t i = 0, n = r.count("spring handle"); i < n; ++i) {
        const auto id = static_cast<int>(r.get<std::int64_t>("a handle id"));
        energies::SpringHandles::Handle h{};
        h.vertex = static_cast<int>(r.get<std::int64_t>("a handle vertex"));
        for (int k = 0; k < 3; ++k) h.target[k] = r.get<double>("a handle target");
        h.stiffness = r.get<double>("a handle stiffness");
        c.handles[id] = h;
    }
    c.integrator_history = r.text("the integrator history");
    if (version >= 2 && r.get<std::uint8_t>("whether there is a contact state") != 0) {
        Model::ContactState contact;
        contact.barrier_stiffness = r.get<double>("the barrier stiffness");
        contact.had_contact = r.get<std::uint8_t>("whether there was contact") != 0;
        contact.previous_min_distance = r.get<double>("the last step's smallest gap");
        contact.min_distance_seen = r.get<double>("the smallest gap seen");
        contact.infeasible_evaluations = static_cast<long>(r.get<std::int64_t>("the infeasible evaluations"));
        c.contact = contact;
    }
    if (c.q.size() != 3 * c.num_vertices || c.v.size() != c.q.size())
        r.fail(fmt::format("{} positions and {} velocities for {} vertices", c.q.size(), c.v.size(), c.num_vertices));
    return c;
}

}  // namespace sinew::simulation
