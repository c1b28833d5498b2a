// The packing view: disks filled by a field with a colour bar, contacts between centres
// coloured by state and as wide as their normal force (force chains), grips and platens,
// a scale bar in mm, optional displacement magnification, a title line and a legend.
#pragma once

#include "canvas.h"
#include "sim/model/assembly_fields.h"

#include <string>
#include <vector>

namespace rockdem::render {

enum class DiskField { none, axial_stress, displacement, rotation, damage };

struct PackingStyle {
    DiskField field = DiskField::axial_stress;
    double magnification = 1.0;  // displacements drawn × this
    bool contacts = true;
    std::string title;           // e.g. "kimachi-sandstone-regular-traction · step 2001 · ε 0.726 ‰ · σ 3.50 MPa"
    // Zoom and pan: the view shows this window of the specimen (m); empty = the whole specimen.
    double view_x0 = 0, view_y0 = 0, view_x1 = 0, view_y1 = 0;
};

const char* field_name(DiskField field);  // with its unit, for the colour bar

// The fields by the names presets and the session use: none, axial_stress, displacement,
// rotation, damage. parse_field is false for any other name.
const std::vector<std::string>& field_keys();
bool parse_field(const std::string& key, DiskField& field);

// Draws `packing` (the running assembly or a past state of it) into `region` of the canvas
// (pixels). The canvas frame must have begun.
void draw_packing(Canvas& canvas, ImDrawList* list, ImVec2 region_min, ImVec2 region_max, const sim::ShownPacking& packing,
                  const PackingStyle& style);

}  // namespace rockdem::render
