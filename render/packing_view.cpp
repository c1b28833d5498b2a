#include "packing_view.h"

#include "plot.h"

#include "sim/model/assembly_fields.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace rockdem::render {

const char* field_name(DiskField field) {
    switch (field) {
    case DiskField::axial_stress: return "axial stress σyy (MPa)";
    case DiskField::displacement: return "displacement (µm)";
    case DiskField::rotation: return "rotation (mrad)";
    case DiskField::damage: return "damage: mean α of its contacts";
    case DiskField::none: break;
    }
    return "";
}

const std::vector<std::string>& field_keys() {
    static const std::vector<std::string> keys = {"none", "axial_stress", "displacement", "rotation", "damage"};
    return keys;
}

bool parse_field(const std::string& key, DiskField& field) {
    static const DiskField fields[] = {DiskField::none, DiskField::axial_stress, DiskField::displacement, DiskField::rotation,
                                       DiskField::damage};
    const auto& keys = field_keys();
    for (std::size_t k = 0; k < keys.size(); ++k)
        if (keys[k] == key) {
            field = fields[k];
            return true;
        }
    return false;
}

namespace {

const ImU32 ink = IM_COL32(30, 30, 30, 255);

using sim::ContactView;

ImU32 state_color(ContactView s) {
    switch (s) {
    case ContactView::elastic: return IM_COL32(70, 70, 70, 200);
    case ContactView::yielding: return IM_COL32(255, 150, 0, 255);
    case ContactView::softened: return IM_COL32(160, 60, 200, 255);
    case ContactView::broken_tension: return IM_COL32(220, 20, 30, 255);
    case ContactView::broken_shear: return IM_COL32(20, 90, 230, 255);
    case ContactView::reclosed: return IM_COL32(20, 170, 60, 255);
    case ContactView::frictional: return IM_COL32(130, 130, 130, 200);
    case ContactView::open: return 0;
    }
    return 0;
}

// Per-disk values of the field (Love–Weber stress for σyy: Σ f_y l_y / (π R² t)).
std::vector<double> field_values(const sim::ShownPacking& a, DiskField field) {
    const sim::DiskModel& d = a.model;
    std::vector<double> v(a.disks(), 0.0);
    switch (field) {
    case DiskField::displacement:
        for (std::size_t k = 0; k < a.disks(); ++k) v[k] = std::hypot(a.x[k] - d.x0[k], a.y[k] - d.y0[k]) * 1e6;
        break;
    case DiskField::rotation:
        for (std::size_t k = 0; k < a.disks(); ++k) v[k] = a.theta[k] * 1e3;
        break;
    case DiskField::axial_stress:
        v = sim::disk_axial_stress(a);
        for (double& value : v) value /= 1e6;
        break;
    case DiskField::damage: v = sim::disk_damage(a); break;
    case DiskField::none: break;
    }
    return v;
}

}  // namespace

void draw_packing(Canvas& canvas, ImDrawList* list, ImVec2 region_min, ImVec2 region_max, const sim::ShownPacking& a,
                  const PackingStyle& style) {
    const sim::DiskModel& d = a.model;
    const Fonts& fonts = canvas.fonts();
    const float body = fonts.body->FontSize;
    const bool colored = style.field != DiskField::none;
    // The drawing area: title above, legend and colour bar to the right, scale bar below.
    const ImVec2 a0(region_min.x + body, region_min.y + 2.2f * body);
    const ImVec2 a1(region_max.x - 12.5f * body, region_max.y - 2.6f * body);

    const auto drawn_x = [&](std::size_t k) { return d.x0[k] + style.magnification * (a.x[k] - d.x0[k]); };
    const auto drawn_y = [&](std::size_t k) { return d.y0[k] + style.magnification * (a.y[k] - d.y0[k]); };
    double x0 = style.view_x0, y0 = style.view_y0, x1 = style.view_x1, y1 = style.view_y1;
    if (!(x1 > x0 && y1 > y0)) {
        x0 = y0 = 1e300;
        x1 = y1 = -1e300;
        for (std::size_t k = 0; k < a.disks(); ++k) {
            x0 = std::min(x0, drawn_x(k) - d.radius[k]);
            x1 = std::max(x1, drawn_x(k) + d.radius[k]);
            y0 = std::min(y0, drawn_y(k) - d.radius[k]);
            y1 = std::max(y1, drawn_y(k) + d.radius[k]);
        }
        for (double wall_y : a.wall_y) { y0 = std::min(y0, wall_y); y1 = std::max(y1, wall_y); }
    }
    const double scale = std::min((a1.x - a0.x) / (x1 - x0), (a1.y - a0.y) / (y1 - y0));  // px per m
    const float ox = a0.x + float(0.5 * ((a1.x - a0.x) - scale * (x1 - x0)));
    const float oy = a1.y - float(0.5 * ((a1.y - a0.y) - scale * (y1 - y0)));
    const auto to_px = [&](double x, double y) { return ImVec2(ox + float((x - x0) * scale), oy - float((y - y0) * scale)); };

    const std::vector<double> values = field_values(a, style.field);
    double low = 0.0, high = 0.0;
    if (colored && !values.empty()) {
        low = *std::min_element(values.begin(), values.end());
        high = *std::max_element(values.begin(), values.end());
    }
    const bool signed_map = style.field == DiskField::axial_stress || style.field == DiskField::rotation;
    if (signed_map) {
        high = std::max(std::abs(low), std::abs(high));
        if (high == 0.0) high = 1.0;  // a field of zeros: white, on a ±1 bar
        low = -high;
    }
    if (!(high > low)) high = low + 1.0;

    canvas.clip = ImVec4(a0.x, a0.y, a1.x, a1.y);
    canvas.disks.reserve(a.disks());
    double mean_radius_px = 0.0;
    for (std::size_t k = 0; k < a.disks(); ++k) {
        const ImVec2 p = to_px(drawn_x(k), drawn_y(k));
        const float r = float(d.radius[k] * scale);
        mean_radius_px += r;
        ImU32 fill = IM_COL32(205, 200, 190, 255);
        if (colored) {
            const double t = (values[k] - low) / (high - low);
            fill = signed_map ? diverging(t) : viridis(t);
        }
        if (d.role[k] != sim::DiskRole::free) fill = IM_COL32(120, 120, 130, 255);  // grips
        canvas.disks.push_back({p.x, p.y, r, fill});
    }
    mean_radius_px /= double(std::max<std::size_t>(a.disks(), 1));

    // Contacts: at a few pixels per disk the elastic network is a grey fog, so only the
    // contacts that changed state are drawn then.
    std::vector<int> counts(sim::contact_view_count, 0);
    if (style.contacts) {
        const sim::Contacts& c = a.topology;
        double largest = 0.0;
        for (std::size_t k = 0; k < a.contacts; ++k) largest = std::max(largest, std::abs(a.state(k).normal_stress));
        const bool dense = mean_radius_px < 4.0;
        for (std::size_t k = 0; k < a.contacts; ++k) {
            const sim::ShownContactState state = a.state(k);
            const ContactView s = sim::contact_view(state);
            ++counts[int(s)];
            if (s == ContactView::open || (dense && (s == ContactView::elastic || s == ContactView::frictional))) continue;
            const ImVec2 p = to_px(drawn_x(c.i[k]), drawn_y(c.i[k])), q = to_px(drawn_x(c.j[k]), drawn_y(c.j[k]));
            const double force = largest > 0.0 ? std::abs(state.normal_stress) / largest : 0.0;
            const bool broken = s == ContactView::broken_tension || s == ContactView::broken_shear;
            const float width = broken ? std::max(1.5f, float(0.2 * mean_radius_px)) : float(0.6 + 0.25 * mean_radius_px * force);
            canvas.segments.push_back({p.x, p.y, q.x, q.y, std::min(width, std::max(1.0f, float(0.3 * mean_radius_px))), state_color(s)});
        }
    }
    for (std::size_t k = 0; k < a.walls.size(); ++k) {
        const sim::Wall& w = a.walls[k];
        const ImVec2 p = to_px(x0, a.wall_y[k]), q = to_px(x1, a.wall_y[k]);
        const float thick = std::max(3.0f, 0.4f * float(mean_radius_px));
        list->AddRectFilled(ImVec2(p.x, p.y - (w.facing > 0 ? 0 : thick)), ImVec2(q.x, q.y + (w.facing > 0 ? thick : 0)), IM_COL32(60, 60, 70, 255));
    }

    // Title, scale bar, legend, colour bar.
    // The title in the title font if it fits the region, else in the body font.
    ImFont* title_font = fonts.title;
    if (title_font->CalcTextSizeA(title_font->FontSize, 1e9f, 0.0f, style.title.c_str()).x > region_max.x - region_min.x - 2.0f * body)
        title_font = fonts.body;
    list->AddText(title_font, title_font->FontSize, ImVec2(region_min.x + body, region_min.y + 0.4f * body), ink, style.title.c_str());
    // The scale bar: the largest 1, 2 or 5 × 10^k mm within a quarter of the view.
    const double quarter_mm = 0.25 * (x1 - x0) * 1e3;
    const double decade = std::pow(10.0, std::floor(std::log10(quarter_mm)));
    const double bar_mm = quarter_mm >= 5 * decade ? 5 * decade : quarter_mm >= 2 * decade ? 2 * decade : decade;
    const ImVec2 s0(a0.x, region_max.y - 1.2f * body);
    const float bar_px = float(bar_mm * 1e-3 * scale);
    list->AddRectFilled(ImVec2(s0.x, s0.y - 4), ImVec2(s0.x + bar_px, s0.y), ink);
    char text[64];
    std::snprintf(text, sizeof text, "%g mm", bar_mm);
    list->AddText(fonts.body, body, ImVec2(s0.x + bar_px + 8, s0.y - 0.75f * body), ink, text);
    if (style.magnification != 1.0) {
        std::snprintf(text, sizeof text, "displacements × %g", style.magnification);
        list->AddText(fonts.body, body, ImVec2(s0.x + bar_px + 6.0f * body, s0.y - 0.75f * body), ink, text);
    }
    float ly = a0.y + (colored ? 14.0f : 0.5f) * body;
    const float lx = region_max.x - 11.5f * body;
    if (style.contacts) {
        for (int s = 0; s < 7; ++s) {
            if (counts[s] == 0) continue;
            list->AddLine(ImVec2(lx, ly + 0.55f * body), ImVec2(lx + 1.4f * body, ly + 0.55f * body), state_color(ContactView(s)), 4.0f);
            std::snprintf(text, sizeof text, "%s %d", sim::contact_view_label(ContactView(s)), counts[s]);
            list->AddText(fonts.body, body * 0.85f, ImVec2(lx + 1.8f * body, ly + 0.1f * body), ink, text);
            ly += 1.25f * body;
        }
    }
    if (colored)
        draw_color_bar(list, fonts, ImVec2(region_max.x - 11.5f * body, a0.y + 2.0f * body),
                       ImVec2(region_max.x - 10.5f * body, a0.y + 12.0f * body), low, high, field_name(style.field), signed_map);
}

}  // namespace rockdem::render
