// A contact law's number, declared once beside its law: its key in the preset's block, its
// symbol, unit and range, how a change of the law's scale moves it (law_scaling.h), one line of
// help and where it lives in the law's parameters. The workbench's registry (`rockdem
// parameters`, the reader, the reports, calibration, the live panel) is made from the laws'
// tables: contact_law.h's paper_law_numbers and plastic_function_numbers, parallel_bond.h's
// parallel_bond_numbers.
#pragma once

#include <cstdint>

namespace rockdem::sim {

enum class LawNumberScale : std::uint8_t { kept, modulus, stress, opening, decay };

template <class Params>
struct LawNumberOf {
    const char* key;  // "normal_modulus"; a nested block's "tension.strength"
    const char* symbol;
    const char* unit;
    double min, max;
    bool min_open, max_open;
    LawNumberScale scale;
    const char* help;
    double& (*field)(Params&);
};

}  // namespace rockdem::sim
