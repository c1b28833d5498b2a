// The specimen of a packing preset: its configuration's packing built and bonded, as every
// run, the session and the live workbench start from it.
#pragma once

#include "workbench/preset/scenario.h"
#include "sim/model/assembly.h"
#include "sim/lab/uniaxial_test.h"
#include "sim/lab/vessel_release.h"
#include "sim/packing/genesis.h"

#include <cstdint>
#include <optional>
#include <vector>

namespace rockdem::workbench {

// How the bonds of an irregular packing differ from those of the lattice it perturbs.
struct BondChange {
    std::size_t lattice = 0;  // bonds the unperturbed lattice has with the same tolerance
    std::size_t lost = 0;     // of those, not bonded after the perturbation
    std::size_t gained = 0;   // bonded pairs that are not lattice bonds
};

// What PFC's material genesis made of a genesis packing (specimen.kind "genesis").
struct GenesisSummary {
    sim::GenesisReport vessel;
    sim::VesselRelease release;
};

struct BuiltSpecimen {
    sim::Assembly assembly;
    sim::SpecimenFrame frame;
    std::vector<std::int32_t> row;  // lattice row of each disk
    double porosity = 0.0;
    BondChange bonds;
    double disc_diameter = 0.0;  // brazilian: D, m
    std::optional<GenesisSummary> genesis;
};

// The packing of `scenario` for configuration `index` (seed + index), bonded. An irregular
// packing whose perturbation makes two disks overlap by more than the mean radius is refused
// (PresetError on specimen.amplitude).
BuiltSpecimen build_specimen(const Scenario& scenario, int index);
// Refuses (PresetError on test.kind) an excavation where a laboratory test between grips or
// platens is run (`where`: "the live workbench", …): `rockdem run` runs it.
void require_laboratory_test(const Scenario& scenario, const std::string& where);
// Builds every configuration's packing, so that one that cannot be built is refused before any run.
void check_packings(const Scenario& scenario);

}  // namespace rockdem::workbench
