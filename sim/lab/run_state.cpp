#include "sim/lab/run_state.h"

namespace rockdem::sim {

namespace {

// Each struct's fields in one list, for writing and reading alike.
template <class Stream, class State>
void contact_fields(Stream& s, State& c) {
    s(c.mode, c.normal_strain, c.tangential_strain, c.normal_plastic_strain, c.tangential_plastic_strain, c.alpha_tension,
      c.alpha_compression, c.alpha_shear, c.initial_gap_strain, c.normal_stress, c.tangential_stress, c.h_tension,
      c.h_compression, c.h_shear, c.in_touch, c.history);
}

template <class Stream, class Bond>
void bond_fields(Stream& s, Bond& b) {
    s(b.mode, b.contact_shear, b.bond_normal, b.bond_shear, b.bond_moment, b.opening, b.history);
}

template <class Stream, class Row>
void row_fields(Stream& s, Row& r) {
    s(r.step, r.time, r.strain, r.stress, r.lateral_strain, r.kinetic_ratio, r.unbalanced_ratio, r.control, r.iterations,
      r.unstable, r.yielded, r.softened, r.broken_tension, r.broken_shear, r.reclosed, r.confining);
}

template <class Stream, class C>
void crack_fields(Stream& s, C& c) {
    s(c.contact, c.step, c.strain, c.x, c.y, c.tension);
}

struct Out {
    ByteWriter& w;
    template <class... T>
    void operator()(const T&... fields) { (put(fields), ...); }
    template <class T>
    void put(const T& v) { w.put(v); }
    void put(const ContactState& c) { contact_fields(*this, c); }
    void put(const ParallelBondState& b) { bond_fields(*this, b); }
    void put(const ShownContactState& c) {
        for_each_shown_field([this](const auto& field) { put(field); }, c);
    }
    void put(const MacroRow& r) { row_fields(*this, r); }
    void put(const Crack& c) { crack_fields(*this, c); }
    template <class T>
        requires std::is_class_v<T>
    void put(const std::vector<T>& v) {
        w.put(std::uint64_t(v.size()));
        for (const T& x : v) put(x);
    }
};

struct In {
    ByteReader& r;
    template <class... T>
    void operator()(T&... fields) { (get(fields), ...); }
    template <class T>
    void get(T& v) { r.get(v); }
    void get(ContactState& c) { contact_fields(*this, c); }
    void get(ParallelBondState& b) { bond_fields(*this, b); }
    void get(ShownContactState& c) {
        for_each_shown_field([this](auto& field) { get(field); }, c);
    }
    void get(MacroRow& row) { row_fields(*this, row); }
    void get(Crack& c) { crack_fields(*this, c); }
    template <class T>
        requires std::is_class_v<T>
    void get(std::vector<T>& v) {
        v.resize(r.count(1));
        for (T& x : v) get(x);
    }
};

template <class Stream, class W>
void wall_contact_lists(Stream& s, W& w) {
    s(w.disk, w.wall, w.length, w.rest_gap, w.state, w.fx, w.fy, w.moment);
}

template <class Stream, class C, class W>
void contact_lists(Stream& s, C& c, W& w) {
    s(c.i, c.j, c.length, c.rest_distance, c.state, c.fx, c.fy, c.moment_i, c.moment_j, c.bond_state);
    wall_contact_lists(s, w);
}

template <class Stream, class A>
void assembly_fields(Stream& s, A& a) {
    auto& d = a.model.disks;
    for_each_motion_field([&](auto& field) { s(field); }, a.state.disks);
    s(d.radius, d.mass, d.inertia, d.x0, d.y0, d.role);
    contact_lists(s, a.state.contacts, a.state.wall_contacts);
    s(a.model.thickness);
}

template <class Stream, class V>
void view_fields(Stream& s, V& v) {
    auto& d = v.disks;  // positions and velocities: a view keeps no resultants
    s(d.x, d.y, d.theta, d.vx, d.vy, d.omega, v.contacts, v.contact_fx, v.contact_fy, v.wall_y);
    wall_contact_lists(s, v.wall_contacts);
}

template <class Stream, class A>
void walls_fields(Stream& s, A& a) {
    std::uint64_t n = a.model.walls.size();
    s(n);
    if constexpr (!std::is_const_v<A>) {
        a.model.walls.resize(std::size_t(n));
        a.state.wall_y.resize(std::size_t(n));
    }
    for (std::size_t k = 0; k < n; ++k) s(a.state.wall_y[k], a.model.walls[k].y0, a.model.walls[k].facing);
}

template <class Stream, class R>
void result_fields(Stream& s, R& r) {
    auto& c = r.first_crack;
    s(r.rows, r.peak, c.step, c.contact, c.x, c.y, c.strain, c.tension, r.steps, r.time_step, r.newton_iterations,
      r.factorizations, r.multigrid_builds, r.evaluations, r.relaxation_steps, r.capped_relaxations, r.stopped_because,
      r.non_finite_disk);
    auto& f = r.confinement;
    s(f.steps, f.axial_strain, f.lateral_strain, f.axial_stress, f.unbalanced_ratio, f.settled, r.cracks);
}

template <class Stream, class S>
void search_fields(Stream& s, S& search) {
    s(search.margin, search.x_searched, search.y_searched, search.wall_contact_of, search.top_wall_searched);
}

template <class Stream, class A>
void assembly_state_fields(Stream& s, A& a) {
    for_each_motion_field([&](auto& field) { s(field); }, a.disks);
    contact_lists(s, a.contacts, a.wall_contacts);
    s(a.wall_y);
}

template <class Stream, class S>
void run_fields(Stream& s, S& state) {
    s(state.model);
    assembly_state_fields(s, state.assembly);
    s(state.implicit);
    auto& e = state.explicit_state;
    s(e.time_step, e.top_velocity, e.bottom_velocity, e.moved_since_search);
    search_fields(s, e.search);
    auto& i = state.implicit_state;
    auto& c = i.converged;
    auto& p = i.path;
    s(i.lambda, c.disks.x, c.disks.y, c.disks.theta, c.wall_y, c.contacts, c.walls, c.bonds, c.lambda, p.mode, p.step, p.after_relaxation, p.failed_tries, p.tries_skipped, p.failed_openings, p.openings_skipped, p.failed_polishes, p.polishes_skipped, p.homogeneous_softening, p.opening_step,
      p.controlled, p.last_increment, p.secant, p.secant_open, p.chord, p.earlier_chord, p.last_force, p.peak_force, p.limit_fraction, p.jump_fraction, i.factorizations, i.multigrid_builds, i.evaluations, i.softening_contacts);
    search_fields(s, i.search);
    auto& f = i.factored;
    s(f.rows, f.outer, f.inner, f.values, f.unknowns, f.contact, f.opening, f.multigrid, f.krylov_spent, f.tangents);
    auto& t = state.test;
    s(t.running, t.top_start, t.bottom_start, t.width_start, t.confining, t.below_since, t.path_length, t.still_since);
    result_fields(s, t.result);
}

}  // namespace

void write(ByteWriter& out, const Assembly& a) {
    Out s{out};
    assembly_fields(s, a);
    walls_fields(s, a);
}

void read(ByteReader& in, Assembly& a) {
    In s{in};
    assembly_fields(s, a);
    walls_fields(s, a);
}

void write(ByteWriter& out, const ViewState& v) {
    Out s{out};
    view_fields(s, v);
}

void read(ByteReader& in, ViewState& v) {
    In s{in};
    view_fields(s, v);
}

void write(ByteWriter& out, const UniaxialResult& r) {
    Out s{out};
    result_fields(s, r);
}

void read(ByteReader& in, UniaxialResult& r) {
    In s{in};
    result_fields(s, r);
}

void write(ByteWriter& out, const RunState& state) {
    Out s{out};
    run_fields(s, state);
}

void read(ByteReader& in, RunState& state) {
    In s{in};
    run_fields(s, state);
}

std::string state_bytes(const RunState& s) {
    ByteWriter out;
    write(out, s);
    return out.bytes();
}

}  // namespace rockdem::sim
