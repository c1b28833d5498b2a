// ParaView's formats (issue 15): one state of a packing as VTK XML PolyData (.vtp, binary
// appended) — disks as points with point data, contacts as lines between the two centres with
// cell data — and a time collection (.pvd) of the frames of a run.
#pragma once

#include "sim/model/assembly_fields.h"
#include "sim/lab/uniaxial_test.h"

#include <cstdint>
#include <string>
#include <vector>

namespace rockdem::workbench {

// `row`: the curve row of this state (its step, time, strain and stress go into FieldData);
// `broken_by_step`: per contact, the step of the first recorded row that saw it broken (−1: not
// broken), shorter than the contact list where contacts were created since.
std::string vtk_polydata(const sim::ShownPacking& packing, const sim::MacroRow& row, const std::vector<std::int64_t>& broken_by_step);

struct VtkCollectionEntry {
    std::string file;  // relative to the .pvd
    double time = 0.0;  // s
};
std::string vtk_collection(const std::vector<VtkCollectionEntry>& entries);

}  // namespace rockdem::workbench
