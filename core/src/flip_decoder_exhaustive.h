// The exhaustive reference search (flip_decoder.cc): every node of the previous layer against
// every pose and subset of the current one, each pair's cost evaluated in full. It applies the
// same gating, sums and tie-break as the fast search, so both return the same path; it is there
// to check the fast one (mocap bench, tests). Internal.
#pragma once

#include "flip_decoder_graph.h"
#include "flip_decoder_reacquire.h"

namespace mocap::flip {

// Appends the nodes of `cur` (its masks, unary costs and transition set; the previous layer
// scored), each with its cheapest predecessor; with re-acquisition (reach.on) at reach.step per
// changed sign. Reads nothing else of `reach`.
void score_exhaustive(Layer& cur, const SearchContext& ctx, const Reacquisition& reach);

}  // namespace mocap::flip
