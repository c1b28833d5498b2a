// A boundary-value problem (issue 45): a specimen of any shape brought to an in-situ stress by
// tractions on its outline, then excavated — the disks inside a polygon removed and the
// support they gave their neighbours relaxed in stages, each stage brought to equilibrium.
//
// The in-situ stress σ loads each outline disk with σ · ∫ n ds t over its piece of the outline
// (region.h's PerimeterShares): uniform tractions, in equilibrium by construction. The
// installation raises them in `installation_stages` equal steps. An excavation takes the
// removed disks' contact forces and moments on the disks left as the support, removes the
// disks and their contacts, applies the support as external loads and lowers it by
// 1/stages per stage. The explicit solver spreads each stage's change over ramp_steps and then
// steps until the unbalanced-force ratio is below the tolerance; the implicit solver takes each
// stage as one Newton solve of the equilibrium under the loads.
#pragma once

#include "sim/lab/uniaxial_test.h"
#include "sim/model/assembly.h"
#include "sim/packing/region.h"

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace rockdem::sim {

struct StressTensor {
    double xx = 0.0, yy = 0.0, xy = 0.0;  // Pa, tension positive
};

struct ExcavationProtocol {
    StressTensor in_situ;
    int installation_stages = 4;
    Polygon excavation;                  // disks whose initial centre lies inside are removed; empty: none
    int stages = 1;                      // the support drops by 1/stages each
    double tolerance = 1e-4;             // unbalanced-force ratio of an equilibrium
    std::int64_t ramp_steps = 1000;      // explicit: a stage's change of load spread over these steps
    std::int64_t max_stage_steps = 2'000'000;  // explicit: a stage that has not settled by then ends unsettled
};

// One stage brought to equilibrium.
struct ExcavationStage {
    bool excavation = false;         // else the installation
    int stage = 0;                   // from 1
    double load = 0.0;               // installation: fraction of the in-situ stress; excavation: of the support left
    std::int64_t steps = 0;          // explicit steps, or Newton iterations
    double unbalanced_ratio = 0.0;   // at its end
    bool settled = false;
    double seconds = 0.0;            // wall time
    // Cumulative over the run, as the stage ends.
    std::int64_t yielded = 0, softened = 0, broken_tension = 0, broken_shear = 0;
};

struct ExcavationResult {
    std::vector<ExcavationStage> stages;
    std::size_t removed = 0;             // disks excavated
    std::vector<std::int32_t> kept;      // the disks left, by their index before the excavation
    std::vector<std::int32_t> wall;      // the disks left that the removed ones supported (new indices), ascending
    std::vector<Crack> cracks;           // every break (strain: 0), by stage and then contact
    std::int64_t steps = 0;              // all stages
    std::string stopped_because;         // "done", or why it stopped early
    std::int32_t non_finite_disk = -1;
};

// The outline's tractions per disk: σ · ∫ n ds t over each disk's piece (N), and their moment
// about the disk's centre (N m), from the disks' initial positions.
struct DiskLoads {
    std::vector<double> fx, fy, moment;
};
DiskLoads traction_loads(const PerimeterShares& shares, const StressTensor& stress, const DiskModel& disks, double thickness);

// Removes the disks flagged in `removed` with their contacts; the disks left keep their order.
// Returns the kept disks' old indices; `support_*` (sized to the disks left) get the forces
// and moments the removed disks' contacts put on each disk left.
std::vector<std::int32_t> remove_disks(Assembly& assembly, const std::vector<std::uint8_t>& removed, std::vector<double>& support_fx,
                                       std::vector<double>& support_fy, std::vector<double>& support_moment);

// `on_installed` sees the assembly in equilibrium under the in-situ stress, before the excavation.
ExcavationResult run_excavation(Assembly& assembly, const ContactChoice& law, const SolverChoice& solver, const ExcavationProtocol& protocol,
                                const PerimeterShares& outline, const std::function<void(const Assembly&)>& on_installed = {});

}  // namespace rockdem::sim
