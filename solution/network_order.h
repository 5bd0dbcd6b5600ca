#pragma once
// The order in which a plan lists the tasks of one task network: the IPC
// 2020 HTN verifier matches the ids of a `root` line, and the children of a
// method line, to the network's subtasks in the order written, each to a
// subtask all of whose predecessors are matched already. So a plan must
// list them in a linearization of the network's orderings, whatever the
// format says about "any order"; ipem writes the one that agrees with the
// primitive plan (see docs/plans.md).

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <utility>
#include <vector>

namespace ipem::solution {

// A linearization of subtasks 0..count-1 under `orderings` (pairs
// (before, after) of subtask indices; acyclic, as the reader checks): among
// the subtasks whose predecessors are placed, the one whose subtree's first
// step (`first_step`, in execution order; nullopt for a subtree without
// steps) comes first, subtasks without steps after those with, ties by
// index. For a valid plan this lists the subtasks with steps by their first
// step, as far as the orderings allow anything else.
std::vector<std::size_t> listing_order(
    std::size_t count, std::span<const std::pair<std::uint32_t, std::uint32_t>> orderings,
    std::span<const std::optional<std::size_t>> first_step);

}  // namespace ipem::solution
