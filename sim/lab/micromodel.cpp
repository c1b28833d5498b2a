#include "sim/lab/micromodel.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>

namespace rockdem::sim {

namespace {

class MicroDriver {
public:
    MicroDriver(const ContactParams& params, const MicroSpecimen& specimen, const MicroProtocol& protocol)
        : params_(params), protocol_(protocol), length_(specimen.control_length()) {}

    // Prescribes relative displacements (m) on the contact and records the control volume.
    void displace(double normal_displacement, double tangential_displacement) {
        const ContactUpdate u = update_contact(params_, length_, state_, normal_displacement / length_,
                                               tangential_displacement / length_);
        state_ = u.state;
        ++step_;
        record(u);
    }

    void record(const ContactUpdate& u) {
        // The contact area w t and the control section L0 t coincide (w = L0), so the
        // control-volume stress F/(L0 t) is the contact stress itself.
        MicroRow row;
        row.step = step_;
        row.normal_strain = state_.normal_strain;  // g_n / L0
        row.tangential_strain = state_.tangential_strain;
        row.normal_stress = state_.normal_stress;
        row.tangential_stress = state_.tangential_stress;
        const bool shear = protocol_.kind == MicroTestKind::shear;
        row.strain = shear ? row.tangential_strain : row.normal_strain;
        row.stress = shear ? row.tangential_stress : row.normal_stress;
        row.tangent = shear ? u.tangent.tt : u.tangent.nn;
        row.normal_plastic_strain = state_.normal_plastic_strain;
        row.tangential_plastic_strain = state_.tangential_plastic_strain;
        row.alpha_tension = state_.alpha_tension;
        row.alpha_compression = state_.alpha_compression;
        row.alpha_shear = state_.alpha_shear;
        row.unstable = u.unstable;
        row.mode = state_.mode;
        row.events = u.events;
        rows_.push_back(row);
        const double magnitude = std::abs(row.stress);
        if (magnitude > peak_) peak_ = magnitude;
        else if (magnitude < peak_) past_peak_ = true;
    }

    // Cyclic tests unload on purpose, so only monotonic tests stop on the post-peak fraction.
    bool should_stop() const {
        return past_peak_ && protocol_.kind != MicroTestKind::cyclic_traction && protocol_.stop_fraction > 0.0 && std::abs(rows_.back().stress) < protocol_.stop_fraction * peak_;
    }

    // Strain still to go in the direction `sign` before the next elastic limit or cut-off:
    // steps are cut there, so peaks and breaks are recorded exactly, whatever the step.
    double strain_to_next_limit(double sign, bool shear) const {
        const ContactState& s = state_;
        if (!is_bonded(s.mode)) return std::numeric_limits<double>::infinity();
        double reach = std::numeric_limits<double>::infinity();
        const auto consider = [&](double limit_strain, double current) {
            const double d = sign * (limit_strain - current);
            if (d > 0.0) reach = std::min(reach, d);
        };
        if (shear) {
            const double yield = shear_yield(params_, s.alpha_shear, s.normal_stress);
            consider(s.tangential_plastic_strain + sign * yield / params_.tangential_modulus, s.tangential_strain);
            consider(sign * params_.tangential_cutoff / length_, s.tangential_strain);
        } else {
            const double yield = sign > 0.0 ? tension_yield(params_, s.alpha_tension) : compression_yield(params_, s.alpha_compression);
            consider(s.normal_plastic_strain + sign * yield / params_.normal_modulus, s.normal_strain);
            if (sign > 0.0) consider(params_.normal_cutoff / length_, s.normal_strain);
        }
        return reach;
    }

    // Monotonic loading in the direction `sign` until |strain| reaches `target`.
    void load_to(double target, double sign, bool shear) {
        const double increment = protocol_.strain_increment;
        while (!should_stop()) {
            const double current = shear ? state_.tangential_strain : state_.normal_strain;
            const double remaining = target - sign * current;
            if (remaining <= 1e-12 * increment) return;
            double step = std::min(increment, remaining);
            const double to_limit = strain_to_next_limit(sign, shear);
            if (to_limit > 1e-9 * increment && to_limit < step) step = to_limit;
            const double d = sign * step * length_;
            shear ? displace(0.0, d) : displace(d, 0.0);
            check_progress(current, shear ? state_.tangential_strain : state_.normal_strain);
        }
    }

    // Every step must move the controlled strain and keep the state finite: a step lost to
    // rounding, or an overflow, would otherwise repeat for ever.
    void check_progress(double before, double after) const {
        const MicroRow& r = rows_.back();
        const bool finite = std::isfinite(r.strain) && std::isfinite(r.stress) && std::isfinite(r.normal_stress) && std::isfinite(r.tangential_stress);
        if (finite && after != before) return;
        char at[160];
        std::snprintf(at, sizeof at, " at step %lld (strain %.6g, stress %.6g Pa)", static_cast<long long>(step_), r.strain, r.stress);
        throw std::runtime_error(std::string("the micromodel ") + (finite ? "made no progress" : "went non-finite") + at +
                                 ": a parameter is extreme for the contact (radius, moduli, strain_increment); see rockdem parameters");
    }

    // Elastic unloading to zero force: ε = ε^p exactly in the last step.
    void unload_to_zero_force() {
        const double du = protocol_.strain_increment * length_;
        while (state_.normal_stress > 0.0) {
            const double before = state_.normal_strain;
            const double to_zero = (state_.normal_strain - state_.normal_plastic_strain) * length_;
            displace(-std::min(du, to_zero), 0.0);
            check_progress(before, state_.normal_strain);
        }
    }

    std::vector<MicroRow> run() {
        // The rows a monotonic path takes, at once: growing by doubling would map, copy and fault
        // in fresh pages at every doubling (glibc maps large blocks), the slowest part of a curve.
        rows_.reserve(std::size_t(std::min(1e6, protocol_.max_strain / protocol_.strain_increment)) + 64);
        record(ContactUpdate{{{params_.normal_modulus, 0.0, 0.0, params_.tangential_modulus}, false, 0}, state_});
        switch (protocol_.kind) {
        case MicroTestKind::traction: load_to(protocol_.max_strain, 1.0, false); break;
        case MicroTestKind::compression: load_to(protocol_.max_strain, -1.0, false); break;
        case MicroTestKind::cyclic_traction:
            for (double at : protocol_.unload_at_strains) {
                load_to(at, 1.0, false);
                unload_to_zero_force();
            }
            load_to(protocol_.max_strain, 1.0, false);
            break;
        case MicroTestKind::shear:
            // Apply p in one elastic step (validation keeps p below the compression strength).
            displace(-protocol_.normal_stress / params_.normal_modulus * length_, 0.0);
            load_to(protocol_.max_strain, 1.0, true);
            break;
        }
        return std::move(rows_);
    }

private:
    const ContactParams& params_;
    const MicroProtocol& protocol_;
    const double length_;
    ContactState state_;
    std::int64_t step_ = 0;
    double peak_ = 0.0;
    bool past_peak_ = false;
    std::vector<MicroRow> rows_;
};

}  // namespace

std::vector<MicroRow> run_micromodel(const ContactParams& params, const MicroSpecimen& specimen,
                                     const MicroProtocol& protocol) {
    return MicroDriver(params, specimen, protocol).run();
}

}  // namespace rockdem::sim
