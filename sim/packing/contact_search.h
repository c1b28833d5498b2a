// New contacts during a run: pairs that come within reach become frictional contact
// elements (inactive until they touch), disks near a platen get a disk–wall contact. Shared
// by the explicit and the implicit solver.
#pragma once

#include "sim/model/assembly.h"

#include <cstdint>
#include <utility>
#include <vector>

namespace rockdem::sim {

// What the search remembers between searches: part of a run's state (a checkpoint holds it).
struct SearchState {
    double margin = 0.0;
    std::vector<double> x_searched, y_searched;  // positions at the last search
    std::vector<std::int32_t> wall_contact_of;   // [wall × disks + disk]: its wall contact, or −1
    double top_wall_searched = 0.0;
};

// Adds the frictional contacts and disk–wall contacts within reach: the search state of a run
// that starts from `state`. Every pair closer than 2 × margin is a contact element; a new
// search is due once some disk (or the top platen) has moved a margin since.
SearchState start_search(const Model& model, AssemblyState& state);

double platen_moved(const SearchState& search, const AssemblyState& state);   // m, since the last search
double largest_move(const SearchState& search, const AssemblyState& state);   // m, any disk or the top platen

// Adds the frictional contacts and disk–wall contacts that may touch before the next search;
// returns the number of new disk–disk contacts (their indices follow the old ones).
// `adjacency` is of the state's contacts as they are: a pair already in contact is found there
// (a sorted list of every pair took 16 MB at a million disks).
std::int32_t search_contacts(SearchState& search, const Model& model, AssemblyState& state, const Adjacency& adjacency);

}  // namespace rockdem::sim
