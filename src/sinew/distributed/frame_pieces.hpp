#pragma once
/// @file
/// The piece of each output frame a rank writes when a scene asks for per-rank frames
/// (output.distributed_frames = "pieces", docs/distributed.md): the rank's elements, and a
/// barrier so that rank 0 writes the .pvtu only once every piece is in place.
///
/// Example (on every rank):
///     distributed::DistributedSystem body(session, sim.model(), split);
///     sim.set_frame_piece(distributed::frame_piece(session, body));
///     simulation::RunOptions options;
///     options.write_outputs = session.rank() == 0;
///     options.write_frame_piece = true;  // every rank writes its piece
///     sim.run(options);

#include <sinew/distributed/distributed_system.hpp>
#include <sinew/distributed/session.hpp>
#include <sinew/simulation/simulation.hpp>

namespace sinew::distributed {

/// Piece session.rank() of session.size(), with body's elements of that rank.
/// @param session  outlives the simulation's use of the piece (its barrier)
simulation::FramePiece frame_piece(const Session& session, const DistributedSystem& body);

}  // namespace sinew::distributed
