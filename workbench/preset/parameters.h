// Every field of a preset by its path ("material.tension.b2"): its type, unit and range, a line
// of help and, for numbers, its value in a read Scenario. The preset reader takes its ranges from
// here, and every way of changing a field from outside the file — --set, --vary, --free, a
// family member, a study's "set", the session's `set`, the upscaling's law change — goes through
// an Assignment checked against it (architecture.md, "Where each concept lives (workbench/)").
#pragma once

#include "workbench/preset/preset_reader.h"
#include "sim/law/contact_choice.h"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace rockdem::workbench {

struct Scenario;

// families: test.families, an array of {name, members: [{label, set: {PATH: number}}]} the reader checks.
// shape: a region object (region_reader.h), polylines: an array of them; both set in the file only.
enum class ParameterType : std::uint8_t { number, integer, boolean, choice, text, numbers, families, shape, polylines };

// How a homogeneous change of the contact law's scale (law_scaling.h) moves one of its numbers:
// with the moduli, with the stresses, with the contact openings (the cut-offs), as a decay
// exponent in strain (× modulus / stress), or not at all.
enum class LawScale : std::uint8_t { kept, modulus, stress, opening, decay };

struct Parameter {
    std::string path;
    ParameterType type = ParameterType::number;
    Range range;                       // number, integer, numbers (each element): every value is in it
    std::vector<std::string> choices;  // choice: the preset words
    std::string help;                  // one line; a bound that depends on other fields is said here
    // number, integer: the value a read scenario holds; none where the field does not apply to it.
    std::optional<double> (*value)(const Scenario&) = nullptr;
    // choice: the word a read scenario holds; boolean: its truth (the default where the preset
    // leaves the field out, as the run uses it).
    std::string (*word)(const Scenario&) = nullptr;
    bool (*truth)(const Scenario&) = nullptr;
    // number: where the preset reader stores the value it read (what `value` reads back), for
    // the fields it reads through their declaration (the contact law's).
    void (*assign)(Scenario&, double) = nullptr;
    // The contact law's numbers (material.*): how a change of the law's scale moves it, and its
    // symbol in summaries (the report's table, the session, calibration's stages).
    LawScale scale = LawScale::kept;
    std::string symbol;
    std::optional<sim::LawKind> law;  // the law it belongs to (material.law); none: any law's
    // What the preset reader takes where the preset leaves the field out (a number, a truth or a
    // word); null where it must be given, or where the default depends on other fields (the
    // help says how).
    nlohmann::json fallback;

    std::string expected() const;  // what a value must be: "a number > 0 Pa", "one of \"a\", \"b\""
};

// Every parameter, in the order of a preset's blocks.
const std::vector<Parameter>& parameters();
// The parameter at `path`, or nullptr.
const Parameter* find_parameter(const std::string& path);
// The parameter at `path`; a PresetError from `origin` that names the nearest known path if none.
const Parameter& parameter(const std::string& path, const std::string& origin);

// A number of the contact law as summaries show it: "E_n 4.9 GPa" (Pa as GPa for moduli and MPa
// for stresses, m as mm), from its declaration.
std::string shown_number(const Parameter& p, double value);
// The contact law of `s` as summaries show it, block by block in the order the blocks are first
// declared ("material", "material.tension", …): each block's numbers and choices, shown.
struct ShownBlock {
    std::string block;
    std::vector<std::string> values;  // "E_n 4.9 GPa", "shear_pressure compression_only"
};
std::vector<ShownBlock> shown_law(const Scenario& s);

// A value given to a preset field from outside its file.
struct Assignment {
    std::string path;
    nlohmann::json value;
    std::string origin;  // where it came from, for messages: "--set material.friction=0.5"
};

// "PATH=VALUE" as `flag` (--set, --vary …) gives it: VALUE is JSON, or else a bare word taken as
// a string. Refuses text without PATH= with an example.
Assignment parse_assignment(const std::string& text, const std::string& flag);
std::vector<Assignment> parse_assignments(const std::vector<std::string>& texts, const std::string& flag);

// Refuses an assignment to an unknown path, or with a value of the wrong type or outside the
// parameter's range, naming its origin (the reader then checks what depends on other fields).
void check_assignment(const Assignment& assignment);

}  // namespace rockdem::workbench
