// Random dense polydisperse packings by sequential deposition (Visscher & Bolsterli 1972):
// each disk, of a seeded random radius, is dropped at a random x into a box, falls until it
// touches the floor or a disk, then rolls down over its supports until it rests on two of
// them (or on one and the floor or a side wall). No dynamics: a geometric construction that
// ends with every disk touching at least two others (or the box), and a measured porosity.
#pragma once

#include "sim/packing/packing.h"

#include <cstdint>

namespace rockdem::sim {

struct DepositionSpec {
    double width = 25e-3;          // box width, m
    double height = 50e-3;         // fill height, m
    double mean_radius = 0.5e-3;   // m
    double radius_spread = 0.3;    // radii uniform in mean × [1 − spread, 1 + spread]
    std::uint64_t seed = 1;
};

// Disks below 1.5 mean radii from the floor become the bottom grip, disks within 1.5 mean
// radii of the highest top surface the top grip. `width` and `height` of the result are the
// box width and the distance between the grips' mean centre heights.
Specimen deposit_packing(const DepositionSpec& spec);

}  // namespace rockdem::sim
