#include <sinew/distributed/mpi_ensemble.hpp>

#include <algorithm>

#include <petscsys.h>

#include <sinew/common/error.hpp>

namespace sinew::distributed {

void MpiEnsemble::share(std::span<double> buffers, std::span<const int> sizes) const
{
    const int ranks = size();
    const std::size_t num_tasks = sizes.size();
    std::vector<std::size_t> offsets(num_tasks + 1, 0);
    for (std::size_t k = 0; k < num_tasks; ++k) offsets[k + 1] = offsets[k] + static_cast<std::size_t>(sizes[k]);
    if (offsets[num_tasks] != buffers.size())
        fail("MpiEnsemble::share: {} doubles given for tasks of {} in all", buffers.size(), offsets[num_tasks]);
    // Each rank's tasks, packed in task order, then concatenated in rank order.
    std::vector<int> counts(static_cast<std::size_t>(ranks), 0);
    for (std::size_t k = 0; k < num_tasks; ++k) counts[static_cast<std::size_t>(owner(static_cast<int>(k)))] += sizes[k];
    std::vector<double> mine;
    mine.reserve(static_cast<std::size_t>(counts[static_cast<std::size_t>(rank())]));
    for (std::size_t k = rank(); k < num_tasks; k += static_cast<std::size_t>(ranks))
        mine.insert(mine.end(), buffers.begin() + static_cast<std::ptrdiff_t>(offsets[k]),
                    buffers.begin() + static_cast<std::ptrdiff_t>(offsets[k + 1]));
    const std::vector<double> all = m_session.gather_all(mine, counts);
    std::size_t position = 0;
    for (int r = 0; r < ranks; ++r)
        for (std::size_t k = static_cast<std::size_t>(r); k < num_tasks; k += static_cast<std::size_t>(ranks)) {
            std::copy(all.begin() + static_cast<std::ptrdiff_t>(position),
                      all.begin() + static_cast<std::ptrdiff_t>(position + static_cast<std::size_t>(sizes[k])),
                      buffers.begin() + static_cast<std::ptrdiff_t>(offsets[k]));
            position += static_cast<std::size_t>(sizes[k]);
        }
}

std::string MpiEnsemble::broadcast(const std::string& text, int root) const
{
    if (root < 0 || root >= size()) fail("MpiEnsemble::broadcast: no rank {} among {}", root, size());
    int length = rank() == root ? static_cast<int>(text.size()) : 0;
    MPI_Bcast(&length, 1, MPI_INT, root, PETSC_COMM_WORLD);
    std::string result = rank() == root ? text : std::string(static_cast<std::size_t>(length), '\0');
    MPI_Bcast(result.data(), length, MPI_CHAR, root, PETSC_COMM_WORLD);
    return result;
}

}  // namespace sinew::distributed
