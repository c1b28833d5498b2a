#include "scenario.h"

#include "preset_reader.h"
#include "render/packing_view.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace rockdem::workbench {

using nlohmann::json;

template <> const std::vector<std::string>& kind_names<SpecimenKind>() {
    static const std::vector<std::string> names = {"micromodel", "square", "hexagonal", "irregular", "random"};
    return names;
}
template <> const std::vector<std::string>& kind_names<TestKind>() {
    static const std::vector<std::string> names = {"traction", "compression", "cyclic_traction", "shear"};
    return names;
}
template <> const std::vector<std::string>& kind_names<SolverKind>() {
    static const std::vector<std::string> names = {"explicit", "implicit"};
    return names;
}
template <> const std::vector<std::string>& kind_names<Loading>() {
    static const std::vector<std::string> names = {"grips", "platens"};
    return names;
}
template <> const std::vector<std::string>& kind_names<Lateral>() {
    static const std::vector<std::string> names = {"free", "fixed"};
    return names;
}
template <> const std::vector<std::string>& kind_names<PostPeak>() {
    static const std::vector<std::string> names = {"localized", "homogeneous"};
    return names;
}
template <> const std::vector<std::string>& kind_names<sim::Lattice>() {
    static const std::vector<std::string> names = {"square", "hexagonal"};
    return names;
}

double loading_sign(const Scenario& s) { return s.test.kind == TestKind::compression ? -1.0 : 1.0; }

sim::SolverChoice solver_choice(const Scenario& s, bool other) {
    if ((s.solver.kind == SolverKind::implicit) != other) return s.solver.implicit_settings;
    return s.solver.explicit_settings;
}

const std::vector<std::string>& target_keys() {
    static const std::vector<std::string> keys = {
        "young_modulus_pa", "peak_stress_pa", "strain_at_peak", "post_peak_drop_fraction",
        "post_peak_slope_pa", "final_stress_fraction",
    };
    return keys;
}

std::optional<double> curve_metric(const sim::CurveMetrics& m, const std::string& key) {
    if (key == "young_modulus_pa") return m.young_modulus;
    if (key == "peak_stress_pa") return m.peak_stress;
    if (key == "strain_at_peak") return m.strain_at_peak;
    if (key == "post_peak_drop_fraction") return m.drop_fraction;
    if (key == "post_peak_slope_pa") return m.post_peak_slope;
    if (key == "final_stress_fraction") return m.final_fraction;
    return std::nullopt;
}

const std::vector<std::string>& shear_pressure_names() {
    static const std::vector<std::string> names = {"signed", "compression_only", "paper_sign", "magnitude"};
    return names;
}

sim::ShearPressure shear_pressure_reading(const std::string& name) {
    const auto& names = shear_pressure_names();
    return sim::ShearPressure(std::find(names.begin(), names.end(), name) - names.begin());
}

const std::string& shear_pressure_name(sim::ShearPressure reading) { return shear_pressure_names().at(std::size_t(reading)); }

namespace {

constexpr double max_steps = 5e7;

struct Override {
    std::string path;
    std::string value;
    std::string origin;  // "--set PATH=VALUE" or the family member that set it
};

Override parse_override(const std::string& text) {
    const std::size_t eq = text.find('=');
    if (eq == std::string::npos || eq == 0)
        throw PresetError("--set " + text, "", "expected PATH=VALUE, e.g. material.normal_modulus=4.9e9");
    return {text.substr(0, eq), text.substr(eq + 1), "--set " + text};
}

void apply_override(json& document, const Override& o) {
    json* node = &document;
    std::string walked;
    std::size_t start = 0;
    while (true) {
        const std::size_t dot = o.path.find('.', start);
        const std::string key = o.path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
        if (key.empty()) throw PresetError(o.origin, o.path, "empty name in the path");
        if (node->is_null()) *node = json::object();  // a block the preset left out
        if (!node->is_object())
            throw PresetError(o.origin, o.path, "'" + walked + "' is " + describe_json(*node) + ", not an object");
        walked += (walked.empty() ? "" : ".") + key;
        if (dot == std::string::npos) {
            // A value that is not JSON (e.g. a bare word) is taken as a string.
            json value = json::parse(o.value, nullptr, false);
            (*node)[key] = value.is_discarded() ? json(o.value) : value;
            return;
        }
        node = &(*node)[key];
        start = dot + 1;
    }
}

sim::PlasticFunction read_plastic_function(const ObjectReader& r) {
    sim::PlasticFunction h;
    h.b1 = r.number("b1", Range::any("Pa"));
    h.b2 = r.number("b2", Range::any("Pa"));
    h.b3 = r.number("b3", Range::any("Pa"));
    h.b4 = r.number("b4", Range::any(""));
    h.b5 = r.number("b5", Range::any(""));
    // (α + b5)^b4 must stay finite with a finite slope from α = 0 on.
    if (h.b1 != 0.0 && h.b4 != 0.0 && h.b4 != 1.0) {
        if (h.b4 < 1.0 && h.b5 <= 0.0) r.fail("b5", "expected a number > 0 when b1 ≠ 0 and b4 < 1 (H(0) = b1 b5^b4 and H' must be finite), found " + r.raw("b5").dump());
        if (h.b5 < 0.0) r.fail("b5", "expected a number >= 0 when b1 ≠ 0 (the power of a negative base), found " + r.raw("b5").dump());
    }
    r.finish();
    return h;
}

template <class Kind>
Kind read_kind(const ObjectReader& r, const std::string& key) {
    return kind_named<Kind>(r.choice(key, kind_names<Kind>()));
}

template <class Kind>
Kind read_kind_or(const ObjectReader& r, const std::string& key, Kind fallback) {
    return kind_named<Kind>(r.choice_or(key, kind_names<Kind>(), kind_name(fallback)));
}

Material read_material(const ObjectReader& r) {
    Material m;
    m.rock = r.text("rock");
    m.density = r.number("density", Range::positive("kg/m³"));
    sim::ContactParams& c = m.contact;
    c.normal_modulus = r.number("normal_modulus", Range::positive("Pa"));
    c.tangential_modulus = r.number("tangential_modulus", Range::positive("Pa"));
    const ObjectReader tension = r.object("tension");
    c.tension_strength = tension.number("strength", Range::non_negative("Pa"));
    c.tension = read_plastic_function(tension);
    const ObjectReader compression = r.object("compression");
    c.compression_strength = compression.number("strength", Range::non_negative("Pa"));
    c.compression = read_plastic_function(compression);
    c.shear = read_plastic_function(r.object("shear"));
    c.cohesion = r.number("cohesion", Range::non_negative("Pa"));
    c.friction = r.number("friction", Range::between(0.0, 10.0, ""));
    c.shear_pressure = shear_pressure_reading(r.choice_or("shear_pressure", shear_pressure_names(), "compression_only"));
    c.normal_cutoff = r.number("normal_cutoff", Range::positive("m"));
    c.tangential_cutoff = r.number("tangential_cutoff", Range::positive("m"));
    r.finish();
    return m;
}

Specimen read_specimen(const ObjectReader& r) {
    Specimen s;
    s.kind = read_kind<SpecimenKind>(r, "kind");
    s.radius = r.number_or("radius", s.radius, Range::positive("m"));
    s.thickness = r.number_or("thickness", s.thickness, Range::positive("m"));
    if (s.is_assembly()) {
        s.columns = int(r.integer_or("columns", s.columns, 2, 2000));
        s.rows = int(r.integer_or("rows", s.rows, 3, 2000));
        s.bond_tolerance = r.number_or("bond_tolerance", s.bond_tolerance, Range::between(0.0, 1.0, "× R̄"));
    }
    if (s.kind == SpecimenKind::irregular) {
        s.lattice = read_kind<sim::Lattice>(r, "lattice");
        s.perturbation.seed = std::uint64_t(r.integer_or("seed", 1, 0, 1LL << 53));
        s.perturbation.amplitude = r.number("amplitude", Range::between(0.0, 1.0, "× R"));
        s.keep_lattice_bonds = r.boolean_or("keep_lattice_bonds", s.keep_lattice_bonds);
        s.perturbation.fraction = r.number_or("fraction", 1.0, Range::between(0.0, 1.0, ""));
        s.perturbation.radius_scatter = r.number_or("radius_scatter", 0.0, Range::between(0.0, 0.5, "× R"));
        s.configurations = int(r.integer_or("configurations", 1, 1, 100));
    } else if (s.kind == SpecimenKind::random) {
        s.perturbation.seed = std::uint64_t(r.integer_or("seed", 1, 0, 1LL << 53));
        s.radius_spread = r.number_or("radius_spread", s.radius_spread, {0.0, 1.0, false, true, "× R"});
        s.configurations = int(r.integer_or("configurations", 1, 1, 100));
    } else {
        s.lattice = s.kind == SpecimenKind::hexagonal ? sim::Lattice::hexagonal : sim::Lattice::square;
    }
    r.finish();
    return s;
}

// Both solvers' settings are read whatever the kind: the explicit ones also drive the
// implicit solver's relaxation jumps, and either set serves `compare`.
Solver read_solver(const ObjectReader& r, double max_strain) {
    Solver s;
    s.kind = read_kind<SolverKind>(r, "kind");
    sim::ExplicitSettings& e = s.explicit_settings;
    e.threads = int(r.integer_or("threads", e.threads, 1, 256));
    e.local_damping = r.number_or("local_damping", e.local_damping, {0.0, 1.0, false, true, ""});
    e.viscous_damping = r.number_or("viscous_damping", e.viscous_damping, Range::between(0.0, 1.0, "of critical"));
    e.safety = r.number_or("safety", e.safety, {0.0, 1.0, true, false, "of the critical time step"});
    e.density_scaling = r.number_or("density_scaling", e.density_scaling, Range::between(1.0, 1e12, ""));
    sim::ImplicitSettings& i = s.implicit_settings;
    i.threads = e.threads;
    i.initial_step = r.number_or("initial_step", max_strain / 300.0, {0.0, max_strain, true, false, "strain"});
    i.max_step = r.number_or("max_step", std::max(i.initial_step, max_strain / 100.0), {i.initial_step, max_strain, false, false, "strain, ≥ initial_step"});
    i.min_step = r.number_or("min_step", i.initial_step / 64.0, {0.0, i.initial_step, true, false, "strain, ≤ initial_step"});
    i.opening_step = r.number_or("opening_step", i.opening_step, {0.0, 10.0, true, false, "× the contact's elastic-limit opening"});
    i.force_tolerance = r.number_or("force_tolerance", i.force_tolerance, {0.0, 0.1, true, false, "of the contact forces' norm"});
    i.energy_tolerance = r.number_or("energy_tolerance", i.energy_tolerance, {0.0, 0.1, true, false, "of the first iteration's work"});
    i.max_iterations = int(r.integer_or("max_iterations", i.max_iterations, 1, 1000));
    i.line_search = r.boolean_or("line_search", i.line_search);
    i.relaxation = e;
    s.compare = r.boolean_or("compare", false);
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
                if (!value.is_number()) set.fail(path, "expected a number, found " + describe_json(value));
                member.overrides[path] = value.dump();
            }
            if (member.overrides.empty()) m.fail("set", "expected at least one PATH: VALUE override");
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

Test read_test(const ObjectReader& r, const Material& material, const Specimen& specimen) {
    Test t;
    if (specimen.is_assembly()) {
        t.kind = kind_named<TestKind>(r.choice("kind", {"traction", "compression"}));
        sim::UniaxialProtocol& u = t.uniaxial;
        u.tension = t.kind == TestKind::traction;
        u.strain_rate = r.number("strain_rate", Range::positive("1/s"));
        u.max_strain = r.number("max_strain", {0.0, 1.0, true, false, ""});
        u.stop_fraction = r.number_or("stop_fraction", 0.02, {0.0, 1.0, false, true, ""});
        u.stop_hold_steps = r.integer_or("stop_hold_steps", u.stop_hold_steps, 1, 1000000000);
        u.max_steps = r.integer_or("max_steps", u.max_steps, 1, 1000000000000LL);
        u.affine_start = r.boolean_or("affine_start", u.affine_start);
        u.ramp_steps = r.integer_or("ramp_steps", u.ramp_steps, 0, 1000000000);
        t.loading = read_kind_or(r, "loading", Loading::grips);
        if (t.loading == Loading::platens && t.kind != TestKind::compression)
            r.fail("loading", "platens only push (frictional disk–platen contacts): use grips for traction");
        t.platen_friction = r.number_or("platen_friction", material.contact.friction, Range::between(0.0, 10.0, ""));
        t.lateral = read_kind_or(r, "lateral", Lateral::free);
        t.post_peak = read_kind_or(r, "post_peak", t.post_peak);
        t.strain_rate = u.strain_rate;
        r.finish();
        return t;
    }
    t.kind = read_kind<TestKind>(r, "kind");
    sim::MicroProtocol& p = t.protocol;
    p.kind = t.kind == TestKind::traction      ? sim::MicroTestKind::traction
             : t.kind == TestKind::compression ? sim::MicroTestKind::compression
             : t.kind == TestKind::shear       ? sim::MicroTestKind::shear
                                               : sim::MicroTestKind::cyclic_traction;
    p.strain_increment = r.number("strain_increment", {0.0, 1e-2, true, false, ""});
    p.max_strain = r.number("max_strain", {0.0, 1.0, true, false, ""});
    if (p.max_strain / p.strain_increment > max_steps)
        r.fail("strain_increment", "expected at most " + std::to_string(long(max_steps)) +
                                       " steps up to max_strain, found " + r.raw("strain_increment").dump() +
                                       " (that is " + std::to_string(p.max_strain / p.strain_increment) + " steps)");
    t.strain_rate = r.number_or("strain_rate", t.strain_rate, Range::positive("1/s"));
    p.stop_fraction = r.number_or("stop_fraction", 0.0, {0.0, 1.0, false, true, ""});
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
    o.record_every = r.integer_or("record_every", o.record_every, 1, 1000000000);
    o.frames = r.integer_or("frames", o.frames, 0, 1000000000);
    o.magnification = r.number_or("magnification", o.magnification, Range::between(1.0, 1e6, ""));
    o.field = r.choice_or("field", render::field_keys(), o.field);
    o.frame_width = int(r.integer_or("frame_width", o.frame_width, 320, 7680));
    o.frame_height = int(r.integer_or("frame_height", o.frame_height, 240, 4320));
    o.laboratory_curve = r.text_or("laboratory_curve", "");
    o.post_peak_branches = r.boolean_or("post_peak_branches", o.post_peak_branches);
    r.finish();
    return o;
}

void read_targets(const ObjectReader& r, Scenario& s) {
    s.targets_source = r.text_or("source", "");
    for (const auto& [key, value] : r.raw_object().items()) {
        if (key == "source") continue;
        const auto& keys = target_keys();
        if (std::find(keys.begin(), keys.end(), key) == keys.end()) continue;  // finish() names it
        s.targets[key] = r.number(key, Range::any(""));
    }
    r.finish();
}

Scenario read_scenario(const std::string& file, const json& document) {
    const ObjectReader top(file, document, "");
    Scenario s;
    s.file = file;
    s.name = top.text("name");
    s.description = top.text_or("description", "");
    s.source = top.text_or("source", "");
    s.material = read_material(top.object("material"));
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
        if (!std::filesystem::is_regular_file(curve))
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
    if (top.has("targets")) read_targets(top.object("targets"), s);
    top.finish();
    s.document = document.dump(2);
    return s;
}

}  // namespace

Scenario parse_scenario(const std::string& name, const std::string& text, const std::vector<std::string>& overrides) {
    json document = parse_json(name, text);
    std::vector<Override> parsed;
    for (const std::string& o : overrides) parsed.push_back(parse_override(o));
    for (const Override& o : parsed) apply_override(document, o);
    try {
        Scenario s = read_scenario(name, document);
        // Every family member must be a valid preset too, before any work starts.
        for (const Family& family : s.test.families)
            for (const FamilyMember& member : family.members) member_scenario(s, family, member);
        return s;
    } catch (const PresetError& e) {
        // A bad value that came from the command line is reported as such.
        for (const Override& o : parsed)
            if (e.path() == o.path) throw PresetError(o.origin, o.path, e.message());
        throw;
    }
}

Scenario load_scenario(const std::string& file, const std::vector<std::string>& overrides) {
    return parse_scenario(file, read_text_file(file, "the preset file"), overrides);
}

Scenario member_scenario(const Scenario& base, const Family& family, const FamilyMember& member) {
    const std::string origin = base.file + " (family \"" + family.name + "\", member \"" + member.label + "\")";
    json variant = json::parse(base.document);
    variant["test"].erase("families");
    for (const auto& [path, value] : member.overrides) apply_override(variant, {path, value, origin});
    return read_scenario(origin, variant);
}

}  // namespace rockdem::workbench
