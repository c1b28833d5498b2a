// Plots drawn with ImDrawList (ImPlot is not in Debian): real axes with 1-2-5 ticks, tick
// labels, axis titles with units, several series with a legend, markers, reference levels,
// and a shaded map with a colour bar for surfaces such as H(α, b).
#pragma once

#include "canvas.h"

#include <imgui.h>

#include <string>
#include <vector>

namespace rockdem::render {

struct Series {
    std::string label;
    std::vector<double> x, y;
    ImU32 color = IM_COL32(31, 119, 180, 255);
    float thickness = 2.0f;
    bool dashed = false;
    bool points = false;  // a scatter: a dot at each point, no line
    float point_radius = 0.0f;  // × the body font size; 0: each later series a smaller dot, so coinciding points show as rings
};

struct Marker {
    double x = 0, y = 0;
    std::string label;
    ImU32 color = IM_COL32(214, 39, 40, 255);
};

struct Level {  // a horizontal reference line, e.g. a laboratory value
    double y = 0;
    std::string label;
    ImU32 color = IM_COL32(90, 90, 90, 255);
};

struct PlotSpec {
    std::string title, x_label, y_label;
    bool x_from_zero = true;  // the x axis starts at 0 (strain); false: at the data's smallest x
    bool legend_outside = false;  // the legend right of the axes instead of over them (scatter maps)
    std::vector<Series> series;
    std::vector<Marker> markers;
    std::vector<Level> levels;
};

// The palette of distinct series colours (Tableau 10).
ImU32 series_color(std::size_t index);

void draw_plot(ImDrawList* list, const Fonts& fonts, ImVec2 min, ImVec2 max, const PlotSpec& plot);

// A shaded map of values[j * nx + i] over x (columns) and y (rows), with a colour bar.
struct MapSpec {
    std::string title, x_label, y_label, value_label;
    int nx = 0, ny = 0;
    double x_min = 0, x_max = 1, y_min = 0, y_max = 1;
    std::vector<double> values;
};
void draw_map(ImDrawList* list, const Fonts& fonts, ImVec2 min, ImVec2 max, const MapSpec& map);

// Colour maps: viridis for magnitudes, blue–white–red for signed values; t in [0, 1].
ImU32 viridis(double t);
ImU32 diverging(double t);

// A vertical colour bar with its range and label.
void draw_color_bar(ImDrawList* list, const Fonts& fonts, ImVec2 min, ImVec2 max, double low, double high,
                    const std::string& label, bool signed_map);

// Tick positions with a 1-2-5 step covering [low, high].
std::vector<double> nice_ticks(double low, double high, int target = 6);
std::string tick_label(double value, double step);

}  // namespace rockdem::render
