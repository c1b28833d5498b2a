#include "sim/model/assembly_fields.h"

#include <cmath>

namespace rockdem::sim {

ContactView contact_view(const ContactState& s) {
    if (s.mode == ContactMode::broken_tension || s.mode == ContactMode::broken_shear) {
        if (s.in_touch) return ContactView::reclosed;
        return s.mode == ContactMode::broken_tension ? ContactView::broken_tension : ContactView::broken_shear;
    }
    if (s.mode == ContactMode::frictional) return s.in_touch ? ContactView::frictional : ContactView::open;
    if (s.history & (event_softened_tension | event_softened_compression | event_softened_shear)) return ContactView::softened;
    if (s.history & (event_yield_tension | event_yield_compression | event_yield_shear)) return ContactView::yielding;
    return ContactView::elastic;
}

const char* contact_view_label(ContactView v) {
    switch (v) {
    case ContactView::elastic: return "elastic";
    case ContactView::yielding: return "yielding";
    case ContactView::softened: return "softened to zero";
    case ContactView::broken_tension: return "broken in tension";
    case ContactView::broken_shear: return "broken in shear";
    case ContactView::reclosed: return "re-closed";
    case ContactView::frictional: return "frictional";
    case ContactView::open: return "open";
    }
    return "";
}

std::vector<double> disk_axial_stress(const Assembly& a) {
    const Disks& d = a.disks;
    const Contacts& c = a.contacts;
    std::vector<double> v(d.size(), 0.0);
    for (std::size_t k = 0; k < c.size(); ++k) {
        const std::int32_t i = c.i[k], j = c.j[k];
        const double dx = d.x[j] - d.x[i], dy = d.y[j] - d.y[i], dist = std::hypot(dx, dy);
        // Force on i is (fx, fy) at its branch R_i n; on j the opposite at −R_j n.
        v[i] += c.fy[k] * d.radius[i] * dy / dist;
        v[j] += c.fy[k] * d.radius[j] * dy / dist;
    }
    for (std::size_t k = 0; k < d.size(); ++k) v[k] /= M_PI * d.radius[k] * d.radius[k] * a.thickness;
    return v;
}

std::vector<double> disk_damage(const Assembly& a) {
    const Contacts& c = a.contacts;
    std::vector<double> v(a.disks.size(), 0.0), count(a.disks.size(), 0.0);
    for (std::size_t k = 0; k < c.size(); ++k) {
        const ContactState& s = c.state[k];
        const double alpha = s.alpha_tension + s.alpha_compression + s.alpha_shear;
        v[c.i[k]] += alpha;
        v[c.j[k]] += alpha;
        count[c.i[k]] += 1.0;
        count[c.j[k]] += 1.0;
    }
    for (std::size_t k = 0; k < v.size(); ++k) v[k] = count[k] > 0 ? v[k] / count[k] : 0.0;
    return v;
}

}  // namespace rockdem::sim
