#include "workbench/preset/scenario_reader.h"

#include "workbench/preset/preset_reader.h"
#include "workbench/preset/region_reader.h"
#include "workbench/system/formatting.h"
#include "render/packing_view.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace rockdem::workbench {

using nlohmann::json;

namespace {

constexpr double max_steps = 5e7;

// Writes an assignment into a preset's document (the reader then checks it with the rest).
void apply_assignment(json& document, const Assignment& a) {
    check_assignment(a);
    json* node = &document;
    std::string walked;
    for (std::size_t start = 0;;) {
        const std::size_t dot = a.path.find('.', start);
        const std::string key = a.path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
        if (node->is_null()) *node = json::object();  // a block the preset left out
        if (!node->is_object())
            throw PresetError(a.origin, a.path, "'" + walked + "' is " + describe_json(*node) + ", not an object");
        walked += (walked.empty() ? "" : ".") + key;
        if (dot == std::string::npos) {
            (*node)[key] = a.value;
            return;
        }
        node = &(*node)[key];
        start = dot + 1;
    }
}

// The registry's entry for a field the reader reads (a field missing there is a bug here).
const Parameter& field_parameter(const ObjectReader& r, const std::string& key) {
    const Parameter* p = find_parameter(r.path_of(key));
    if (!p) throw std::logic_error("the preset reader reads " + r.path_of(key) + ", which parameters.cpp does not list");
    return *p;
}

double number(const ObjectReader& r, const std::string& key) { return r.number(key, field_parameter(r, key).range); }

// What the declaration gives a preset that leaves the field out (a declaration without one is a bug here).
const nlohmann::json& declared_fallback(const ObjectReader& r, const std::string& key) {
    const nlohmann::json& fallback = field_parameter(r, key).fallback;
    if (fallback.is_null()) throw std::logic_error("the preset reader defaults " + r.path_of(key) + ", which parameters.cpp declares without a fallback");
    return fallback;
}

// A number with a default that depends on other fields (the declaration's help says how).
double number_or(const ObjectReader& r, const std::string& key, double fallback) {
    return r.number_or(key, fallback, field_parameter(r, key).range);
}
// The fields below default to their declaration's fallback.
double number_or(const ObjectReader& r, const std::string& key) { return number_or(r, key, declared_fallback(r, key).get<double>()); }

long long integer_or(const ObjectReader& r, const std::string& key) {
    const Range& range = field_parameter(r, key).range;
    return r.integer_or(key, declared_fallback(r, key).get<long long>(), static_cast<long long>(range.min), static_cast<long long>(range.max));
}

bool boolean_or(const ObjectReader& r, const std::string& key) { return r.boolean_or(key, declared_fallback(r, key).get<bool>()); }

std::string text_or(const ObjectReader& r, const std::string& key) { return r.text_or(key, declared_fallback(r, key).get<std::string>()); }

std::string choice_or(const ObjectReader& r, const std::string& key) {
    return r.choice_or(key, field_parameter(r, key).choices, declared_fallback(r, key).get<std::string>());
}

// A field read through its parameter's declaration: its range, and where it goes.
void read_declared(const ObjectReader& r, const std::string& key, Scenario& s) {
    const Parameter& p = field_parameter(r, key);
    p.assign(s, r.number(key, p.range));
}

// b1 … b5 of a branch of the law into `h` (the scenario's field of that branch), checked together.
void read_plastic_function(const ObjectReader& r, Scenario& s, const sim::PlasticFunction& h) {
    for (const char* key : {"b1", "b2", "b3", "b4", "b5"}) read_declared(r, key, s);
    // (α + b5)^b4 must stay finite with a finite slope from α = 0 on.
    if (h.b1 != 0.0 && h.b4 != 0.0 && h.b4 != 1.0) {
        if (h.b4 < 1.0 && h.b5 <= 0.0) r.fail("b5", "expected a number > 0 when b1 ≠ 0 and b4 < 1 (H(0) = b1 b5^b4 and H' must be finite), found " + r.raw("b5").dump());
        if (h.b5 < 0.0) r.fail("b5", "expected a number >= 0 when b1 ≠ 0 (the power of a negative base), found " + r.raw("b5").dump());
    }
    // Within their ranges b1 (α + b5)^b4 may still overflow: over α in [0, 1] it must not.
    for (double alpha : {0.0, 1.0})
        if (!std::isfinite(sim::plastic_function(h, alpha)) || !std::isfinite(sim::plastic_function_slope(h, alpha)))
            r.fail("b4", "expected H(α) = b1 (α + b5)^b4 + b2 α + b3 and its slope finite for α in [0, 1], found " +
                             format_number(sim::plastic_function(h, alpha), "%.6g") + " at α = " + format_number(alpha, "%g") +
                             " (b1 " + format_number(h.b1, "%.6g") + ", b4 " + format_number(h.b4, "%.6g") + ", b5 " + format_number(h.b5, "%.6g") + ")");
    r.finish();
}

template <class Kind>
Kind read_kind(const ObjectReader& r, const std::string& key) {
    return kind_named<Kind>(r.choice(key, kind_names<Kind>()));
}

template <class Kind>
Kind read_kind_or(const ObjectReader& r, const std::string& key, Kind fallback) {
    return kind_named<Kind>(r.choice_or(key, kind_names<Kind>(), kind_name(fallback)));
}
template <class Kind>
Kind read_kind_or(const ObjectReader& r, const std::string& key) {
    return kind_named<Kind>(r.choice_or(key, kind_names<Kind>(), declared_fallback(r, key).get<std::string>()));
}

// The material: every number of the contact law read through its declaration (parameters.cpp),
// in the order the preset's errors name them.
// The parallel bond's block (material.parallel_bond), every number through its declaration;
// a number of the paper's law beside it is refused (it would not be used).
void read_parallel_bond(const ObjectReader& r, Scenario& s) {
    // The block's keys from the law's table; a strength's "mean" and "deviation" in its own block.
    std::vector<std::string> blocks;
    for (const sim::LawNumber& n : sim::parallel_bond_numbers) {
        const std::string key = n.key, block = key.substr(0, key.find('.'));
        if (std::find(blocks.begin(), blocks.end(), block) == blocks.end()) blocks.push_back(block);
    }
    std::string listed;
    for (const std::string& block : blocks) listed += (listed.empty() ? "" : ", ") + block;
    for (const Parameter& p : parameters())
        if (p.law == sim::LawKind::nardin && p.path.find('.', std::string("material.").size()) == std::string::npos) {
            const std::string key = p.path.substr(std::string("material.").size());
            if (r.has(key))
                r.fail(key, "is a number of the paper's law, and material.law is \"parallel_bond\": its numbers are material.parallel_bond's (" + listed + ")");
        }
    for (const char* block : {"tension", "compression", "shear"})
        if (r.has(block)) r.fail(block, "is a block of the paper's law, and material.law is \"parallel_bond\"");
    read_declared(r, "density", s);
    const ObjectReader bond = r.object("parallel_bond");
    for (const std::string& block : blocks) {
        bool nested = false;
        for (const sim::LawNumber& n : sim::parallel_bond_numbers) nested |= std::string(n.key).rfind(block + ".", 0) == 0;
        if (!nested) {
            read_declared(bond, block, s);
            continue;
        }
        const ObjectReader inner = bond.object(block);
        for (const sim::LawNumber& n : sim::parallel_bond_numbers)
            if (const std::string key = n.key; key.rfind(block + ".", 0) == 0) read_declared(inner, key.substr(block.size() + 1), s);
        inner.finish();
    }
    bond.finish();
    r.finish();
}

void read_material(const ObjectReader& r, Scenario& s) {
    s.material.rock = r.text("rock");
    s.material.law = read_kind_or<sim::LawKind>(r, "law");
    if (s.material.law == sim::LawKind::parallel_bond) return read_parallel_bond(r, s);
    if (r.has("parallel_bond"))
        r.fail("parallel_bond", "is the parallel bond's block, and material.law is \"nardin\" (the paper's law, its numbers at material.*): "
                                "set material.law to \"parallel_bond\" to use it");
    sim::ContactParams& c = s.material.contact;
    for (const char* key : {"density", "normal_modulus", "tangential_modulus"}) read_declared(r, key, s);
    const ObjectReader tension = r.object("tension");
    read_declared(tension, "strength", s);
    read_plastic_function(tension, s, c.tension);
    const ObjectReader compression = r.object("compression");
    read_declared(compression, "strength", s);
    read_plastic_function(compression, s, c.compression);
    read_plastic_function(r.object("shear"), s, c.shear);
    for (const char* key : {"cohesion", "friction"}) read_declared(r, key, s);
    c.shear_pressure = shear_pressure_reading(choice_or(r, "shear_pressure"));
    for (const char* key : {"normal_cutoff", "tangential_cutoff"}) read_declared(r, key, s);
    r.finish();
}

// specimen.region (the packing then covers its box: columns and rows follow), cracks and groups.
void read_shapes(const ObjectReader& r, Specimen& s) {
    if (r.has("region")) {
        for (const char* key : {"columns", "rows"})
            if (r.raw_object().contains(key)) r.fail(key, "the region sets the packing's size: leave columns and rows out");
        const ObjectReader region = r.object("region");
        s.region = read_region(region, r.file(), s.radius);
        region.finish();
        if (s.kind == SpecimenKind::irregular) r.fail("kind", "a region is cut from a square, hexagonal, random or genesis packing, not an irregular one");
        const sim::Extent box = sim::region_box(*s.region);
        const double pitch = s.lattice == sim::Lattice::hexagonal && s.kind == SpecimenKind::hexagonal ? std::sqrt(3.0) * s.radius : 2.0 * s.radius;
        const double columns = std::ceil((box.right - box.left) / (2.0 * s.radius)) + 1.0, rows = std::ceil((box.top - box.bottom) / pitch) + 1.0;
        if (columns * rows > 5e7 || columns < 4 || rows < 4)
            r.fail("region", "expected a region between 4 and some 7,000 disks across, found " + format_number(columns, "%.0f") + " × " +
                                 format_number(rows, "%.0f") + " disks of radius " + format_number(s.radius, "%.6g") + " m in its box");
        s.columns = int(columns);
        s.rows = int(rows);
    }
    if (r.has("cracks")) s.cracks = read_polylines(r, "cracks");
    if (r.has("groups")) {
        const ObjectReader groups = r.object("groups");
        for (const auto& [name, shape] : groups.raw_object().items()) {
            groups.has(name);
            if (!shape.is_object()) groups.fail(name, "expected a polygon, circle or rectangle, found " + describe_json(shape));
            const ObjectReader group = groups.object(name);
            s.groups[name] = read_region(group, r.file(), s.radius, true).outline;
            group.finish();
        }
        groups.finish();
    }
}

Specimen read_specimen(const ObjectReader& r) {
    Specimen s;
    s.kind = read_kind<SpecimenKind>(r, "kind");
    s.radius = number_or(r, "radius");
    s.thickness = number_or(r, "thickness");
    if (s.is_assembly()) {
        s.columns = int(integer_or(r, "columns"));
        s.rows = int(integer_or(r, "rows"));
        s.bond_tolerance = number_or(r, "bond_tolerance");
    }
    if (s.kind == SpecimenKind::irregular) {
        s.lattice = read_kind<sim::Lattice>(r, "lattice");
        s.perturbation.seed = std::uint64_t(integer_or(r, "seed"));
        s.perturbation.amplitude = number(r, "amplitude");
        s.keep_lattice_bonds = boolean_or(r, "keep_lattice_bonds");
        s.perturbation.fraction = number_or(r, "fraction");
        s.perturbation.radius_scatter = number_or(r, "radius_scatter");
        s.configurations = int(integer_or(r, "configurations"));
    } else if (s.kind == SpecimenKind::random || s.kind == SpecimenKind::genesis) {
        s.perturbation.seed = std::uint64_t(integer_or(r, "seed"));
        s.radius_spread = number_or(r, "radius_spread");
        s.configurations = int(integer_or(r, "configurations"));
        if (s.kind == SpecimenKind::genesis) {
            s.initial_porosity = number_or(r, "initial_porosity");
            s.isotropic_stress = number_or(r, "isotropic_stress");
            s.floater_contacts = int(integer_or(r, "floater_contacts"));
            s.release_max_steps = integer_or(r, "release_max_steps");
            // The vessel, columns × 2R by rows × 2R, holds more than two of its largest disks across.
            const double fewest = 2.0 * (1.0 + s.radius_spread);
            for (const auto& [key, count] : {std::pair{"columns", s.columns}, std::pair{"rows", s.rows}})
                if (double(count) <= fewest)
                    r.fail(key, std::string("expected more than ") + format_number(fewest) + " for a genesis vessel (more than four R_max = R (1 + " +
                                    "radius_spread) across), found " + std::to_string(count));
        }
    } else {
        s.lattice = s.kind == SpecimenKind::hexagonal ? sim::Lattice::hexagonal : sim::Lattice::square;
    }
    if (s.is_assembly()) read_shapes(r, s);
    r.finish();
    return s;
}

// Both solvers' settings are read whatever the kind: the explicit ones also drive the
// implicit solver's relaxation jumps, and either set serves `compare`.
Solver read_solver(const ObjectReader& r, double max_strain) {
    Solver s;
    s.kind = read_kind<SolverKind>(r, "kind");
    sim::ExplicitSettings& e = s.explicit_settings;
    e.threads = int(integer_or(r, "threads"));
    e.local_damping = number_or(r, "local_damping");
    e.viscous_damping = number_or(r, "viscous_damping");
    e.safety = number_or(r, "safety");
    e.density_scaling = number_or(r, "density_scaling");
    sim::ImplicitSettings& i = s.implicit_settings;
    i.threads = e.threads;
    i.initial_step = r.number_or("initial_step", max_strain / 300.0, {0.0, max_strain, true, false, "strain"});
    i.max_step = r.number_or("max_step", std::max(i.initial_step, max_strain / 100.0), {i.initial_step, max_strain, false, false, "strain, ≥ initial_step"});
    i.min_step = r.number_or("min_step", i.initial_step / 64.0, {0.0, i.initial_step, true, false, "strain, ≤ initial_step"});
    i.opening_step = number_or(r, "opening_step");
    i.force_tolerance = number_or(r, "force_tolerance");
    i.energy_tolerance = number_or(r, "energy_tolerance");
    i.max_iterations = int(integer_or(r, "max_iterations"));
    i.line_search = boolean_or(r, "line_search");
    i.multigrid_unknowns = integer_or(r, "multigrid_unknowns");
    i.relaxation_tolerance = number_or(r, "relaxation_tolerance");
    i.post_peak_relaxation_tolerance = number_or(r, "post_peak_relaxation_tolerance");
    i.min_jump_fraction = number_or(r, "min_jump_fraction");
    i.relaxation_max_steps = integer_or(r, "relaxation_max_steps");
    i.relaxation = e;
    s.compare = boolean_or(r, "compare");
    r.finish();
    return s;
}

std::vector<Family> read_families(const ObjectReader& test) {
    std::vector<Family> families;
    if (!test.has("families")) return families;
    for (const ObjectReader& f : test.objects("families")) {
        Family family;
        family.name = f.text("name");
        for (const ObjectReader& m : f.objects("members")) {
            FamilyMember member;
            member.label = m.text("label");
            const ObjectReader set = m.object("set");
            for (const auto& [path, value] : set.raw_object().items()) {
                set.has(path);
                // Members share the base's loading steps, so their curves line up column by column.
                if (path.rfind("test.", 0) == 0) set.fail(path, "a family varies the material or specimen, not the test");
                const Parameter& p = parameter(path, set.path_of(path));
                if (p.type != ParameterType::number && p.type != ParameterType::integer)
                    set.fail(path, "a family varies numbers; this field holds " + p.expected());
                if (!value.is_number()) set.fail(path, "expected a number, found " + describe_json(value));
                member.values[path] = value.get<double>();
            }
            if (member.values.empty()) m.fail("set", "expected at least one PATH: VALUE override");
            set.finish();
            m.finish();
            family.members.push_back(std::move(member));
        }
        if (family.members.empty()) f.fail("members", "expected at least one member");
        f.finish();
        families.push_back(std::move(family));
    }
    return families;
}

// A boundary-value problem: the in-situ stress on the region's outline, then the excavation.
Test read_excavation(const ObjectReader& r, const Specimen& specimen) {
    Test t;
    t.kind = TestKind::excavation;
    if (!specimen.region)
        r.fail("kind", "an excavation loads a region's outline with the in-situ stress: expected specimen.region (a polygon, circle, rectangle, svg or mask)");
    if (specimen.region->mask)
        r.fail("kind", "an excavation loads the outline of a polygon region (polygon, circle, rectangle or svg); a mask has none to load");
    sim::ExcavationProtocol& p = t.excavation;
    const ObjectReader stress = r.object("in_situ_stress");
    // The preset's compression positive (as rock mechanics states in-situ stresses), the protocol's tension positive.
    p.in_situ = {-number(stress, "xx"), -number(stress, "yy"), -number_or(stress, "xy")};
    stress.finish();
    p.installation_stages = int(integer_or(r, "installation_stages"));
    p.stages = int(integer_or(r, "stages"));
    p.tolerance = number_or(r, "tolerance");
    t.uniaxial.ramp_steps = integer_or(r, "ramp_steps");
    t.uniaxial.max_steps = integer_or(r, "max_steps");
    p.ramp_steps = t.uniaxial.ramp_steps;
    p.max_stage_steps = t.uniaxial.max_steps;
    t.uniaxial.max_strain = 0.01;  // the implicit solver's step sizes are strains; none is taken here
    if (r.has("excavation")) {
        const ObjectReader shape = r.object("excavation");
        p.excavation = read_region(shape, r.file(), specimen.radius, true).outline;
        if (shape.has("circle")) {
            const json& c = shape.raw("circle");
            t.opening_centre = sim::Point{c[0].get<double>(), c[1].get<double>()};
            t.opening_radius = c[2].get<double>();
        }
        shape.finish();
    }
    r.finish();
    return t;
}

Test read_test(const ObjectReader& r, const Material& material, const Specimen& specimen) {
    Test t;
    if (specimen.is_assembly()) {
        t.kind = kind_named<TestKind>(r.choice("kind", {"traction", "compression", "biaxial", "brazilian", "excavation"}));
        if (t.kind == TestKind::excavation) return read_excavation(r, specimen);
        sim::UniaxialProtocol& u = t.uniaxial;
        u.tension = t.kind == TestKind::traction;
        u.strain_rate = number(r, "strain_rate");
        u.max_strain = number(r, "max_strain");
        u.stop_fraction = number_or(r, "stop_fraction", 0.02);
        u.stop_hold_steps = integer_or(r, "stop_hold_steps");
        u.max_steps = integer_or(r, "max_steps");
        u.affine_start = boolean_or(r, "affine_start");
        u.ramp_steps = integer_or(r, "ramp_steps");
        const bool biaxial = t.kind == TestKind::biaxial, brazilian = t.kind == TestKind::brazilian;
        t.loading = read_kind_or(r, "loading", biaxial || brazilian ? Loading::platens : Loading::grips);
        if (t.loading == Loading::platens && !compresses(t.kind))
            r.fail("loading", "platens only push (frictional disk–platen contacts): use grips for traction");
        if (biaxial && t.loading != Loading::platens)
            r.fail("loading", "a biaxial test loads between platens, its sides free to take the confining stress: expected \"platens\"");
        if (brazilian && t.loading != Loading::platens)
            r.fail("loading", "a Brazilian disc is compressed between two flat platens: expected \"platens\"");
        if (brazilian) {
            t.diameter = number_or(r, "diameter", t.diameter);  // 0: the largest disc the packing holds, known once it is built
            if (r.has("diameter") && t.diameter < 20.0 * specimen.radius)
                r.fail("diameter", "expected a disc of 10 disk diameters at least (" + format_number(20.0 * specimen.radius, "%.6g") +
                                       " m for specimen.radius " + format_number(specimen.radius, "%.6g") + " m): a smaller one is a handful of "
                                       "grains, not a specimen; found " + format_number(t.diameter, "%.6g") + " m");
        }
        if (biaxial) {
            // The side contacts of a packing carry about 2 σ3 (force σ3 × 2R t on a contact of width R):
            // at half the crushing strength they yield under the confinement alone.
            // The parallel bond's linear contacts do not crush.
            const Range range = material.law == sim::LawKind::nardin
                                    ? Range{0.0, 0.5 * sim::compression_yield(material.contact, 0.0), false, true,
                                            "Pa (σ3, below half the contacts' compression strength σ_C + H_C(0), which the "
                                            "side contacts reach under the confinement alone)"}
                                    : Range::between(0.0, 1e12, "Pa (σ3)");
            t.confining_stresses = r.numbers_or("confining", range);
            if (t.confining_stresses.empty()) r.fail("confining", "expected the confining stress σ3 (Pa), or a list of them for the envelope");
            u.confining = t.confining_stresses.front();
            u.confinement_tolerance = number_or(r, "confinement_tolerance");
        }
        t.platen_friction = number_or(r, "platen_friction", material.contact.friction);
        t.lateral = read_kind_or<Lateral>(r, "lateral");
        t.post_peak = read_kind_or<PostPeak>(r, "post_peak");
        t.strain_rate = u.strain_rate;
        r.finish();
        return t;
    }
    t.kind = read_kind<TestKind>(r, "kind");
    if (t.kind == TestKind::biaxial || t.kind == TestKind::brazilian)
        r.fail("kind", std::string(t.kind == TestKind::biaxial ? "a biaxial test confines the sides of a packing" : "a Brazilian disc is cut from a packing") +
                           "; the micromodel is one contact element: use a packing (specimen.kind)");
    sim::MicroProtocol& p = t.protocol;
    p.kind = t.kind == TestKind::traction      ? sim::MicroTestKind::traction
             : t.kind == TestKind::compression ? sim::MicroTestKind::compression
             : t.kind == TestKind::shear       ? sim::MicroTestKind::shear
                                               : sim::MicroTestKind::cyclic_traction;
    p.strain_increment = number(r, "strain_increment");
    p.max_strain = number(r, "max_strain");
    if (p.max_strain / p.strain_increment > max_steps)
        r.fail("strain_increment", "expected at most " + std::to_string(long(max_steps)) +
                                       " steps up to max_strain, found " + r.raw("strain_increment").dump() +
                                       " (that is " + std::to_string(p.max_strain / p.strain_increment) + " steps)");
    t.strain_rate = number_or(r, "strain_rate", t.strain_rate);
    p.stop_fraction = number_or(r, "stop_fraction", 0.0);
    if (t.kind == TestKind::cyclic_traction) {
        p.unload_at_strains = r.numbers_or("unload_at_strains", {0.0, p.max_strain, true, true, ""});
        if (p.unload_at_strains.empty()) r.fail("unload_at_strains", "expected at least one strain at which to unload");
        for (std::size_t i = 1; i < p.unload_at_strains.size(); ++i)
            if (p.unload_at_strains[i] <= p.unload_at_strains[i - 1])
                r.fail("unload_at_strains", "expected increasing strains, found " + r.raw("unload_at_strains").dump());
    }
    if (t.kind == TestKind::shear) {
        const double crushing = sim::compression_yield(material.contact, 0.0);
        t.normal_stresses = r.numbers_or("normal_stresses", {0.0, crushing, false, true, "Pa (below the compression strength)"});
        if (t.normal_stresses.empty()) r.fail("normal_stresses", "expected at least one normal stress p (Pa)");
    }
    t.families = read_families(r);
    r.finish();
    return t;
}

Output read_output(const ObjectReader& r) {
    Output o;
    o.record_every = integer_or(r, "record_every");
    o.frames = integer_or(r, "frames");
    o.magnification = number_or(r, "magnification");
    o.field = choice_or(r, "field");
    o.frame_width = int(integer_or(r, "frame_width"));
    o.frame_height = int(integer_or(r, "frame_height"));
    o.laboratory_curve = text_or(r, "laboratory_curve");
    o.post_peak_branches = boolean_or(r, "post_peak_branches");
    o.vtk = boolean_or(r, "vtk");
    r.finish();
    return o;
}

void read_targets(const ObjectReader& r, Scenario& s) {
    s.targets_source = text_or(r, "source");
    for (const auto& [key, value] : r.raw_object().items()) {
        if (key == "source") continue;
        const auto& keys = target_keys();
        if (std::find(keys.begin(), keys.end(), key) == keys.end()) continue;  // finish() names it
        s.targets[key] = r.number(key, Range::any(""));
    }
    r.finish();
}

// A branch whose yield strength is max(0, …) = 0 from the start yields at once: legal, but
// rarely meant (e.g. b3 below −σ), so the run says so.
// What the parallel bond does not run, refused before any work: the micromodel (the paper's
// law's two disks) and the branches drawn against it.
void check_law_support(const std::string& file, const Scenario& s) {
    if (s.material.law != sim::LawKind::parallel_bond) return;
    if (!s.specimen.is_assembly())
        throw PresetError(file, "material.law", "expected \"nardin\" for the micromodel (one element of the paper's law); the parallel bond runs in packings");
    if (s.output.post_peak_branches)
        throw PresetError(file, "output.post_peak_branches", "expected false with material.law \"parallel_bond\": the branches are drawn against the paper's micromodel");
}

std::vector<std::string> degenerate_branches(const Scenario& s) {
    if (s.material.law != sim::LawKind::nardin) return {};  // the paper's branches alone have yield strengths
    const sim::ContactParams& p = s.material.contact;
    const bool assembly = s.specimen.is_assembly();
    const TestKind test = s.test.kind;
    std::vector<std::string> warnings;
    const auto check = [&](bool loaded, const char* block, const char* symbol, double start) {
        if (loaded && start <= 0.0)
            warnings.push_back(std::string(block) + ": the yield strength " + symbol + " = " + format_number(start, "%.6g") +
                               " Pa from the start, floored at 0: the branch is plastic from the first step");
    };
    check(assembly || test == TestKind::traction || test == TestKind::cyclic_traction, "material.tension", "σ_T + H_T(0)",
          p.tension_strength + sim::plastic_function(p.tension, 0.0));
    check(assembly || test == TestKind::compression, "material.compression", "σ_C + H_C(0)",
          p.compression_strength + sim::plastic_function(p.compression, 0.0));
    const std::vector<double> pressures = test == TestKind::shear ? s.test.normal_stresses : std::vector<double>{0.0};
    for (double pressure : pressures)
        check(assembly || test == TestKind::shear, "material.shear", ("ñ(" + format_number(pressure, "%.6g") + " Pa) + H_S(0)").c_str(),
              sim::shear_limit(p, -pressure) + sim::plastic_function(p.shear, 0.0));
    return warnings;
}

Scenario read_scenario(const std::string& file, const json& document) {
    const ObjectReader top(file, document, "");
    Scenario s;
    s.file = file;
    s.name = top.text("name");
    s.description = text_or(top, "description");
    s.source = text_or(top, "source");
    read_material(top.object("material"), s);
    s.specimen = read_specimen(top.object("specimen"));
    s.test = read_test(top.object("test"), s.material, s.specimen);
    if (s.specimen.is_assembly()) {
        s.solver = read_solver(top.object("solver"), s.test.uniaxial.max_strain);
        for (sim::ExplicitSettings* e : {&s.solver.explicit_settings, &s.solver.implicit_settings.relaxation}) {
            e->lateral_grips_fixed = s.test.lateral == Lateral::fixed;
            e->wall_friction = s.test.platen_friction;
        }
        s.solver.implicit_settings.lateral_grips_fixed = s.test.lateral == Lateral::fixed;
        s.solver.implicit_settings.relaxation_strain_rate = s.test.strain_rate;
        s.solver.implicit_settings.wall_friction = s.test.platen_friction;
        s.solver.implicit_settings.homogeneous_post_peak = s.test.post_peak == PostPeak::homogeneous;
        if (s.test.kind == TestKind::biaxial && (s.solver.kind == SolverKind::implicit || s.solver.compare))
            throw PresetError(file, s.solver.compare ? "solver.compare" : "solver.kind",
                              "a biaxial test needs the explicit solver alone: the implicit solver has no force-controlled boundary "
                              "for the confining stress yet");
        if (s.test.post_peak == PostPeak::homogeneous && s.solver.kind != SolverKind::implicit)
            throw PresetError(file, "test.post_peak", "\"homogeneous\" needs solver.kind \"implicit\" (the explicit solver's dynamics "
                                                      "pick the row that localizes), found solver.kind \"" + kind_name(s.solver.kind) + "\"");
    } else if (top.has("solver")) {
        top.fail("solver", "the micromodel is solved exactly by the contact law and takes no solver block; "
                           "found " + describe_json(top.raw("solver")));
    }
    s.output = top.has("output") ? read_output(top.object("output")) : Output{};
    s.test.uniaxial.record_every = s.output.record_every;
    if (!s.output.laboratory_curve.empty()) {
        std::filesystem::path curve = s.output.laboratory_curve;
        if (curve.is_relative()) curve = std::filesystem::path(file).parent_path() / curve;
        std::error_code unreadable;  // a name too long or not a path at all is "no file" too
        if (!std::filesystem::is_regular_file(curve, unreadable))
            throw PresetError(file, "output.laboratory_curve", "expected a CSV file (strain,stress_pa), found no file at " + curve.string());
        s.output.laboratory_curve = curve.string();
        try {
            s.output.laboratory = read_curve_csv(curve.string());
        } catch (const PresetError& e) {
            throw PresetError(file, "output.laboratory_curve", std::string("expected a laboratory curve CSV: ") + e.what());
        }
    }
    if (s.output.frames % s.output.record_every != 0)
        throw PresetError(file, "output.frames", "expected a multiple of output.record_every (" + std::to_string(s.output.record_every) +
                                                     ": frames are drawn at recorded steps), found " + std::to_string(s.output.frames));
    if (s.output.post_peak_branches && (s.specimen.kind != SpecimenKind::square || s.test.loading != Loading::grips))
        throw PresetError(file, "output.post_peak_branches",
                          "expected false unless the specimen is a square packing between grips (the micromodel it is drawn "
                          "against is the square packing's law taken back), found true with specimen.kind \"" + kind_name(s.specimen.kind) +
                              "\" and test.loading \"" + kind_name(s.test.loading) + "\"");
    check_law_support(file, s);
    if (s.output.vtk && !s.specimen.is_assembly())
        throw PresetError(file, "output.vtk", "expected false for a micromodel (two disks: curve.csv holds its whole state), found true");
    if (top.has("targets")) read_targets(top.object("targets"), s);
    top.finish();
    s.document = document;
    s.warnings = degenerate_branches(s);
    return s;
}

}  // namespace

Scenario read_preset(const std::string& name, json document, const std::vector<Assignment>& assignments) {
    for (const Assignment& a : assignments) apply_assignment(document, a);
    try {
        Scenario s = read_scenario(name, document);
        // Every family member must be a valid preset too, before any work starts.
        for (const Family& family : s.test.families)
            for (const FamilyMember& member : family.members) member_scenario(s, family, member);
        return s;
    } catch (const PresetError& e) {
        // A bad value that came from outside the file is reported as such.
        for (const Assignment& a : assignments)
            if (e.path() == a.path) throw PresetError(a.origin, a.path, e.message());
        throw;
    }
}

Scenario parse_scenario(const std::string& name, const std::string& text, const std::vector<Assignment>& assignments) {
    return read_preset(name, parse_json(name, text), assignments);
}

Scenario load_scenario(const std::string& file, const std::vector<Assignment>& assignments) {
    return parse_scenario(file, read_text_file(file, "the preset file"), assignments);
}

Scenario assigned(const Scenario& base, const std::vector<Assignment>& assignments) {
    return read_preset(base.file, base.document, assignments);
}

Scenario member_scenario(const Scenario& base, const Family& family, const FamilyMember& member) {
    const std::string origin = base.file + " (family \"" + family.name + "\", member \"" + member.label + "\")";
    json variant = base.document;
    variant["test"].erase("families");
    for (const auto& [path, value] : member.values) apply_assignment(variant, {path, value, origin});
    return read_scenario(origin, variant);
}

}  // namespace rockdem::workbench
