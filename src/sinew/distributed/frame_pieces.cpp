#include <sinew/distributed/frame_pieces.hpp>

namespace sinew::distributed {

simulation::FramePiece frame_piece(const Session& session, const DistributedSystem& body)
{
    simulation::FramePiece piece;
    piece.index = session.rank();
    piece.count = session.size();
    piece.elements = body.partition().elements[static_cast<std::size_t>(session.rank())];
    if (session.size() > 1) piece.wait_for_pieces = [&session] { session.barrier(); };
    return piece;
}

}  // namespace sinew::distributed
