#include "workbench/preset/scenario.h"
#include "workbench/preset/scenario_reader.h"

#include "paper_sets.h"
#include "workbench/preset/parameters.h"
#include "workbench/preset/preset_reader.h"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <fstream>
#include <sstream>

using namespace rockdem;

TEST_SUITE_BEGIN("unit");

namespace {

std::vector<double> fields(const sim::ContactParams& p) {
    std::vector<double> v = {p.normal_modulus, p.tangential_modulus, p.tension_strength, p.compression_strength,
                             p.cohesion, p.friction, p.normal_cutoff, p.tangential_cutoff, double(p.shear_pressure)};
    for (const sim::PlasticFunction& h : {p.tension, p.compression, p.shear}) v.insert(v.end(), {h.b1, h.b2, h.b3, h.b4, h.b5});
    return v;
}

}  // namespace

TEST_CASE("the sim tests' paper sets (sim_params.h) are the bundled presets' contact parameters") {
    CHECK(fields(test::kimachi()) == fields(test::preset("kimachi-sandstone-micro-traction").material.contact));
    CHECK(fields(test::tako()) == fields(test::preset("tako-sandstone-micro-traction").material.contact));
    CHECK(fields(test::akiyoshi()) == fields(test::preset("akiyoshi-marble-micro-traction").material.contact));
    CHECK(fields(test::akiyoshi()) == fields(test::preset("akiyoshi-marble-micro-compression").material.contact));
}

TEST_CASE("every bundled preset validates") {
    int count = 0;
    for (const auto& entry : std::filesystem::directory_iterator(std::string(ROCKDEM_SOURCE_DIR) + "/presets")) {
        if (entry.path().extension() != ".json") continue;
        CAPTURE(entry.path().string());
        CHECK_NOTHROW(workbench::load_scenario(entry.path().string()));
        ++count;
    }
    CHECK(count >= 5);
}

namespace {

// Every leaf of a preset document as PATH -> value (test.families and the shapes as one leaf each).
void leaves(const nlohmann::json& node, const std::string& path, std::map<std::string, nlohmann::json>& out) {
    const workbench::Parameter* declared = workbench::find_parameter(path);
    if (node.is_object() && path != "test.families" && !(declared && declared->type == workbench::ParameterType::shape)) {
        for (const auto& [key, value] : node.items()) leaves(value, path.empty() ? key : path + "." + key, out);
        return;
    }
    out[path] = node;
}

std::vector<std::filesystem::path> bundled_presets() {
    std::vector<std::filesystem::path> files;
    for (const auto& entry : std::filesystem::directory_iterator(std::string(ROCKDEM_SOURCE_DIR) + "/presets"))
        if (entry.path().extension() == ".json") files.push_back(entry.path());
    return files;
}

}  // namespace

TEST_CASE("the parameter registry: every field of every bundled preset is a parameter – and each number's typed value is the file's") {
    std::set<std::string> seen;
    for (const std::filesystem::path& file : bundled_presets()) {
        CAPTURE(file.string());
        const workbench::Scenario s = workbench::load_scenario(file.string());
        std::map<std::string, nlohmann::json> fields;
        leaves(s.document, "", fields);
        for (const auto& [path, value] : fields) {
            CAPTURE(path);
            const workbench::Parameter* p = workbench::find_parameter(path);
            REQUIRE(p != nullptr);
            seen.insert(path);
            if (!p->value) continue;
            const std::optional<double> typed = p->value(s);
            REQUIRE(typed.has_value());
            CHECK(*typed == value.get<double>());
        }
    }
    // The bundled presets use most of the registry: it does not list fields nobody has.
    CHECK(seen.size() * 10 >= workbench::parameters().size() * 7);
}

TEST_CASE("the parameter registry: each word and truth is the scenario's – the file's where it has one, the default the run uses where it has none") {
    for (const std::filesystem::path& file : bundled_presets()) {
        CAPTURE(file.string());
        const workbench::Scenario s = workbench::load_scenario(file.string());
        std::map<std::string, nlohmann::json> fields;
        leaves(s.document, "", fields);
        for (const workbench::Parameter& p : workbench::parameters()) {
            CAPTURE(p.path);
            const auto in_file = fields.find(p.path);
            if (p.type == workbench::ParameterType::choice) {
                REQUIRE(bool(p.word));
                const std::string word = p.word(s);
                CHECK(std::find(p.choices.begin(), p.choices.end(), word) != p.choices.end());
                if (in_file != fields.end()) CHECK(word == in_file->second.get<std::string>());
            } else if (p.type == workbench::ParameterType::boolean) {
                REQUIRE(bool(p.truth));
                if (in_file != fields.end()) CHECK(p.truth(s) == in_file->second.get<bool>());
            }
        }
    }
    // Left out, the defaults the run takes (the live panel once showed "signed" and unchecked boxes for these).
    nlohmann::json document = test::preset("kimachi-sandstone-micro-traction").document;
    document["material"].erase("shear_pressure");
    const workbench::Scenario micro = workbench::read_preset("without shear_pressure", document);
    CHECK(workbench::parameter("material.shear_pressure", "test").word(micro) == "compression_only");
    CHECK(workbench::parameter("solver.line_search", "test").truth(micro));
    CHECK(workbench::parameter("test.affine_start", "test").truth(micro));
    const workbench::Scenario brazilian = test::preset("kimachi-sandstone-regular-brazilian");
    CHECK(workbench::parameter("test.loading", "test").word(brazilian) == "platens");
}

// The declaration's fallback is what the reader takes: each field that has one, left out of a
// preset of a kind it applies to (so it is read there), reads back as that fallback.
TEST_CASE("the parameter registry: each declared default is what a preset that leaves the field out reads") {
    const std::vector<std::string> kinds = {"kimachi-sandstone-micro-traction", "kimachi-sandstone-regular-traction",
                                            "tako-sandstone-irregular-traction", "kimachi-sandstone-random-traction",
                                            "kimachi-sandstone-hexagonal-biaxial", "kimachi-sandstone-regular-brazilian",
                                            "lac-du-bonnet-pfc2d-compression", "kimachi-sandstone-hexagonal-kirsch"};
    int declared = 0, checked = 0;
    for (const workbench::Parameter& p : workbench::parameters()) {
        if (p.fallback.is_null() || p.type == workbench::ParameterType::text) continue;
        ++declared;
        CAPTURE(p.path);
        for (const std::string& name : kinds) {
            const workbench::Scenario with = test::preset(name);
            // Applies to this kind: a number has a value here, a word or a truth is read whatever the kind.
            if (p.value && !p.value(with)) continue;
            nlohmann::json document = with.document;
            nlohmann::json* block = &document;
            const std::string key = p.path.substr(p.path.rfind('.') + 1);
            for (std::size_t from = 0, dot; block && (dot = p.path.find('.', from)) != std::string::npos; from = dot + 1) {
                const auto inner = block->find(p.path.substr(from, dot - from));
                block = inner == block->end() ? nullptr : &*inner;
            }
            if (block) block->erase(key);  // no block: the preset leaves the field out already
            const workbench::Scenario without = workbench::read_preset(name + " without " + p.path, document);
            if (p.value) {
                REQUIRE(p.value(without));
                CHECK(*p.value(without) == p.fallback.get<double>());
            }
            else if (p.word) CHECK(p.word(without) == p.fallback.get<std::string>());
            else CHECK(p.truth(without) == p.fallback.get<bool>());
            ++checked;
            break;
        }
    }
    MESSAGE(checked << " of " << declared << " declared defaults read back");
    CHECK(checked == declared);
    CHECK(declared >= 40);  // 46 today
}

TEST_CASE("the parameter registry: each parameter is taken by the reader – and a value outside its range is refused with the registry's words") {
    const std::vector<std::string> kinds = {"kimachi-sandstone-micro-traction", "kimachi-sandstone-regular-traction",
                                            "tako-sandstone-irregular-traction", "akiyoshi-marble-irregular-compression",
                                            "kimachi-sandstone-random-traction", "kimachi-sandstone-hexagonal-biaxial",
                                            "kimachi-sandstone-regular-brazilian", "parallel-bond-random-traction",
                                            "lac-du-bonnet-pfc2d-compression", "kimachi-sandstone-hexagonal-kirsch"};
    std::vector<workbench::Scenario> presets;
    for (const std::string& name : kinds) presets.push_back(test::preset(name));
    int numbers = 0, taken = 0, refused = 0;
    for (const workbench::Parameter& p : workbench::parameters()) {
        if (!p.value) continue;
        ++numbers;
        CAPTURE(p.path);
        for (const workbench::Scenario& s : presets) {
            const std::optional<double> v = p.value(s);
            if (!v) continue;
            // Its own value, assigned, reads back the same: the reader takes the path.
            const nlohmann::json same = p.type == workbench::ParameterType::integer ? nlohmann::json(static_cast<long long>(*v)) : nlohmann::json(*v);
            CHECK(p.value(workbench::assigned(s, {{p.path, same, "test"}})) == v);
            ++taken;
            if (!std::isfinite(p.range.max)) break;
            const double outside = p.range.max + std::max(1.0, std::abs(p.range.max));
            const nlohmann::json bad = p.type == workbench::ParameterType::integer ? nlohmann::json(static_cast<long long>(outside)) : nlohmann::json(outside);
            try {
                workbench::assigned(s, {{p.path, bad, "--set " + p.path}});
                FAIL("accepted " << bad.dump());
            } catch (const workbench::PresetError& e) {
                CHECK(e.file() == "--set " + p.path);
                CHECK(e.message().find("expected " + p.expected()) == 0);
                ++refused;
            }
            break;
        }
    }
    MESSAGE(taken << " of " << numbers << " numbers taken back, " << refused << " refused out of range");
    CHECK(taken == numbers);  // each applies to one of these presets
    CHECK(refused >= 30);
}

TEST_CASE("the parameter registry: an unknown path is refused with the nearest one – wherever it comes from") {
    const workbench::Scenario s = test::preset("kimachi-sandstone-micro-traction");
    try {
        workbench::assigned(s, {workbench::parse_assignment("material.tension.b22=1", "--vary")});
        FAIL("accepted");
    } catch (const workbench::PresetError& e) {
        CHECK(std::string(e.what()) == "--vary material.tension.b22=1: material.tension.b22: unknown parameter (did you mean "
                                       "\"material.tension.b2\"?); `rockdem parameters` lists them");
    }
    // A text field takes any value as text; a choice names its words.
    CHECK(workbench::parse_assignment("name=123", "--set").value == "123");
    CHECK(workbench::parameter("solver.kind", "test").expected() == "one of \"explicit\", \"implicit\"");
}

namespace {

// The message a bad preset gets, or "" if it was accepted.
std::string refusal(const std::string& text, const std::vector<std::string>& overrides = {}) {
    try {
        workbench::parse_scenario("bad.json", text, workbench::parse_assignments(overrides, "--set"));
    } catch (const workbench::PresetError& e) {
        return e.what();
    }
    return "";
}

std::string preset_text(const std::string& name) {
    std::ifstream in(test::preset_path(name));
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

struct BadInput {
    std::vector<std::string> overrides;
    const char* expected;
};

template <std::size_t N>
void check_refusals(const std::string& good, const BadInput (&cases)[N]) {
    for (const BadInput& c : cases) {
        CAPTURE(c.expected);
        const std::string message = refusal(good, c.overrides);
        CHECK(message.find(c.expected) != std::string::npos);
        if (message.find(c.expected) == std::string::npos) MESSAGE("got: " << message);
    }
}

}  // namespace

TEST_CASE("bad presets are refused with the file – the JSON path – what was expected and what was found") {
    const std::string good = preset_text("kimachi-sandstone-micro-traction");
    REQUIRE(refusal(good).empty());
    const BadInput cases[] = {
        {{"material.normal_modulus=-4.9e9"}, "--set material.normal_modulus=-4.9e9: material.normal_modulus: expected a number in [1000, 1e+14] Pa, found -4.9e+09"},
        {{"material.normal_modulus=\"stiff\""}, "material.normal_modulus: expected a number in [1000, 1e+14] Pa, found the string \"stiff\""},
        {{"material.tension.b4=null"}, "material.tension.b4: expected a number in [-1e+06, 1e+06], found null"},
        {{"material.tension.b5=0"}, "material.tension.b5: expected a number > 0 when b1 ≠ 0 and b4 < 1"},
        {{"material.friction=12"}, "material.friction: expected a number in [0, 10], found 12"},
        {{"material.normal_cutoff=0"}, "material.normal_cutoff: expected a number in [1e-15, 1] m, found 0"},
        {{"material.tension.strenght=3e6"}, "--set material.tension.strenght=3e6: material.tension.strenght: unknown parameter (did you mean \"material.tension.strength\"?); `rockdem parameters` lists them"},
        {{"specimen.kind=sqare"}, "specimen.kind: expected one of \"micromodel\", \"square\", \"hexagonal\", \"irregular\", \"random\", \"genesis\", found \"sqare\" (did you mean \"square\"?)"},
        {{"specimen.kind=square"}, "test.strain_increment: unknown field"},
        {{"test.kind=tracton"}, "test.kind: expected one of \"traction\", \"compression\", \"cyclic_traction\", \"shear\", \"biaxial\", \"brazilian\", \"excavation\", found \"tracton\" (did you mean \"traction\"?)"},
        {{"test.kind=brazilian"}, "test.kind: a Brazilian disc is cut from a packing; the micromodel is one contact element"},
        {{"test.kind=biaxial"}, "test.kind: a biaxial test confines the sides of a packing; the micromodel is one contact element"},
        {{"test.strain_increment=0"}, "test.strain_increment: expected a number in (0, 0.01], found 0"},
        {{"test.strain_increment=1e-12"}, "test.strain_increment: expected at most 50000000 steps up to max_strain"},
        {{"test.max_strain=2"}, "test.max_strain: expected a number in (0, 1], found 2"},
        {{"test.stop_fraction=1"}, "test.stop_fraction: expected a number in [0, 1), found 1"},
        {{"test.kind=shear"}, "test.normal_stresses: expected at least one normal stress p (Pa)"},
        {{"test.kind=shear", "test.normal_stresses=[1e6, 4e7]"}, "test.normal_stresses[1]: expected a number in [0, 3.2e+07) Pa (below the compression strength), found 4e+07"},
        {{"test.kind=cyclic_traction", "test.unload_at_strains=[1e-3, 5e-4]"}, "test.unload_at_strains: expected increasing strains"},
        {{"output.record_every=0"}, "output.record_every: expected an integer in [1, 1000000000], found 0"},
        {{"output.record_every=2.5"}, "output.record_every: expected an integer in [1, 1000000000], found the number 2.5"},
        {{"targets.peak_stres_pa=3e6"}, "targets.peak_stres_pa: unknown parameter (did you mean \"targets.peak_stress_pa\"?)"},
        {{"solver.kind=explicit"}, "solver: the micromodel is solved exactly by the contact law and takes no solver block"},
        {{"material.rock.name=x"}, "--set material.rock.name=x: material.rock.name: unknown parameter (did you mean \"material.rock\"?)"},
        {{"material.tension"}, "--set material.tension: expected PATH=VALUE"},
        {{"test.families=[{\"name\":\"b2\",\"members\":[{\"label\":\"x\",\"set\":{\"test.max_strain\":0.1}}]}]"}, "test.families[0].members[0].set.test.max_strain: a family varies the material or specimen, not the test"},
        {{"test.families=[{\"name\":\"b2\",\"members\":[{\"label\":\"x\",\"set\":{\"material.normal_modulus\":-1}}]}]"}, "bad.json (family \"b2\", member \"x\"): material.normal_modulus: expected a number in [1000, 1e+14] Pa, found -1"},
    };
    check_refusals(good, cases);
}

TEST_CASE("bad assembly presets are refused the same way") {
    const std::string good = preset_text("kimachi-sandstone-regular-traction");
    REQUIRE(refusal(good).empty());
    const BadInput cases[] = {
        {{"solver.kind=implicti"}, "solver.kind: expected one of \"explicit\", \"implicit\", found \"implicti\""},
        {{"solver.max_step=1"}, "solver.max_step: expected a number in"},
        {{"solver.force_tolerance=0"}, "solver.force_tolerance: expected a number in (0, 0.1] of the contact forces' norm, found 0"},
        {{"solver.compare=3"}, "solver.compare: expected"},
        {{"solver.threads=0"}, "solver.threads: expected an integer in [1, 256], found 0"},
        {{"solver.local_damping=1"}, "solver.local_damping: expected a number in [0, 1), found 1"},
        {{"solver.safety=1.5"}, "solver.safety: expected a number in (0, 1] of the critical time step, found 1.5"},
        {{"specimen.columns=1"}, "specimen.columns: expected an integer in [2, 2000], found 1"},
        {{"specimen.kind=irregular"}, "specimen.lattice: missing; expected a value here"},
        {{"specimen.kind=irregular", "specimen.lattice=square"}, "specimen.amplitude: missing; expected a value here"},
        {{"specimen.kind=irregular", "specimen.lattice=square", "specimen.amplitude=1.5"}, "specimen.amplitude: expected a number in [0, 1] × R, found 1.5"},
        {{"material.shear_pressure=tension"}, "material.shear_pressure: expected one of \"signed\", \"compression_only\", \"paper_sign\", \"magnitude\", found \"tension\""},
        {{"test.post_peak=homogeneous"}, "test.post_peak: \"homogeneous\" needs solver.kind \"implicit\""},
        {{"output.post_peak_branches=true", "specimen.kind=hexagonal"}, "output.post_peak_branches: expected false unless the specimen is a square packing"},
        {{"test.kind=shear"}, "test.kind: expected one of \"traction\", \"compression\", \"biaxial\", \"brazilian\", \"excavation\", found \"shear\""},
        {{"test.kind=biaxial"}, "test.confining: expected the confining stress σ3 (Pa), or a list of them for the envelope"},
        {{"test.kind=biaxial", "test.confining=4e7"},
         "test.confining: expected a number in [0, 3.2e+07) Pa (σ3, below half the contacts' compression strength σ_C + H_C(0), which the side "
         "contacts reach under the confinement alone), found 4e+07"},
        {{"test.kind=biaxial", "test.confining=[0, -1e6]"}, "test.confining: expected an array of a number in [0, 1e+12] Pa, found [0,-1000000.0]"},
        {{"test.kind=biaxial", "test.confining=[0, 5e7]"}, "test.confining[1]: expected a number in [0, 3.2e+07) Pa"},
        {{"test.kind=biaxial", "test.confining=1e6", "test.loading=grips"}, "test.loading: a biaxial test loads between platens"},
        {{"test.kind=biaxial", "test.confining=1e6", "solver.kind=implicit"},
         "solver.kind: a biaxial test needs the explicit solver alone: the implicit solver has no force-controlled boundary"},
        {{"test.kind=biaxial", "test.confining=1e6", "solver.compare=true"}, "solver.compare: a biaxial test needs the explicit solver alone"},
        {{"test.confining=1e6"}, "test.confining: unknown field"},
        {{"test.kind=brazilian", "test.diameter=0.005"},
         "test.diameter: expected a disc of 10 disk diameters at least (0.01 m for specimen.radius 0.0005 m): a smaller one is a handful of grains"},
        {{"test.kind=brazilian", "test.loading=grips"}, "test.loading: a Brazilian disc is compressed between two flat platens"},
        {{"test.strain_rate=-1"}, "test.strain_rate: expected a number in [1e-12, 10000] 1/s, found -1"},
        {{"test.affine_start=1"}, "test.affine_start: expected true or false, found the number 1"},
        {{"specimen.seed=3"}, "specimen.seed: unknown field"},
        {{"output.frames=30"}, "output.frames: expected a multiple of output.record_every (20: frames are drawn at recorded steps), found 30"},
        {{"output.field=strain"}, "output.field: expected one of \"none\", \"axial_stress\", \"displacement\", \"rotation\", \"damage\", found \"strain\""},
        {{"output.frame_width=100"}, "output.frame_width: expected an integer in [320, 7680], found 100"},
        {{"output.laboratory_curve=no-such.csv"}, "output.laboratory_curve: expected a CSV file (strain,stress_pa), found no file at"},
        {{"output.laboratory_curve=" + std::string(ROCKDEM_SOURCE_DIR) + "/tests/data/session.txt"},
         "output.laboratory_curve: expected a laboratory curve CSV: "},
    };
    check_refusals(good, cases);
}

TEST_CASE("the parallel bond's presets: an unknown law, the other law's numbers and a bond number out of range are refused with the field") {
    const std::string bond = preset_text("parallel-bond-random-traction");
    REQUIRE(refusal(bond).empty());
    const BadInput cases[] = {
        {{"material.law=pfc"}, "material.law: expected one of \"nardin\", \"parallel_bond\", found \"pfc\""},
        {{"material.normal_modulus=4.9e9"}, "material.normal_modulus: is a number of the paper's law, and material.law is \"parallel_bond\""},
        {{"material.tension.strength=3e6"}, "material.tension: is a block of the paper's law, and material.law is \"parallel_bond\""},
        {{"material.parallel_bond.radius_multiplier=-1"}, "material.parallel_bond.radius_multiplier: expected a number in (0, 10], found -1"},
        {{"material.parallel_bond.radius_multiplier=0"}, "material.parallel_bond.radius_multiplier: expected a number in (0, 10], found 0"},
        {{"material.parallel_bond.tensile_strength.mean=-1e6"}, "material.parallel_bond.tensile_strength.mean: expected a number in [0, 1e+12] Pa, found -1e+06"},
        {{"material.parallel_bond.shear_strength.deviation=1e13"}, "material.parallel_bond.shear_strength.deviation: expected a number in [0, 1e+12] Pa, found 1e+13"},
        {{"material.parallel_bond.bond_modulus=\"stiff\""}, "material.parallel_bond.bond_modulus: expected a number in [1000, 1e+14] Pa, found the string \"stiff\""},
        {{"material.parallel_bond.contact_modulus=1e20"}, "material.parallel_bond.contact_modulus: expected a number in [1000, 1e+14] Pa, found 1e+20"},
    };
    check_refusals(bond, cases);
    CHECK(refusal(bond, {"solver.kind=implicit", "solver.compare=true"}).empty());  // both solvers run the bond
    // The micromodel is one element of the paper's law.
    nlohmann::json micro = nlohmann::json::parse(preset_text("kimachi-sandstone-micro-traction"));
    micro["material"] = nlohmann::json::parse(bond)["material"];
    CHECK(refusal(micro.dump()).find("material.law: expected \"nardin\" for the micromodel") != std::string::npos);
    // A non-finite number from outside the file: refused by the registry before the reader.
    CHECK_THROWS_WITH_AS(workbench::parse_scenario("bond.json", bond, {{"material.parallel_bond.friction", std::nan(""), "--set"}}),
                         doctest::Contains("expected a number in [0, 10], found a non-finite number"), workbench::PresetError);
    // A genesis vessel too small for its largest disks, and a genesis number out of range.
    const std::string genesis = preset_text("lac-du-bonnet-pfc2d-compression");
    const BadInput genesis_cases[] = {
        {{"specimen.columns=2"}, "specimen.columns: expected more than 2.5 for a genesis vessel"},
        {{"specimen.initial_porosity=0"}, "specimen.initial_porosity: expected a number in (0, 0.5], found 0"},
        {{"specimen.floater_contacts=7"}, "specimen.floater_contacts: expected an integer in [0, 6], found 7"},
    };
    check_refusals(genesis, genesis_cases);
    // The paper's law's preset refuses the bond's block.
    const std::string paper = preset_text("kimachi-sandstone-regular-traction");
    const BadInput paper_cases[] = {
        {{"material.parallel_bond.bond_modulus=6e10"}, "material.parallel_bond: is the parallel bond's block, and material.law is \"nardin\""},
    };
    check_refusals(paper, paper_cases);
}

TEST_CASE("malformed JSON – missing fields and deep nesting are refused with their place") {
    const std::string malformed = refusal("{\"name\": \"x\",\n \"material\": {,}}");
    CHECK(malformed.find("bad.json: not valid JSON: at line 2, column 15") != std::string::npos);
    CHECK(refusal("{\"name\": \"x\"}").find("bad.json: material: missing") != std::string::npos);
    CHECK(refusal("[1, 2]").find("bad.json: (top level): expected an object, found an array of 2") != std::string::npos);
    CHECK(refusal(std::string(100, '[') + std::string(100, ']')).find("nested deeper than 64 levels") != std::string::npos);
    const std::string huge = preset_text("kimachi-sandstone-micro-traction");
    std::string infinite = huge;
    infinite.replace(infinite.find("4900000000.0"), 12, "1e999");
    CHECK(refusal(infinite).find("bad.json: not valid JSON: number overflow parsing '1e999'") != std::string::npos);
}

TEST_SUITE_END();
