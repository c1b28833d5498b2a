#include "workbench/run/specimen.h"

#include "workbench/preset/preset_reader.h"
#include "workbench/system/formatting.h"
#include "sim/packing/deposition.h"
#include "sim/packing/genesis.h"
#include "sim/packing/packing.h"
#include "sim/packing/region.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <map>
#include <mutex>

namespace rockdem::workbench {

namespace {

using Pairs = std::vector<std::pair<std::int32_t, std::int32_t>>;

// Refuses a perturbation that pushes two disks more than the mean radius into each other:
// such a pair is no longer two grains.
void check_overlaps(const Scenario& scenario, int index, const sim::Disks& disks) {
    double mean_radius = 0.0;
    for (double r : disks.radius) mean_radius += r;
    mean_radius /= double(disks.size());
    for (const auto& [i, j] : sim::find_bond_pairs(disks, 0.0)) {
        const double overlap = disks.radius[i] + disks.radius[j] - std::hypot(disks.x[j] - disks.x[i], disks.y[j] - disks.y[i]);
        if (overlap <= mean_radius) continue;
        throw PresetError(scenario.file, "specimen.amplitude",
                          "expected a perturbation that leaves no two disks overlapping by more than R; configuration " +
                              std::to_string(index) + " (seed " + std::to_string(scenario.specimen.perturbation.seed + std::uint64_t(index)) +
                              ") moves disks " + std::to_string(i) + " and " + std::to_string(j) + " " + format_number(std::round(overlap / mean_radius * 100.0) / 100.0) +
                              " R into each other (amplitude " + format_number(scenario.specimen.perturbation.amplitude) +
                              ", radius_scatter " + format_number(scenario.specimen.perturbation.radius_scatter) + "): lower them");
    }
}

double solid_area(const sim::Disks& disks) {
    double solid = 0.0;
    for (double r : disks.radius) solid += std::numbers::pi * r * r;
    return solid;
}

// PFC's genesis takes minutes at a laboratory specimen's size, and a biaxial envelope's
// members, a calibration's runs and a resumed run build the same packing again: each vessel is
// made once per process.
sim::Specimen genesis_once(const sim::GenesisSpec& spec, sim::GenesisReport& report) {
    static std::mutex mutex;
    static std::map<std::vector<double>, std::pair<sim::Specimen, sim::GenesisReport>> made;
    const std::vector<double> key = {spec.width, spec.height, spec.min_radius, spec.max_radius, spec.initial_porosity, spec.isotropic_stress,
                                     double(spec.floater_contacts), spec.contact_modulus, spec.density, spec.thickness, double(spec.seed)};
    const std::lock_guard<std::mutex> lock(mutex);
    auto found = made.find(key);
    if (found == made.end()) {
        sim::GenesisReport fresh;
        sim::Specimen specimen = sim::genesis_packing(spec, &fresh);
        found = made.emplace(key, std::make_pair(std::move(specimen), fresh)).first;
    }
    report = found->second.second;
    return found->second.first;
}

}  // namespace

BuiltSpecimen build_specimen(const Scenario& scenario, int index) {
    const Specimen& spec = scenario.specimen;
    sim::LatticeSpec lattice;
    lattice.lattice = spec.lattice;
    lattice.columns = spec.columns;
    lattice.rows = spec.rows;
    lattice.radius = spec.radius;
    sim::Specimen specimen;
    sim::GenesisReport vessel;
    if (spec.kind == SpecimenKind::genesis) {
        sim::GenesisSpec genesis;
        genesis.width = 2.0 * spec.radius * spec.columns;
        genesis.height = 2.0 * spec.radius * spec.rows;
        genesis.min_radius = spec.radius * (1.0 - spec.radius_spread);
        genesis.max_radius = spec.radius * (1.0 + spec.radius_spread);
        genesis.initial_porosity = spec.initial_porosity;
        genesis.isotropic_stress = spec.isotropic_stress;
        genesis.floater_contacts = spec.floater_contacts;
        genesis.contact_modulus = scenario.material.law == sim::LawKind::parallel_bond ? scenario.material.parallel_bond.contact_modulus
                                                                                       : scenario.material.contact.normal_modulus;
        genesis.density = scenario.material.density;
        genesis.thickness = spec.thickness;
        genesis.seed = spec.perturbation.seed + std::uint64_t(index);
        specimen = genesis_once(genesis, vessel);
    } else if (spec.kind == SpecimenKind::random) {
        // The footprint of the lattice of the same columns × rows.
        sim::DepositionSpec deposition;
        deposition.width = 2.0 * spec.radius * spec.columns;
        deposition.height = 2.0 * spec.radius * spec.rows;
        deposition.mean_radius = spec.radius;
        deposition.radius_spread = spec.radius_spread;
        deposition.seed = spec.perturbation.seed + std::uint64_t(index);
        specimen = sim::deposit_packing(deposition);
    } else {
        specimen = sim::lattice_specimen(lattice);
    }
    if (spec.region) {
        sim::cut_to_region(specimen, *spec.region);
        if (specimen.disks.size() < 2)
            throw PresetError(scenario.file, "specimen.region", "expected a region that holds disks of radius " + format_number(spec.radius, "%.6g") +
                                                                    " m wholly, found " + std::to_string(specimen.disks.size()));
        const sim::Extent box = sim::region_box(*spec.region);
        specimen.width = box.right - box.left;
        specimen.height = specimen.box_height = box.top - box.bottom;
    }
    double disc = 0.0;
    if (scenario.test.kind == TestKind::brazilian) {
        const double room = std::min(specimen.width, specimen.box_height);
        disc = scenario.test.diameter > 0.0 ? scenario.test.diameter : room;
        if (disc > room * (1.0 + 1e-9))
            throw PresetError(scenario.file, "test.diameter", "expected a disc the packing holds, at most " + format_number(room, "%.6g") +
                                                                  " m (the smaller of its width and height), found " + format_number(disc, "%.6g") + " m");
        if (disc < 20.0 * spec.radius)
            throw PresetError(scenario.file, "test.diameter", "expected a disc of 10 disk diameters at least (" + format_number(20.0 * spec.radius, "%.6g") +
                                                                  " m); the packing holds " + format_number(room, "%.6g") + " m: add columns and rows");
        sim::cut_disc(specimen, disc);
    }
    Pairs lattice_bonds;
    if (spec.kind == SpecimenKind::irregular) {
        lattice_bonds = sim::find_bond_pairs(specimen.disks, spec.bond_tolerance);
        sim::Perturbation p = spec.perturbation;
        p.seed += std::uint64_t(index);
        sim::perturb(specimen, p);
        check_overlaps(scenario, index, specimen.disks);
    }
    BuiltSpecimen built;
    built.porosity = spec.region ? 1.0 - solid_area(specimen.disks) / sim::region_area(*spec.region) : sim::porosity(specimen);
    built.frame = {specimen.width, specimen.height};
    built.disc_diameter = disc;
    const bool platens = scenario.test.loading == Loading::platens;
    if (platens) std::fill(specimen.disks.role.begin(), specimen.disks.role.end(), sim::DiskRole::free);  // every row
    if (disc > 0.0) {
        built.porosity = 1.0 - solid_area(specimen.disks) / (0.25 * std::numbers::pi * disc * disc);
        // σ = F/(L t) with L = π D/2 is the Brazilian tensile stress 2F/(π D t) at the disc's centre.
        built.frame.width = 0.5 * std::numbers::pi * disc;
    }
    built.row = specimen.row;
    Pairs bonds = sim::find_bond_pairs(specimen.disks, spec.bond_tolerance);
    if (!spec.cracks.empty()) bonds = sim::pairs_not_crossing(bonds, specimen.disks, spec.cracks);
    if (spec.kind == SpecimenKind::irregular) {
        Pairs kept, gained, all;
        std::set_intersection(lattice_bonds.begin(), lattice_bonds.end(), bonds.begin(), bonds.end(), std::back_inserter(kept));
        std::set_difference(bonds.begin(), bonds.end(), lattice_bonds.begin(), lattice_bonds.end(), std::back_inserter(gained));
        built.bonds = {lattice_bonds.size(), lattice_bonds.size() - kept.size(), gained.size()};
        if (spec.keep_lattice_bonds) {
            std::set_union(lattice_bonds.begin(), lattice_bonds.end(), bonds.begin(), bonds.end(), std::back_inserter(all));
            bonds = std::move(all);
            built.bonds.lost = 0;
        }
    }
    const double packing_area = specimen.width * specimen.box_height;
    built.assembly.set_disks(std::move(specimen.disks), scenario.material.density, spec.thickness);
    for (const auto& [i, j] : bonds) built.assembly.add_bond(i, j);
    if (spec.kind == SpecimenKind::genesis) {
        const sim::VesselRelease release =
            sim::release_from_vessel(built.assembly, contact_choice(scenario, index), scenario.solver.explicit_settings, packing_area, spec.release_max_steps);
        built.genesis = GenesisSummary{vessel, release};
    }
    if (platens) {
        // They touch the lowest and highest disk surfaces (a genesis packing's once released).
        const sim::DiskModel& m = built.assembly.model.disks;
        double low = 1e300, high = -1e300;
        for (std::size_t k = 0; k < m.size(); ++k) {
            low = std::min(low, m.y0[k] - m.radius[k]);
            high = std::max(high, m.y0[k] + m.radius[k]);
        }
        built.frame.height = high - low;
        built.assembly.add_wall(low, 1.0);
        built.assembly.add_wall(high, -1.0);
    }
    return built;
}

void require_laboratory_test(const Scenario& scenario, const std::string& where) {
    if (scenario.test.kind == TestKind::excavation)
        throw PresetError(scenario.file, "test.kind", "an excavation runs with rockdem run, not in " + where + " (yet): expected a laboratory test");
}

void check_packings(const Scenario& scenario) {
    if (scenario.test.kind == TestKind::excavation) {
        const BuiltSpecimen built = build_specimen(scenario, 0);
        const std::size_t inside = scenario.test.excavation.excavation.empty()
                                       ? 0 : sim::disks_inside(built.assembly.model.disks, scenario.test.excavation.excavation).size();
        if (inside == built.assembly.size())
            throw PresetError(scenario.file, "test.excavation", "expected an excavation that leaves rock around it, and it removes every one of the " +
                                                                     std::to_string(inside) + " disks");
        if (inside == 0 && !scenario.test.excavation.excavation.empty())
            throw PresetError(scenario.file, "test.excavation", "expected an excavation that removes disks, and no disk's centre lies inside it");
        return;
    }
    // A genesis packing's disc is checked when it is built: its vessel's dimensions bound it already.
    if (scenario.specimen.kind == SpecimenKind::genesis) return;
    if (scenario.specimen.kind != SpecimenKind::irregular && scenario.test.kind != TestKind::brazilian) return;
    for (int k = 0; k < scenario.specimen.configurations; ++k) build_specimen(scenario, k);
}

}  // namespace rockdem::workbench
