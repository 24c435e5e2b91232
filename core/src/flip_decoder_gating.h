// The gating (flip_decoder.cc, "Transitions"): which links may change sign between the previous
// frame and the current one. Links entering the image plane always may; of the links two-state in
// both frames, those that can pass the plane within one frame's motion, nearest the plane first,
// up to max_flips_per_transition and to what a layer can hold. Internal.
#pragma once

#include "flip_decoder_graph.h"

namespace mocap::flip {

// Sets cur.in, the transition prev -> cur (cur's masks are set, its nodes not yet). With
// re-acquisition (`reacquire`), links entering the plane beyond the budget are forgotten rather
// than fixed.
void choose_transition(const Layer& prev, Layer& cur, const SearchContext& ctx, bool reacquire);

}  // namespace mocap::flip
