#include "sim/lab/opening_stress.h"

#include <cmath>
#include <numbers>

namespace rockdem::sim {

namespace {

StressTensor cartesian(const PolarStress& p, double angle) {
    const double c = std::cos(angle), s = std::sin(angle);
    return {p.rr * c * c + p.tt * s * s - 2.0 * p.rt * s * c, p.rr * s * s + p.tt * c * c + 2.0 * p.rt * s * c,
            (p.rr - p.tt) * s * c + p.rt * (c * c - s * s)};
}

}  // namespace

PolarStress polar_components(const StressTensor& s, double angle) {
    const double p = 0.5 * (s.xx + s.yy), q = 0.5 * (s.xx - s.yy), c2 = std::cos(2.0 * angle), s2 = std::sin(2.0 * angle);
    return {p + q * c2 + s.xy * s2, p - q * c2 - s.xy * s2, -q * s2 + s.xy * c2};
}

PolarStress kirsch_stress(const StressTensor& far, double a, double r, double angle) {
    const double p = 0.5 * (far.xx + far.yy), q = 0.5 * (far.xx - far.yy), t = far.xy;
    const double a2 = a * a / (r * r), a4 = a2 * a2, c2 = std::cos(2.0 * angle), s2 = std::sin(2.0 * angle);
    return {p * (1.0 - a2) + (q * c2 + t * s2) * (1.0 - 4.0 * a2 + 3.0 * a4), p * (1.0 + a2) - (q * c2 + t * s2) * (1.0 + 3.0 * a4),
            (-q * s2 + t * c2) * (1.0 + 2.0 * a2 - 3.0 * a4)};
}

PrincipalStress principal_stresses(const StressTensor& s) {
    const double p = 0.5 * (s.xx + s.yy), radius = std::hypot(0.5 * (s.xx - s.yy), s.xy);
    // ½ atan2(2τ, σxx − σyy) is the direction of the algebraically larger one; the major is across it.
    double angle = 0.5 * std::atan2(2.0 * s.xy, s.xx - s.yy) + 0.5 * std::numbers::pi;
    if (angle > 0.5 * std::numbers::pi) angle -= std::numbers::pi;
    return {p - radius, p + radius, angle};
}

StressTensor sector_stress(const Model& m, const AssemblyState& a, double cx, double cy, double inner, double outer, double angle,
                           double half_width, std::size_t* contacts) {
    const DiskMotion& d = a.disks;
    const Contacts& c = a.contacts;
    StressTensor s;
    std::size_t counted = 0;
    for (std::size_t k = 0; k < c.size(); ++k) {
        const std::int32_t i = c.i[k], j = c.j[k];
        const double mx = 0.5 * (d.x[i] + d.x[j]) - cx, my = 0.5 * (d.y[i] + d.y[j]) - cy, r = std::hypot(mx, my);
        if (r < inner || r > outer) continue;
        if (std::abs(std::remainder(std::atan2(my, mx) - angle, std::numbers::pi)) > half_width) continue;
        const double lx = d.x[j] - d.x[i], ly = d.y[j] - d.y[i];
        s.xx += c.fx[k] * lx;
        s.yy += c.fy[k] * ly;
        s.xy += 0.5 * (c.fx[k] * ly + c.fy[k] * lx);
        ++counted;
    }
    const double volume = 2.0 * half_width * (outer * outer - inner * inner) * m.thickness;
    if (contacts) *contacts = counted;
    return {s.xx / volume, s.yy / volume, s.xy / volume};
}

StressTensor kirsch_sector_average(const StressTensor& far, double a, double inner, double outer, double angle, double half_width) {
    constexpr int points = 64;
    StressTensor sum;
    double weight = 0.0;
    for (int p = 0; p < points; ++p) {
        const double r = inner + (outer - inner) * (p + 0.5) / points;
        for (int q = 0; q < points; ++q) {
            const double phi = angle - half_width + 2.0 * half_width * (q + 0.5) / points;
            const StressTensor s = cartesian(kirsch_stress(far, a, r, phi), phi);
            sum.xx += s.xx * r;
            sum.yy += s.yy * r;
            sum.xy += s.xy * r;
            weight += r;
        }
    }
    return {sum.xx / weight, sum.yy / weight, sum.xy / weight};
}

StressSamples sample_stress(const Model& m, const AssemblyState& s, const Region& region, double radius, double spacing, double margin) {
    const Extent box = region_box(region);
    std::vector<StressTensor> found;
    // Each row of circles shifted along by the golden ratio's multiples of the spacing: a grid
    // in step with a lattice's pitch would see the same few places of its cell in every circle
    // (measured: σyy 1.7 % off on a hexagonal lattice at a spacing of 6 R, 0.7 % so shifted).
    const double golden = 0.5 * (std::sqrt(5.0) - 1.0);
    int row = 0;
    for (double y = box.bottom + radius + margin; y <= box.top - radius - margin; y += spacing, ++row)
        for (double x = box.left + radius + margin + spacing * (row * golden - std::floor(row * golden)); x <= box.right - radius - margin;
             x += spacing) {
            if (!region_holds(region, x, y, radius + margin)) continue;
            const AverageStress a = average_stress(m, s, x, y, radius);
            found.push_back({a.xx, a.yy, a.xy});
        }
    StressSamples out;
    out.samples = found.size();
    if (found.empty()) return out;
    for (const StressTensor& t : found) {
        out.mean.xx += t.xx / double(found.size());
        out.mean.yy += t.yy / double(found.size());
        out.mean.xy += t.xy / double(found.size());
    }
    for (const StressTensor& t : found) {
        out.spread.xx += (t.xx - out.mean.xx) * (t.xx - out.mean.xx);
        out.spread.yy += (t.yy - out.mean.yy) * (t.yy - out.mean.yy);
        out.spread.xy += (t.xy - out.mean.xy) * (t.xy - out.mean.xy);
    }
    const double n = double(std::max<std::size_t>(found.size() - 1, 1));
    out.spread = {std::sqrt(out.spread.xx / n), std::sqrt(out.spread.yy / n), std::sqrt(out.spread.xy / n)};
    return out;
}

}  // namespace rockdem::sim
