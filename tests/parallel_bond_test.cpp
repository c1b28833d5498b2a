// The linear parallel bond (sim/law/parallel_bond.h) against its closed forms: the bond is a
// beam section of area Ā = 2 R̄ t and inertia Ī = (2/3) R̄³ t under axial pull, shear and
// bending; it breaks at the stress its criterion states; the linear contact carries no
// tension, slides at μ F_n, and remains after the break; the strengths drawn per bond have the
// spread they are drawn from; the explicit solver steps a bonded pair with those forces, and
// the implicit one finds the equilibria of bonded disks with them (its tangent with rotations).
#include "sim/law/parallel_bond.h"
#include "sim/lab/uniaxial_test.h"
#include "sim/solvers/explicit/explicit_solver.h"
#include "sim/solvers/implicit/implicit_solver.h"

#include "sim_params.h"

#include <doctest/doctest.h>

#include <array>
#include <cmath>
#include <stdexcept>
#include <vector>

using namespace rockdem::sim;

namespace {

// Potyondy & Cundall's Lac du Bonnet granite (PFC2D): E_c = Ē_c = 62 GPa, k_n/k_s = k̄_n/k̄_s = 2.5,
// μ = 0.5, λ̄ = 1, σ̄_c = τ̄_c = 157 ± 36 MPa.
ParallelBondParams granite() {
    ParallelBondParams p;
    p.contact_modulus = 62e9;
    p.stiffness_ratio = 2.5;
    p.friction = 0.5;
    p.radius_multiplier = 1.0;
    p.bond_modulus = 62e9;
    p.bond_stiffness_ratio = 2.5;
    p.tensile_strength = {157e6, 36e6};
    p.shear_strength = {157e6, 36e6};
    return p;
}

constexpr double ra = 0.4e-3, rb = 0.6e-3, thickness = 1.0;

BondSection section(double tensile = 1e12, double shear = 1e12) { return bond_section(granite(), ra, rb, thickness, tensile, shear); }

// The state after moving by `motion` in `steps` equal steps from a bonded pair just touching.
ParallelBondUpdate moved(const BondSection& s, PairMotion motion, int steps = 1, ParallelBondParams p = granite()) {
    ParallelBondUpdate u;
    const double gap_end = motion.gap;
    for (int k = 1; k <= steps; ++k) {
        PairMotion step{gap_end * k / steps, motion.normal_increment / steps, motion.shear_increment / steps, motion.rotation_increment / steps};
        u = update_parallel_bond(p, s, u.state, step);
    }
    return u;
}

}  // namespace

TEST_SUITE_BEGIN("unit");

TEST_CASE("parallel bond: its section – R̄ = λ̄ min(R_A, R_B), Ā = 2 R̄ t, Ī = (2/3) R̄³ t, k̄_n = Ē_c/(R_A + R_B)") {
    const BondSection s = section();
    CHECK(s.radius == 0.4e-3);
    CHECK(s.area == doctest::Approx(2.0 * 0.4e-3).epsilon(1e-15));
    CHECK(s.inertia == doctest::Approx(2.0 / 3.0 * std::pow(0.4e-3, 3)).epsilon(1e-15));
    CHECK(s.bond_normal_stiffness == doctest::Approx(62e9 / 1e-3).epsilon(1e-15));
    CHECK(s.bond_shear_stiffness == doctest::Approx(62e9 / 1e-3 / 2.5).epsilon(1e-15));
    ParallelBondParams half = granite();
    half.radius_multiplier = 0.5;
    CHECK(bond_section(half, ra, rb, 2.0, 1.0, 1.0).radius == 0.2e-3);
    CHECK(bond_section(half, ra, rb, 2.0, 1.0, 1.0).area == doctest::Approx(2.0 * 0.2e-3 * 2.0).epsilon(1e-15));
}

TEST_CASE("parallel bond: axial pull, shear and bending give the beam section's force and moment to 1e-10") {
    const BondSection s = section();
    const double kn = s.bond_normal_stiffness, ks = s.bond_shear_stiffness;
    // Pulled 1 µm apart in 10 steps (no overlap: the linear contact carries nothing).
    const ParallelBondUpdate pull = moved(s, {1e-6, 1e-6, 0.0, 0.0}, 10);
    CHECK(std::abs(pull.normal_force / (kn * s.area * 1e-6) - 1.0) < 1e-10);
    CHECK(std::abs(bond_stress(s, pull.state).tensile / (kn * 1e-6) - 1.0) < 1e-10);
    CHECK(pull.shear_force == 0.0);
    CHECK(pull.moment == 0.0);
    // Slid 0.5 µm along s at zero gap.
    const ParallelBondUpdate slid = moved(s, {0.0, 0.0, 0.5e-6, 0.0}, 10);
    CHECK(std::abs(slid.shear_force / (ks * s.area * 0.5e-6) - 1.0) < 1e-10);
    CHECK(std::abs(bond_stress(s, slid.state).shear / (ks * 0.5e-6) - 1.0) < 1e-10);
    CHECK(slid.normal_force == 0.0);
    // Bent by θ_j − θ_i = 1e-3 rad: M̄ = k̄_n Ī θ, and the periphery's stress M̄ R̄ / Ī = k̄_n R̄ θ.
    const ParallelBondUpdate bent = moved(s, {0.0, 0.0, 0.0, 1e-3}, 10);
    CHECK(std::abs(bent.moment / (kn * s.inertia * 1e-3) - 1.0) < 1e-10);
    CHECK(std::abs(bond_stress(s, bent.state).tensile / (kn * s.radius * 1e-3) - 1.0) < 1e-10);
    CHECK(bent.normal_force == 0.0);
    // A closed bond pushes back (compression negative), the linear contact adding k_n × overlap.
    const ParallelBondUpdate pushed = moved(s, {-1e-6, -1e-6, 0.0, 0.0}, 10);
    CHECK(std::abs(pushed.normal_force / -((kn * s.area + s.normal_stiffness) * 1e-6) - 1.0) < 1e-10);
    // The tangent of an elastic step is the section's.
    CHECK(pull.normal_tangent == kn * s.area);
    CHECK(bent.rotation_tangent == kn * s.inertia);
    CHECK(pushed.normal_tangent == kn * s.area + s.normal_stiffness);
}

TEST_CASE("parallel bond: it breaks at the stress it states – in tension, in shear and in bending – and not before") {
    const double strength = 100e6;
    const BondSection s = section(strength, strength);
    const double kn = s.bond_normal_stiffness, ks = s.bond_shear_stiffness;
    const auto step_to = [&](PairMotion to, double stress_per_unit, int& broke_at, std::uint32_t& events, double& last_stress) {
        ParallelBondState state;
        broke_at = -1;
        for (int k = 1; k <= 2000 && broke_at < 0; ++k) {
            const ParallelBondUpdate u = update_parallel_bond(granite(), s, state, {0.0, to.normal_increment, to.shear_increment, to.rotation_increment});
            if (u.events) {
                broke_at = k;
                events = u.events;
                CHECK(u.normal_force == 0.0);
                CHECK(u.shear_force == 0.0);
                CHECK(u.moment == 0.0);
            } else {
                last_stress = stress_per_unit * k;
            }
            state = u.state;
        }
    };
    int at = 0;
    std::uint32_t events = 0;
    double before = 0.0;
    // Pull in steps of 1/1000 of the opening at the strength: it breaks at step 1000 (the stress
    // then equals σ̄_c to round-off, and ≥ counts) or 1001, in tension, and carried 999/1000 of it before.
    const double opening = strength / kn;
    step_to({0.0, opening / 1000.0, 0.0, 0.0}, kn * opening / 1000.0, at, events, before);
    CHECK((at == 1000 || at == 1001));
    CHECK(events == event_broken_tension);
    CHECK(before >= 0.999 * strength * (1.0 - 1e-12));
    CHECK(before < strength);
    const double slip = strength / ks;
    step_to({0.0, 0.0, slip / 1000.0, 0.0}, ks * slip / 1000.0, at, events, before);
    CHECK((at == 1000 || at == 1001));
    CHECK(events == event_broken_shear);
    CHECK(before < strength);
    // Bending: σ̄ = k̄_n R̄ θ reaches σ̄_c at θ = σ̄_c / (k̄_n R̄); a bending break is a tensile one.
    const double turn = strength / (kn * s.radius);
    step_to({0.0, 0.0, 0.0, turn / 1000.0}, kn * s.radius * turn / 1000.0, at, events, before);
    CHECK((at == 1000 || at == 1001));
    CHECK(events == event_broken_tension);
    CHECK(before < strength);
    // Pull and bending add on the periphery: half each breaks it where either alone would not.
    ParallelBondState state;
    ParallelBondUpdate u = update_parallel_bond(granite(), s, state, {0.0, 0.51 * opening, 0.0, 0.0});
    CHECK(u.events == 0);
    u = update_parallel_bond(granite(), s, u.state, {0.0, 0.0, 0.0, 0.5 * turn});
    CHECK(u.events == event_broken_tension);
}

TEST_CASE("parallel bond: the linear contact carries no tension, slides at μ F_n, and remains after the bond breaks") {
    const BondSection s = section(1.0, 1.0);  // breaks at its first load
    ParallelBondUpdate u = update_parallel_bond(granite(), s, {}, {1e-7, 1e-7, 0.0, 0.0});
    REQUIRE(u.state.mode == ContactMode::broken_tension);
    u = update_parallel_bond(granite(), s, u.state, {2e-7, 1e-7, 0.0, 0.0});
    CHECK(u.normal_force == 0.0);  // open: nothing
    CHECK(u.normal_tangent == 0.0);
    // Back into an overlap of 0.1 µm: k_n × overlap, and a shear spring sliding at 0.5 × that.
    u = update_parallel_bond(granite(), s, u.state, {-1e-7, -3e-7, 0.0, 0.0});
    const double fn = -s.normal_stiffness * 1e-7;
    CHECK(u.normal_force == doctest::Approx(fn).epsilon(1e-12));
    u = update_parallel_bond(granite(), s, u.state, {-1e-7, 0.0, 1e-9, 0.0});
    CHECK(u.shear_force == doctest::Approx(s.shear_stiffness * 1e-9).epsilon(1e-12));
    CHECK(u.shear_tangent == s.shear_stiffness);
    u = update_parallel_bond(granite(), s, u.state, {-1e-7, 0.0, 1e-6, 0.0});
    CHECK(u.shear_force == doctest::Approx(0.5 * -fn).epsilon(1e-12));
    CHECK(u.shear_tangent == 0.0);  // sliding
    // …its force following the normal spring: dF_s/dg_n = −μ k_n for F_s > 0, as a difference quotient says.
    const ParallelBondState before = u.state;
    const double h = 1e-10;
    const double closer = update_parallel_bond(granite(), s, before, {-1e-7 - h, -h, 1e-6, 0.0}).shear_force;
    const double wider = update_parallel_bond(granite(), s, before, {-1e-7 + h, h, 1e-6, 0.0}).shear_force;
    CHECK(u.shear_normal_tangent == -0.5 * s.normal_stiffness);
    CHECK((wider - closer) / (2.0 * h) == doctest::Approx(u.shear_normal_tangent).epsilon(1e-6));
    CHECK(u.moment == 0.0);
    CHECK(u.state.history == event_broken_tension);
}

TEST_CASE("parallel bond: strengths drawn per bond have the spread they are drawn from – the same seed, the same strengths") {
    Random random(7), again(7);
    const StrengthSpread spread{157e6, 36e6};
    const int n = 200000;
    double sum = 0.0, squares = 0.0;
    int negative = 0, different = 0;
    for (int k = 0; k < n; ++k) {
        const double v = draw_strength(spread, random);
        negative += v < 0.0;
        different += v != draw_strength(spread, again);
        sum += v;
        squares += v * v;
    }
    CHECK(negative == 0);
    CHECK(different == 0);
    const double mean = sum / n, deviation = std::sqrt(squares / n - mean * mean);
    // Four standard errors: 36e6/√n × 4 for the mean; the deviation's relative error is about 1/√(2n).
    CHECK(std::abs(mean - 157e6) < 4.0 * 36e6 / std::sqrt(double(n)));
    CHECK(std::abs(deviation / 36e6 - 1.0) < 4.0 / std::sqrt(2.0 * n));
}

TEST_SUITE_END();

// The explicit solver over two bonded disks: one step from a displaced, turning or sliding pair
// gives the beam section's force and moment (the bond's increments from the pair's motion).
namespace {

struct BondedPair {
    Assembly assembly;
    ExplicitState run;
};

BondedPair bonded_pair() {
    Disks disks;
    disks.add(0.0, 0.0, ra);
    disks.add(ra + rb, 0.0, rb);
    BondedPair p;
    p.assembly.set_disks(std::move(disks), 2630.0, thickness);
    p.assembly.add_bond(0, 1);
    return p;
}

}  // namespace

TEST_SUITE_BEGIN("unit");

TEST_CASE("parallel bond in the explicit solver: a pull, a turn and a slide of two bonded disks give the beam section's force and moment") {
    const ContactChoice law(granite(), 3);
    const auto [tensile, shear] = bond_strengths(law, 0);
    const BondSection s = bond_section(granite(), ra, rb, thickness, tensile, shear);
    {
        BondedPair p = bonded_pair();
        ExplicitSolver solver(p.assembly.model, p.assembly.state, p.run, law, ExplicitSettings{});
        p.assembly.state.disks.x[1] += 1e-7;  // pulled along n = x
        solver.step(0.0, 0.0);
        const Contacts& c = p.assembly.state.contacts;
        CHECK(std::abs(c.fx[0] / (s.bond_normal_stiffness * s.area * 1e-7) - 1.0) < 1e-10);
        CHECK(c.fy[0] == 0.0);
        CHECK(c.state[0].mode == ContactMode::bonded);
    }
    {
        BondedPair p = bonded_pair();
        ExplicitSolver solver(p.assembly.model, p.assembly.state, p.run, law, ExplicitSettings{});
        const double dt = solver.time_step(), omega = 1.0;
        p.assembly.state.disks.omega[1] = omega;  // θ_j − θ_i = ω dt over the step
        solver.step(0.0, 0.0);
        const Contacts& c = p.assembly.state.contacts;
        const double bending = s.bond_normal_stiffness * s.inertia * omega * dt;
        CHECK(std::abs(c.bond_state[0].bond_moment / bending - 1.0) < 1e-10);
        // The spin also slides the contact point by −R_j ω dt: each disk takes R × that shear force besides ±M̄.
        const double shear_force = -s.bond_shear_stiffness * s.area * rb * omega * dt;
        CHECK(std::abs(c.fy[0] / shear_force - 1.0) < 1e-10);  // s = (0, 1)
        CHECK(std::abs((c.moment_i[0] - ra * shear_force) / bending - 1.0) < 1e-10);
        CHECK(std::abs((c.moment_j[0] - rb * shear_force) / -bending - 1.0) < 1e-10);
    }
    {
        BondedPair p = bonded_pair();
        ExplicitSolver solver(p.assembly.model, p.assembly.state, p.run, law, ExplicitSettings{});
        const double dt = solver.time_step(), v = 1e-3;
        p.assembly.state.disks.vy[1] = v;  // slides along s = (0, 1)
        solver.step(0.0, 0.0);
        const Contacts& c = p.assembly.state.contacts;
        CHECK(std::abs(c.fy[0] / (s.bond_shear_stiffness * s.area * v * dt) - 1.0) < 1e-10);
        CHECK(c.moment_i[0] == doctest::Approx(ra * c.fy[0]).epsilon(1e-12));
    }
}

// Viscous contact damping acts on bonds as on the paper's law's contacts: dashpots of ζ × 2
// √(m_red k), k the bond's and the linear contact's stiffness together (law_step.h).
TEST_CASE("parallel bond in the explicit solver: a bonded pair opening at v takes its dashpot's 2 ζ √(m_red k) v") {
    const ContactChoice law(granite(), 3);
    const auto [tensile, shear] = bond_strengths(law, 0);
    const BondSection s = bond_section(granite(), ra, rb, thickness, tensile, shear);
    BondedPair p = bonded_pair();
    ExplicitSettings settings;
    settings.viscous_damping = 0.2;
    ExplicitSolver solver(p.assembly.model, p.assembly.state, p.run, law, settings);
    const double v = 1e-3;
    p.assembly.state.disks.vx[1] = v;  // opening along n = x from the bonded position: the dashpot alone
    solver.step(0.0, 0.0);
    const DiskModel& m = p.assembly.model.disks;
    const double reduced = m.mass[0] * m.mass[1] / (m.mass[0] + m.mass[1]);
    const double k = s.bond_normal_stiffness * s.area + s.normal_stiffness;
    const double expected = 2.0 * settings.viscous_damping * std::sqrt(reduced * k) * v;
    CHECK(std::abs(p.assembly.state.contacts.fx[0] / expected - 1.0) < 1e-10);
}

TEST_CASE("parallel bond in the explicit solver: a pair pulled past its strength breaks in tension, once, and then carries nothing") {
    ParallelBondParams weak = granite();
    weak.tensile_strength = {1e6, 0.0};
    const ContactChoice law(weak, 1);
    BondedPair p = bonded_pair();
    ExplicitSettings settings;
    settings.local_damping = 0.0;
    ExplicitSolver solver(p.assembly.model, p.assembly.state, p.run, law, settings);
    const BondSection s = bond_section(weak, ra, rb, thickness, 1e6, 157e6);
    p.assembly.state.disks.x[1] += 0.9 * 1e6 / s.bond_normal_stiffness;  // 90 % of the opening at σ̄_c …
    CHECK(solver.step(0.0, 0.0).broken_tension == 0);
    CHECK(p.assembly.state.contacts.fx[0] == doctest::Approx(0.9 * 1e6 * s.area).epsilon(1e-9));
    p.assembly.state.disks.x[1] += 0.5 * 1e6 / s.bond_normal_stiffness;  // … then beyond it (the pair moved back a little)
    int broken = 0;
    for (int k = 0; k < 50; ++k) {
        const bool breaks = solver.step(0.0, 0.0).broken_tension > 0;
        if (breaks) CHECK(p.assembly.state.contacts.fx[0] == 0.0);  // open and unbonded: nothing, from that step on
        broken += breaks;
    }
    CHECK(broken == 1);
    CHECK(p.assembly.state.contacts.state[0].mode == ContactMode::broken_tension);
}

// PFC's disk–platen contact: the linear contact on the true gap, k_n = 2 E_c t, k_s = k_n/κ,
// sliding at the platens' friction.
TEST_CASE("parallel bond in the explicit solver: a disk pressed and dragged by a platen takes PFC's linear contact, k_n = 2 E_c t") {
    const ParallelBondParams p = granite();
    const double kn = 2.0 * p.contact_modulus * thickness, ks = kn / p.stiffness_ratio;
    const auto pressed_disk = [] {
        Disks disks;
        disks.add(0.0, 0.0, ra);
        BondedPair d;
        d.assembly.set_disks(std::move(disks), 2630.0, thickness);
        d.assembly.add_wall(-ra, 1.0);
        d.assembly.add_wall(ra, -1.0);
        return d;
    };
    ExplicitSettings settings;
    settings.local_damping = 0.0;
    settings.wall_friction = 0.3;
    const double overlap = 1e-8;
    {
        BondedPair d = pressed_disk();
        ExplicitSolver solver(d.assembly.model, d.assembly.state, d.run, ContactChoice(p, 1), settings);
        REQUIRE(d.assembly.state.wall_contacts.size() == 2);
        d.assembly.state.wall_y[1] -= overlap;
        solver.step(0.0, 0.0);
        CHECK(std::abs(platen_force(d.assembly.state, 1) / (kn * overlap) - 1.0) < 1e-10);  // pushes the top platen up
        CHECK(platen_force(d.assembly.state, 0) == 0.0);  // the bottom one only touches
    }
    for (const double v : {1e-3, 100.0}) {  // a slow drag sticks (k_s × slip), a fast one slides (μ × F_n)
        CAPTURE(v);
        BondedPair d = pressed_disk();
        ExplicitSolver solver(d.assembly.model, d.assembly.state, d.run, ContactChoice(p, 1), settings);
        d.assembly.state.wall_y[1] -= overlap;
        d.assembly.state.disks.vx[0] = v;
        solver.step(0.0, 0.0);
        const WallContacts& w = d.assembly.state.wall_contacts;
        const double slip = v * solver.time_step();  // the disk moves along +x under the still top platen
        const double expected = std::min(ks * slip, settings.wall_friction * kn * overlap);
        CHECK(std::abs(std::abs(w.fx[1]) / expected - 1.0) < 1e-10);
        CHECK((ks * slip > settings.wall_friction * kn * overlap) == (v > 1.0));
        CHECK(w.fx[1] < 0.0);  // against the motion
        CHECK(w.moment[1] == doctest::Approx(ra * w.fx[1] * -1.0).epsilon(1e-12));
    }
}

// The implicit solver over bonded disks whose rotations are free: its equilibria against the
// beam section's closed form (grip disks held sideways, settings tight enough for 1e-10).
namespace {

ImplicitSettings tight_settings() {
    ImplicitSettings settings;
    settings.lateral_grips_fixed = true;
    settings.force_tolerance = 1e-13;
    settings.energy_tolerance = 1e-20;
    return settings;
}

Assembly disks_in_a_row(const std::vector<std::array<double, 2>>& centres, const std::vector<DiskRole>& roles, double radius) {
    Disks disks;
    for (std::size_t k = 0; k < centres.size(); ++k) disks.add(centres[k][0], centres[k][1], radius, roles[k]);
    Assembly a;
    a.set_disks(std::move(disks), 2630.0, thickness);
    for (std::int32_t k = 0; k + 1 < std::int32_t(centres.size()); ++k) a.add_bond(k, k + 1);
    return a;
}

}  // namespace

TEST_SUITE_BEGIN("unit");

TEST_CASE("parallel bond in the implicit solver: a pulled pair carries k̄_n Ā δ, and sheared disks free to turn balance F_s and M̄ as the beam does") {
    const ContactChoice law(granite(), 3);
    const double r = 0.5e-3;
    {  // A vertical pair, the top grip pulled by δ.
        Assembly a = disks_in_a_row({{0.0, 0.0}, {0.0, 2.0 * r}}, {DiskRole::bottom_grip, DiskRole::top_grip}, r);
        ImplicitState run;
        ImplicitSolver solver(a.model, a.state, run, law, tight_settings(), 2.0 * r, 1.0);
        const double delta = 1e-7;
        REQUIRE(solver.solve_displacement(delta).converged);
        const auto [tensile, shear] = bond_strengths(law, 0);
        const BondSection s = bond_section(granite(), r, r, thickness, tensile, shear);
        CHECK(std::abs(a.state.contacts.fy[0] / (s.bond_normal_stiffness * s.area * delta) - 1.0) < 1e-10);  // pulls disk i up
        CHECK(std::abs(a.state.contacts.bond_state[0].bond_moment) < 1e-12 * s.bond_normal_stiffness * s.area * delta * r);
    }
    {  // Three disks in a row; the middle one (the top grip) moved up by δ, the outer ones (the
       // bottom grip) turn freely. Disk L's balance R F_s + M̄ = 0 with F_s = k_s (δ − R θ_L) and
       // M̄ = −k_b θ_L gives θ_L = R k_s δ / (R² k_s + k_b), k_s = k̄_s Ā, k_b = k̄_n Ī.
        Assembly a = disks_in_a_row({{-2.0 * r, 0.0}, {0.0, 0.0}, {2.0 * r, 0.0}},
                                    {DiskRole::bottom_grip, DiskRole::top_grip, DiskRole::bottom_grip}, r);
        ImplicitState run;
        ImplicitSolver solver(a.model, a.state, run, law, tight_settings(), 2.0 * r, 1.0);
        const double delta = 1e-8;
        REQUIRE(solver.solve_displacement(delta).converged);
        const auto [tensile, shear] = bond_strengths(law, 0);
        const BondSection s = bond_section(granite(), r, r, thickness, tensile, shear);
        const double ks = s.bond_shear_stiffness * s.area, kb = s.bond_normal_stiffness * s.inertia;
        const DiskMotion& d = a.state.disks;
        const ParallelBondState& b = a.state.contacts.bond_state[0];
        // The bond's forces from the converged motion: g_t = d0 Δφ − R θ_L − R θ_C, θ_rel = θ_C − θ_L.
        const double slip = 2.0 * r * std::atan2(d.y[1] - d.y[0], d.x[1] - d.x[0]) - r * d.theta[0] - r * d.theta[1];
        CHECK(std::abs(b.bond_shear / (ks * slip) - 1.0) < 1e-10);
        CHECK(std::abs(b.bond_moment / (kb * (d.theta[1] - d.theta[0])) - 1.0) < 1e-10);
        // Equilibrium against the closed form, to the small rotation's φ = δ / 2R.
        const double theta = r * ks * delta / (r * r * ks + kb);
        MESSAGE("θ_L " << d.theta[0] << " rad (closed form " << theta << "), F_s " << b.bond_shear << " N, M̄ " << b.bond_moment << " N m");
        CHECK(std::abs(d.theta[0] / theta - 1.0) < 1e-6);
        CHECK(std::abs(d.theta[2] / -theta - 1.0) < 1e-6);
        CHECK(std::abs(d.theta[1]) < 1e-9 * theta);
        CHECK(std::abs(b.bond_shear / (ks * (delta - r * theta)) - 1.0) < 1e-6);
        CHECK(std::abs(r * b.bond_shear + b.bond_moment) < 1e-10 * std::abs(b.bond_moment));  // disk L balanced
    }
}

TEST_CASE("parallel bond in the implicit solver: a pulled pair's load steps land on the bond's strength, and it breaks there, once") {
    ParallelBondParams weak = granite();
    weak.tensile_strength = {1e7, 0.0};  // a first load step (2e-5 of H) reaches an eighth of it
    const ContactChoice law(weak, 1);
    const double r = 0.5e-3;
    Assembly a = disks_in_a_row({{0.0, 0.0}, {0.0, 2.0 * r}}, {DiskRole::bottom_grip, DiskRole::top_grip}, r);
    ImplicitSettings settings;
    settings.lateral_grips_fixed = true;
    ImplicitState run;
    ImplicitSolver solver(a.model, a.state, run, law, settings, 2.0 * r, 1.0);
    const BondSection s = bond_section(weak, r, r, thickness, 1e7, 157e6);
    double largest = 0.0;  // σ̄ of the bond before it breaks
    int breaks = 0;
    for (int step = 0; step < 200 && breaks == 0; ++step) {
        const LoadStep l = solver.advance();
        breaks += l.events.broken_tension;
        if (breaks == 0) largest = std::max(largest, bond_stress(s, a.state.contacts.bond_state[0]).tensile);
    }
    MESSAGE("the largest σ̄ before the break: " << largest << " Pa (strength 1e7 Pa)");
    REQUIRE(breaks == 1);
    CHECK(largest <= 1e7);
    CHECK(largest > 1e7 * (1.0 - 1e-6));
    CHECK(a.state.contacts.state[0].mode == ContactMode::broken_tension);
    CHECK(a.state.contacts.fy[0] == 0.0);
}

TEST_SUITE_END();

TEST_SUITE_BEGIN("unit");

// A square lattice of bonds 2R apart between grips: each column is a chain of bonds k̄_n Ā =
// Ē_c t in series, so σ/ε = Ē_c in traction; in compression the touching disks' linear contacts
// (k_n = E_c t) add E_c. To 1 % with the explicit solver, as the paper's law's lattice (the
// grips' inertia at 1/s); to 1e-6 with the implicit one (statics).
TEST_CASE("parallel bond: a square lattice's modulus is Ē_c in traction and Ē_c + E_c in compression (both solvers)") {
    ParallelBondParams p = granite();
    p.bond_modulus = 30e9;  // apart from E_c, so that the two cases tell the terms apart
    p.tensile_strength = p.shear_strength = {1e12, 0.0};
    for (const bool implicit : {false, true})
        for (const bool tension : {true, false}) {
            CAPTURE(implicit);
            CAPTURE(tension);
            rockdem::test::BondedPacking b = rockdem::test::bonded_square_packing(6, 12);
            UniaxialProtocol protocol;
            protocol.tension = tension;
            protocol.max_strain = 1e-4;
            protocol.strain_rate = 1.0;
            const SolverChoice solver = implicit ? SolverChoice(ImplicitSettings{}) : SolverChoice(ExplicitSettings{});
            UniaxialTest test(b.assembly, ContactChoice(p, 1), solver, protocol, b.frame);
            while (test.step()) {
            }
            const UniaxialResult r = test.finish();
            REQUIRE(r.rows.size() > 2);
            const MacroRow& last = r.rows.back();
            const double expected = tension ? p.bond_modulus : p.bond_modulus + p.contact_modulus;
            const std::string label = std::string(implicit ? "implicit " : "explicit ") + (tension ? "traction" : "compression");
            MESSAGE(label << ": sigma/epsilon " << last.stress / last.strain << " Pa, expected " << expected);
            CHECK(last.stress / last.strain == doctest::Approx(expected).epsilon(implicit ? 1e-6 : 1e-2));
            CHECK(last.broken_tension + last.broken_shear == 0);
            CHECK(std::isfinite(last.kinetic_ratio));
        }
    rockdem::test::BondedPacking b = rockdem::test::bonded_square_packing(3, 6);
    p.bond_modulus = 0.0;
    CHECK_THROWS_WITH_AS(UniaxialTest(b.assembly, ContactChoice(p, 1), SolverChoice(ExplicitSettings{}), UniaxialProtocol{}, b.frame),
                         doctest::Contains("contact parameters: bond_modulus (Ē_c) is 0; expected a finite number > 0"), std::invalid_argument);
}

TEST_SUITE_END();
