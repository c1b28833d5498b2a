// The shapes a preset draws (issue 45): a region (specimen.region, test.excavation, a group's)
// as one of
//   {"polygon": [[x, y], …], "holes": [[[x, y], …] or {"circle": [cx, cy, r]}, …]}
//   {"circle": [cx, cy, r]}            a disc, its polygon of 512 vertices
//   {"rectangle": [x0, y0, x1, y1]}
//   {"svg": "M 0 0 L 40 0 …", "scale": 0.001}   an SVG path's subpaths (M L H V C Q A Z, either
//        case), y negated (SVG's y grows downwards); the subpath of largest area is the outline,
//        the others its holes; curves and arcs drawn as 32 segments each
//   {"mask": "file.png", "width": W, "origin": [x0, y0], "height": H}   a black-and-white PNG of
//        8 bits or fewer per channel, black the material; W across, H (if given) must agree
//        with the picture's aspect to a pixel; the pixel no larger than a disk radius
// in metres, and polylines (specimen.cracks: [[[x, y], …], …]). Refusals name the file, the
// field and what was expected.
#pragma once

#include "workbench/preset/preset_reader.h"
#include "sim/packing/region.h"

#include <string>
#include <vector>

namespace rockdem::workbench {

// `file`: the preset's, against which a mask's path is taken; `radius`: the packing's disk
// radius, which a mask's pixel must not exceed. `polygon_only`: an excavation's or a group's
// region, which is one polygon (no holes, no mask).
sim::Region read_region(const ObjectReader& r, const std::string& file, double radius, bool polygon_only = false);

// An SVG path's subpaths as polygons (metres: × scale, y negated); PresetError on `path` for
// what it cannot read.
std::vector<sim::Polygon> svg_polygons(const std::string& d, double scale, const std::string& file, const std::string& path);

// The polylines of an array field ([[[x, y], …], …]), each of 2 points at least.
std::vector<sim::Polyline> read_polylines(const ObjectReader& r, const std::string& key);

}  // namespace rockdem::workbench
