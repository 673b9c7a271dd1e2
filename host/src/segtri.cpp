// Backend-independent parts of the 3D queries.
#include "shared_types.hpp"

namespace vkisect {

std::string_view to_string(SegTriKind kind)
{
    switch (kind) {
    case SegTriKind::disjoint: return "disjoint";
    case SegTriKind::parallel: return "parallel";
    case SegTriKind::coplanar_apart: return "coplanar_apart";
    case SegTriKind::inside: return "inside";
    case SegTriKind::edge: return "edge";
    case SegTriKind::vertex: return "vertex";
    case SegTriKind::coplanar: return "coplanar";
    case SegTriKind::degenerate: return "degenerate";
    }
    return "unknown";
}

} // namespace vkisect
