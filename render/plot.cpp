#include "plot.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

namespace rockdem::render {

namespace {

const ImU32 ink = IM_COL32(30, 30, 30, 255);
const ImU32 grid = IM_COL32(225, 225, 225, 255);

ImU32 lerp_table(const std::vector<std::array<float, 3>>& table, double t) {
    t = std::clamp(t, 0.0, 1.0) * double(table.size() - 1);
    const std::size_t i = std::min(table.size() - 2, std::size_t(t));
    const float f = float(t - double(i));
    const auto& a = table[i];
    const auto& b = table[i + 1];
    return IM_COL32(int((a[0] + (b[0] - a[0]) * f) * 255.0f), int((a[1] + (b[1] - a[1]) * f) * 255.0f),
                    int((a[2] + (b[2] - a[2]) * f) * 255.0f), 255);
}

void text_centered(ImDrawList* list, ImFont* font, ImVec2 at, ImU32 color, const std::string& text) {
    const ImVec2 size = font->CalcTextSizeA(font->FontSize, 1e9f, 0.0f, text.c_str());
    list->AddText(font, font->FontSize, ImVec2(at.x - size.x * 0.5f, at.y), color, text.c_str());
}

void text_right(ImDrawList* list, ImFont* font, ImVec2 at, ImU32 color, const std::string& text) {
    const ImVec2 size = font->CalcTextSizeA(font->FontSize, 1e9f, 0.0f, text.c_str());
    list->AddText(font, font->FontSize, ImVec2(at.x - size.x, at.y - size.y * 0.5f), color, text.c_str());
}

// Rotated text for the y-axis title: draw, then rotate the new vertices by −90°.
void text_vertical(ImDrawList* list, ImFont* font, ImVec2 centre, ImU32 color, const std::string& text) {
    const ImVec2 size = font->CalcTextSizeA(font->FontSize, 1e9f, 0.0f, text.c_str());
    // Lay the text out horizontally where ImGui's clipping keeps every glyph, then turn it.
    const ImVec2 laid(std::max(centre.x, 0.5f * size.x + 1.0f), centre.y);
    const int first = list->VtxBuffer.Size;
    list->AddText(font, font->FontSize, ImVec2(laid.x - size.x * 0.5f, laid.y - size.y * 0.5f), color, text.c_str());
    for (int k = first; k < list->VtxBuffer.Size; ++k) {
        ImVec2& p = list->VtxBuffer[k].pos;
        const float dx = p.x - laid.x, dy = p.y - laid.y;
        p = ImVec2(centre.x + dy, centre.y - dx);
    }
}

}  // namespace

ImU32 series_color(std::size_t index) {
    static const ImU32 palette[] = {
        IM_COL32(31, 119, 180, 255), IM_COL32(255, 127, 14, 255), IM_COL32(44, 160, 44, 255), IM_COL32(214, 39, 40, 255),
        IM_COL32(148, 103, 189, 255), IM_COL32(140, 86, 75, 255), IM_COL32(227, 119, 194, 255), IM_COL32(127, 127, 127, 255),
        IM_COL32(188, 189, 34, 255), IM_COL32(23, 190, 207, 255),
    };
    return palette[index % 10];
}

ImU32 viridis(double t) {
    static const std::vector<std::array<float, 3>> table = {
        {0.267f, 0.005f, 0.329f}, {0.283f, 0.141f, 0.458f}, {0.254f, 0.265f, 0.530f}, {0.207f, 0.372f, 0.553f},
        {0.164f, 0.471f, 0.558f}, {0.128f, 0.567f, 0.551f}, {0.135f, 0.659f, 0.518f}, {0.267f, 0.749f, 0.441f},
        {0.478f, 0.821f, 0.318f}, {0.741f, 0.873f, 0.150f}, {0.993f, 0.906f, 0.144f},
    };
    return lerp_table(table, t);
}

ImU32 diverging(double t) {
    static const std::vector<std::array<float, 3>> table = {
        {0.230f, 0.299f, 0.754f}, {0.552f, 0.690f, 0.996f}, {0.865f, 0.865f, 0.865f}, {0.958f, 0.604f, 0.482f},
        {0.706f, 0.016f, 0.150f},
    };
    return lerp_table(table, t);
}

std::vector<double> nice_ticks(double low, double high, int target) {
    if (!(high > low)) high = low + 1.0;
    const double raw = (high - low) / target;
    const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
    double step = magnitude;
    for (double m : {1.0, 2.0, 5.0, 10.0})
        if (m * magnitude >= raw) { step = m * magnitude; break; }
    std::vector<double> ticks;
    for (double v = std::ceil(low / step - 1e-9) * step; v <= high + step * 1e-9; v += step) ticks.push_back(std::abs(v) < step * 1e-9 ? 0.0 : v);
    return ticks;
}

std::string tick_label(double value, double step) {
    const int decimals = std::max(0, int(std::ceil(-std::log10(step) - 1e-9)));
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
    return buffer;
}

namespace {

// A curve of more points than the plot has pixel columns: each run of consecutive points in one
// column keeps its first, lowest, highest and last point, in their order, so peaks and drops stay
// exact to a pixel and a 10⁶-row curve costs what a few thousand do.
std::vector<ImVec2> decimate_to_columns(const std::vector<ImVec2>& points) {
    std::vector<ImVec2> kept;
    std::size_t last = points.size();  // the index last kept (none yet)
    for (std::size_t start = 0; start < points.size();) {
        const float column = std::floor(points[start].x);
        std::size_t end = start, low = start, high = start;
        for (; end < points.size() && std::floor(points[end].x) == column; ++end) {
            if (points[end].y < points[low].y) low = end;
            if (points[end].y > points[high].y) high = end;
        }
        for (const std::size_t k : {start, std::min(low, high), std::max(low, high), end - 1}) {
            if (k == last) continue;
            kept.push_back(points[k]);
            last = k;
        }
        start = end;
    }
    return kept;
}

// ImGui's 16-bit indices hold a polyline of some thousands of points per call: longer ones go
// in overlapping pieces.
void add_long_polyline(ImDrawList* list, const std::vector<ImVec2>& points, ImU32 color, float thickness) {
    constexpr std::size_t piece = 2000;
    for (std::size_t start = 0; start + 1 < points.size(); start += piece - 1) {
        const std::size_t count = std::min(piece, points.size() - start);
        list->AddPolyline(points.data() + start, int(count), color, 0, thickness);
    }
}

}  // namespace

void draw_plot(ImDrawList* list, const Fonts& fonts, ImVec2 min, ImVec2 max, const PlotSpec& plot) {
    double x_lo = 1e300, x_hi = -1e300, y_lo = 0.0, y_hi = -1e300;
    for (const Series& s : plot.series)
        for (std::size_t k = 0; k < s.x.size(); ++k) {
            x_lo = std::min(x_lo, s.x[k]);
            x_hi = std::max(x_hi, s.x[k]);
            y_lo = std::min(y_lo, s.y[k]);
            y_hi = std::max(y_hi, s.y[k]);
        }
    for (const Level& l : plot.levels) { y_lo = std::min(y_lo, l.y); y_hi = std::max(y_hi, l.y); }
    if (x_lo > x_hi) { x_lo = 0; x_hi = 1; }
    if (plot.x_from_zero) x_lo = std::min(x_lo, 0.0);
    if (!(x_hi > x_lo)) x_hi = x_lo + 1.0;  // a curve of one point (a key frame of the start)
    if (!plot.x_from_zero) {  // points, not a curve from the origin: keep them off the frame
        const double x_pad = 0.04 * (x_hi - x_lo);
        x_lo -= x_pad;
        x_hi += x_pad;
    }
    if (!(y_hi > y_lo)) y_hi = y_lo + 1.0;
    const double y_pad = 0.06 * (y_hi - y_lo);
    y_hi += y_pad;
    if (y_lo < 0.0) y_lo -= y_pad;

    const float body = fonts.body->FontSize;
    std::vector<std::pair<std::string, ImU32>> entries;
    for (const Series& s : plot.series) if (!s.label.empty()) entries.emplace_back(s.label, s.color);
    for (const Level& l : plot.levels) if (!l.label.empty()) entries.emplace_back(l.label, l.color);
    float legend_width = 0.0f;
    for (const auto& [label, color] : entries) legend_width = std::max(legend_width, fonts.body->CalcTextSizeA(body, 1e9f, 0.0f, label.c_str()).x);
    const float right = plot.legend_outside && !entries.empty() ? legend_width + 4.5f * body : 1.0f * body;
    const ImVec2 a(min.x + 4.5f * body, min.y + 2.2f * body), b(max.x - right, max.y - 3.2f * body);
    const auto px = [&](double x) { return a.x + float((x - x_lo) / (x_hi - x_lo)) * (b.x - a.x); };
    const auto py = [&](double y) { return b.y - float((y - y_lo) / (y_hi - y_lo)) * (b.y - a.y); };

    const std::vector<double> xt = nice_ticks(x_lo, x_hi), yt = nice_ticks(y_lo, y_hi);
    const double xs = xt.size() > 1 ? xt[1] - xt[0] : 1.0, ys = yt.size() > 1 ? yt[1] - yt[0] : 1.0;
    for (double t : xt) {
        if (t < x_lo || t > x_hi) continue;
        list->AddLine(ImVec2(px(t), a.y), ImVec2(px(t), b.y), grid);
        list->AddLine(ImVec2(px(t), b.y), ImVec2(px(t), b.y + 5), ink);
        text_centered(list, fonts.body, ImVec2(px(t), b.y + 7), ink, tick_label(t, xs));
    }
    for (double t : yt) {
        if (t < y_lo || t > y_hi) continue;
        list->AddLine(ImVec2(a.x, py(t)), ImVec2(b.x, py(t)), grid);
        list->AddLine(ImVec2(a.x - 5, py(t)), ImVec2(a.x, py(t)), ink);
        text_right(list, fonts.body, ImVec2(a.x - 8, py(t)), ink, tick_label(t, ys));
    }
    if (y_lo < 0.0) list->AddLine(ImVec2(a.x, py(0)), ImVec2(b.x, py(0)), IM_COL32(160, 160, 160, 255));
    list->AddRect(a, b, ink);
    text_centered(list, fonts.title, ImVec2(0.5f * (min.x + max.x), min.y + 0.4f * body), ink, plot.title);
    text_centered(list, fonts.body, ImVec2(0.5f * (a.x + b.x), b.y + 1.7f * body), ink, plot.x_label);
    text_vertical(list, fonts.body, ImVec2(min.x + 0.9f * body, 0.5f * (a.y + b.y)), ink, plot.y_label);

    list->PushClipRect(a, b, true);
    for (const Level& l : plot.levels) {
        for (float x = a.x; x < b.x; x += 12.0f) list->AddLine(ImVec2(x, py(l.y)), ImVec2(std::min(x + 7.0f, b.x), py(l.y)), l.color, 1.5f);
    }
    for (const Series& s : plot.series) {
        std::vector<ImVec2> points;
        points.reserve(s.x.size());
        for (std::size_t k = 0; k < s.x.size(); ++k) points.emplace_back(px(s.x[k]), py(s.y[k]));
        if (s.points) {
            // Each later series a smaller dot, so points that coincide show as rings.
            const float radius = (s.point_radius > 0.0f ? s.point_radius : std::max(0.12f, 0.42f - 0.08f * float(&s - plot.series.data()))) * body;
            for (const ImVec2& p : points) list->AddCircleFilled(p, radius, s.color);
        } else if (s.dashed) {
            for (std::size_t k = 0; k + 1 < points.size(); k += 2) list->AddLine(points[k], points[k + 1], s.color, s.thickness);
        } else {
            add_long_polyline(list, points.size() > std::size_t(4.0f * (b.x - a.x)) ? decimate_to_columns(points) : points, s.color, s.thickness);
        }
    }
    // Legend, top right inside the axes (or right of them), drawn last; markers' labels keep out of it.
    const float legend_x = plot.legend_outside ? b.x + 1.2f * body : b.x - legend_width - 3.2f * body;
    const ImVec2 legend_min(legend_x - 0.4f * body, a.y + 0.2f * body);
    const ImVec2 legend_max(legend_x + legend_width + 2.8f * body, a.y + (0.5f + float(entries.size()) * 1.3f) * body);
    for (const Marker& m : plot.markers) {
        const ImVec2 c(px(m.x), py(m.y));
        list->AddCircleFilled(c, 0.35f * body, m.color);
        // Up and to the right of the point, unless the axes' frame would clip it or the legend
        // cover it there (a peak at the curve's end, at the top of the range): then the first
        // clear one of up-left, down-left, down-right and left below the legend; failing all,
        // the first the frame does not clip.
        const ImVec2 size = fonts.body->CalcTextSizeA(body, 1e9f, 0.0f, m.label.c_str());
        const float right = c.x + 0.5f * body, left = c.x - 0.5f * body - size.x, up = c.y - 1.3f * body, down = c.y + 0.3f * body;
        const ImVec2 places[] = {ImVec2(right, up), ImVec2(left, up), ImVec2(left, down), ImVec2(right, down),
                                 ImVec2(left, std::max(down, legend_max.y + 0.2f * body))};
        const auto inside = [&](ImVec2 p) { return p.x >= a.x && p.x + size.x <= b.x && p.y >= a.y && p.y + size.y <= b.y; };
        const auto under_legend = [&](ImVec2 p) {
            return !entries.empty() && !plot.legend_outside && p.x < legend_max.x && p.x + size.x > legend_min.x && p.y < legend_max.y &&
                   p.y + size.y > legend_min.y;
        };
        const ImVec2* at = std::find_if(std::begin(places), std::end(places), [&](ImVec2 p) { return inside(p) && !under_legend(p); });
        if (at == std::end(places)) at = std::find_if(std::begin(places), std::end(places), inside);
        if (at == std::end(places)) at = places;
        list->AddText(fonts.body, body, *at, m.color, m.label.c_str());
    }
    list->PopClipRect();

    float y = a.y + 0.5f * body;
    if (!entries.empty()) {
        const float x = legend_x;
        list->AddRectFilled(legend_min, legend_max, IM_COL32(255, 255, 255, 230));
        for (const auto& [label, color] : entries) {
            list->AddLine(ImVec2(x, y + 0.55f * body), ImVec2(x + 1.8f * body, y + 0.55f * body), color, 3.0f);
            list->AddText(fonts.body, body, ImVec2(x + 2.3f * body, y), ink, label.c_str());
            y += 1.3f * body;
        }
    }
}

void draw_color_bar(ImDrawList* list, const Fonts& fonts, ImVec2 min, ImVec2 max, double low, double high,
                    const std::string& label, bool signed_map) {
    const int bands = 64;
    for (int k = 0; k < bands; ++k) {
        const float y0 = max.y - (max.y - min.y) * float(k) / bands, y1 = max.y - (max.y - min.y) * float(k + 1) / bands;
        const double t = (k + 0.5) / bands;
        list->AddRectFilled(ImVec2(min.x, y1), ImVec2(max.x, y0), signed_map ? diverging(t) : viridis(t));
    }
    list->AddRect(min, max, ink);
    const std::vector<double> ticks = nice_ticks(low, high, 5);
    const double step = ticks.size() > 1 ? ticks[1] - ticks[0] : 1.0;
    for (double t : ticks) {
        if (t < low || t > high || high <= low) continue;
        const float y = max.y - float((t - low) / (high - low)) * (max.y - min.y);
        list->AddLine(ImVec2(max.x, y), ImVec2(max.x + 5, y), ink);
        list->AddText(fonts.body, fonts.body->FontSize, ImVec2(max.x + 8, y - 0.5f * fonts.body->FontSize), ink, tick_label(t, step).c_str());
    }
    list->AddText(fonts.body, fonts.body->FontSize, ImVec2(min.x, min.y - 1.6f * fonts.body->FontSize), ink, label.c_str());
}

void draw_map(ImDrawList* list, const Fonts& fonts, ImVec2 min, ImVec2 max, const MapSpec& map) {
    const float body = fonts.body->FontSize;
    const ImVec2 a(min.x + 4.5f * body, min.y + 2.8f * body), b(max.x - 7.5f * body, max.y - 3.2f * body);
    double lo = 1e300, hi = -1e300;
    for (double v : map.values) { lo = std::min(lo, v); hi = std::max(hi, v); }
    if (!(hi > lo)) hi = lo + 1.0;
    const float cw = (b.x - a.x) / float(map.nx), ch = (b.y - a.y) / float(map.ny);
    for (int j = 0; j < map.ny; ++j)
        for (int i = 0; i < map.nx; ++i) {
            const double t = (map.values[std::size_t(j) * map.nx + i] - lo) / (hi - lo);
            list->AddRectFilled(ImVec2(a.x + cw * float(i), b.y - ch * float(j + 1)), ImVec2(a.x + cw * float(i + 1) + 0.5f, b.y - ch * float(j) + 0.5f), viridis(t));
        }
    list->AddRect(a, b, ink);
    const auto axis = [&](double lo_v, double hi_v, bool horizontal) {
        const std::vector<double> ticks = nice_ticks(lo_v, hi_v, 6);
        const double step = ticks.size() > 1 ? ticks[1] - ticks[0] : 1.0;
        for (double t : ticks) {
            if (t < lo_v || t > hi_v) continue;
            const float f = float((t - lo_v) / (hi_v - lo_v));
            if (horizontal) {
                const float x = a.x + f * (b.x - a.x);
                list->AddLine(ImVec2(x, b.y), ImVec2(x, b.y + 5), ink);
                text_centered(list, fonts.body, ImVec2(x, b.y + 7), ink, tick_label(t, step));
            } else {
                const float y = b.y - f * (b.y - a.y);
                list->AddLine(ImVec2(a.x - 5, y), ImVec2(a.x, y), ink);
                text_right(list, fonts.body, ImVec2(a.x - 8, y), ink, tick_label(t, step));
            }
        }
    };
    axis(map.x_min, map.x_max, true);
    axis(map.y_min, map.y_max, false);
    text_centered(list, fonts.title, ImVec2(0.5f * (min.x + max.x), min.y + 0.4f * body), ink, map.title);
    text_centered(list, fonts.body, ImVec2(0.5f * (a.x + b.x), b.y + 1.7f * body), ink, map.x_label);
    text_vertical(list, fonts.body, ImVec2(min.x + 0.9f * body, 0.5f * (a.y + b.y)), ink, map.y_label);
    draw_color_bar(list, fonts, ImVec2(b.x + 1.5f * body, a.y + 1.0f * body), ImVec2(b.x + 2.6f * body, b.y), lo, hi, map.value_label, false);
}

}  // namespace rockdem::render
