#pragma once
// The "detect" stage: keeps the Verlet list valid.
//
// A rebuild wraps positions into the periodic cell, every sort_every-th rebuild reorders
// the grains by cell (neighbours near in memory), recreates the ghosts and the list, and
// carries the contact history over by grain id. Between rebuilds the near list
// (neighbor/near_list.hpp), the entries the pair loop checks, is re-chosen as the grains move.
#include "granflow/state/world.hpp"

namespace granflow {

// True when some grain moved more than skin/2 since the last build.
bool needs_rebuild(const World& w);
// Chooses w.near from w.list at the current positions (neighbor/near_list.hpp), with the
// configured near skin or, in a fast flow, a wider one (neighbor_update.cpp).
void choose_near(World& w);
// Full rebuild (the next skin when World::skin_max is set, wrap, maybe sort, ghosts, list,
// history, near list).
void rebuild_neighbors(World& w);
// Rebuilds ghosts and list from the stored reference positions without moving or
// reordering any grain: the list of the last build again (used after a restart). Also
// sets World::max_speed from the velocities, as the last step's check had it.
void rebuild_from_reference(World& w, const std::vector<HistoryRecord>& history);
// Refreshes the ghosts of the grains of thread `me`'s share (threading.hpp, grain_share)
// in a parallel region of `team` threads: the force stage's list of them when its split is
// for this team and these ghosts, else every ghost's owner tested against the share.
void refresh_share_ghosts(World& w, int me, int team);
// The detect stage of one step: rebuild if needed, else refresh the ghosts and, if needed,
// re-choose the near list.
void update_neighbors(World& w);

}  // namespace granflow
