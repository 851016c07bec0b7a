#pragma once
/// @file
/// Checkpoints: everything a run needs to continue where it stopped and reach the bit-identical
/// state of an uninterrupted run, in one versioned binary file written atomically.

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <sinew/common/types.hpp>
#include <sinew/energies/spring_handles.hpp>
#include <sinew/simulation/model.hpp>

namespace sinew::simulation {

/// What a checkpoint holds.
struct Checkpoint {
    /// Format version written; read_checkpoint reads it and version 1 (which has no contact
    /// state) and rejects others.
    static constexpr std::uint32_t VERSION = 2;

    std::string integrator;      ///< the scheme's name (must match on resume)
    std::int64_t num_vertices = 0;
    VecX q;                      ///< positions, 3#V
    VecX v;                      ///< velocities, 3#V
    double t = 0;
    int steps_taken = 0;
    int frames_written = 0;      ///< frames 0 … frames_written − 1 exist
    std::vector<std::pair<double, std::string>> pvd_frames;  ///< the .pvd entries so far
    std::vector<std::string> stats_columns;
    std::vector<std::vector<std::string>> stats_rows;
    std::map<int, energies::SpringHandles::Handle> handles;  ///< spring handles by id
    std::string integrator_history;  ///< TimeIntegrator::save_history()
    std::optional<Model::ContactState> contact;  ///< the model's, where it has contact terms (version 2)
};

/// Writes `checkpoint` to `path` atomically: magic "SINEWCKP", the version, the fields in
/// order (native byte order), then an FNV-1a checksum of everything before it.
void write_checkpoint(const std::filesystem::path& path, const Checkpoint& checkpoint);

/// Reads a checkpoint. Throws InputError(path, 0, …) naming the problem and its byte offset
/// when the file is not a checkpoint, has another version, is truncated or damaged.
Checkpoint read_checkpoint(const std::filesystem::path& path);

}  // namespace sinew::simulation
