#include "sim/lab/excavation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <stdexcept>

namespace rockdem::sim {

DiskLoads traction_loads(const PerimeterShares& shares, const StressTensor& s, const DiskModel& disks, double thickness) {
    DiskLoads loads;
    loads.fx.assign(disks.size(), 0.0);
    loads.fy.assign(disks.size(), 0.0);
    loads.moment.assign(disks.size(), 0.0);
    for (std::size_t k = 0; k < shares.disk.size(); ++k) {
        const std::size_t d = std::size_t(shares.disk[k]);
        const double fx = (s.xx * shares.nx[k] + s.xy * shares.ny[k]) * thickness, fy = (s.xy * shares.nx[k] + s.yy * shares.ny[k]) * thickness;
        const double about_origin = (s.xy * shares.xnx[k] + s.yy * shares.xny[k] - s.xx * shares.ynx[k] - s.xy * shares.yny[k]) * thickness;
        loads.fx[d] += fx;
        loads.fy[d] += fy;
        loads.moment[d] += about_origin - (disks.x0[d] * fy - disks.y0[d] * fx);
    }
    return loads;
}

namespace {

// Keeps v's entries at `kept` (ascending), in their order; a vector not of `size` entries
// (a state the law does not keep) is left as it is.
template <class T>
void keep_entries(std::vector<T>& v, const std::vector<std::int32_t>& kept, std::size_t size) {
    if (v.size() != size) return;
    std::size_t to = 0;
    for (std::int32_t k : kept) v[to++] = v[std::size_t(k)];
    v.resize(to);
}

}  // namespace

std::vector<std::int32_t> remove_disks(Assembly& a, const std::vector<std::uint8_t>& removed, std::vector<double>& support_fx,
                                       std::vector<double>& support_fy, std::vector<double>& support_moment) {
    const std::size_t n = a.size();
    std::vector<std::int32_t> kept, new_index(n, -1);
    for (std::size_t k = 0; k < n; ++k)
        if (!removed[k]) {
            new_index[k] = std::int32_t(kept.size());
            kept.push_back(std::int32_t(k));
        }
    support_fx.assign(kept.size(), 0.0);
    support_fy.assign(kept.size(), 0.0);
    support_moment.assign(kept.size(), 0.0);
    DiskModel& md = a.model.disks;
    for (auto* v : {&md.radius, &md.mass, &md.inertia, &md.x0, &md.y0}) keep_entries(*v, kept, n);
    keep_entries(md.role, kept, n);
    for_each_motion_field([&](auto& v) { keep_entries(v, kept, n); }, a.state.disks);
    // The contacts between two kept disks stay, renumbered; one with a removed end becomes the
    // support of the other.
    Contacts& c = a.state.contacts;
    std::vector<std::int32_t> kept_contacts;
    for (std::size_t k = 0; k < c.size(); ++k) {
        const std::int32_t i = new_index[std::size_t(c.i[k])], j = new_index[std::size_t(c.j[k])];
        if (i >= 0 && j >= 0) {
            kept_contacts.push_back(std::int32_t(k));
            c.i[k] = i;
            c.j[k] = j;
        } else if (i >= 0 || j >= 0) {
            const std::size_t d = std::size_t(i >= 0 ? i : j);
            const double side = i >= 0 ? 1.0 : -1.0;
            support_fx[d] += side * c.fx[k];
            support_fy[d] += side * c.fy[k];
            support_moment[d] += i >= 0 ? c.moment_i[k] : c.moment_j[k];
        }
    }
    const std::size_t contacts = c.size();
    for (auto* v : {&c.i, &c.j}) keep_entries(*v, kept_contacts, contacts);
    for (auto* v : {&c.length, &c.rest_distance, &c.fx, &c.fy, &c.moment_i, &c.moment_j}) keep_entries(*v, kept_contacts, contacts);
    keep_entries(c.state, kept_contacts, contacts);
    keep_entries(c.bond_state, kept_contacts, contacts);
    WallContacts& w = a.state.wall_contacts;
    std::vector<std::int32_t> kept_walls;
    for (std::size_t k = 0; k < w.size(); ++k)
        if (const std::int32_t d = new_index[std::size_t(w.disk[k])]; d >= 0) {
            kept_walls.push_back(std::int32_t(k));
            w.disk[k] = d;
        }
    const std::size_t walls = w.size();
    for (auto* v : {&w.disk, &w.wall}) keep_entries(*v, kept_walls, walls);
    for (auto* v : {&w.length, &w.rest_gap, &w.fx, &w.fy, &w.moment}) keep_entries(*v, kept_walls, walls);
    keep_entries(w.state, kept_walls, walls);
    return kept;
}

namespace {

// The stages of one run, with the solver of its choice over the assembly as it now is (an
// excavation makes a new one: the disks and contacts are renumbered).
class Stepper {
public:
    Stepper(Assembly& a, const ContactChoice& law, const SolverChoice& solver, const ExcavationProtocol& p)
        : a_(a), law_(law), solver_(solver), p_(p) {
        for (std::vector<double>* v : {&loads_.fx, &loads_.fy, &loads_.moment}) v->assign(a.size(), 0.0);
        start();
    }

    // The loads move from where they are to `to_*` (per disk, N and N m), then the assembly is
    // brought to equilibrium under them.
    ExcavationStage stage(const DiskLoads& to, ExcavationResult& result) {
        const auto began = std::chrono::steady_clock::now();
        ExcavationStage s;
        const DiskLoads from = loads_;
        const auto blend = [&](double t) {
            for (std::size_t k = 0; k < loads_.fx.size(); ++k) {
                loads_.fx[k] = from.fx[k] + t * (to.fx[k] - from.fx[k]);
                loads_.fy[k] = from.fy[k] + t * (to.fy[k] - from.fy[k]);
                loads_.moment[k] = from.moment[k] + t * (to.moment[k] - from.moment[k]);
            }
        };
        if (solver_.implicit) {
            blend(1.0);
            const NewtonOutcome out = implicit_->solve_displacement(0.0);
            s.steps = out.iterations;
            count(out.events, result);
            s.settled = out.converged;
            s.unbalanced_ratio = unbalanced_force_ratio(a_.model, a_.state, &loads_.fx, &loads_.fy);
        } else {
            const std::int64_t ramp = std::max<std::int64_t>(p_.ramp_steps, 1);
            for (std::int64_t k = 1;; ++k) {
                if (k <= ramp) blend(double(k) / double(ramp));
                count(explicit_->step(0.0, 0.0), result);
                ++s.steps;
                if (k % 64 == 0 && first_non_finite_disk(a_.state.disks) >= 0) break;
                if (k < ramp || k % 16 != 0) continue;
                s.unbalanced_ratio = unbalanced_force_ratio(a_.model, a_.state, &loads_.fx, &loads_.fy);
                if (s.unbalanced_ratio < p_.tolerance) {
                    s.settled = true;
                    break;
                }
                if (s.steps >= p_.max_stage_steps) break;
            }
        }
        result.steps += s.steps;
        s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
        s.yielded = counts_.yielded;
        s.softened = counts_.softened;
        s.broken_tension = counts_.broken_tension;
        s.broken_shear = counts_.broken_shear;
        return s;
    }

    // After the assembly's disks were renumbered: the loads now are `loads` (of the disks left).
    void restart(DiskLoads loads) {
        loads_ = std::move(loads);
        start();
    }

    std::int32_t stage_number = 0;

private:
    void start() {
        explicit_.reset();
        implicit_.reset();
        explicit_state_ = {};
        implicit_state_ = {};
        cracked_.assign(a_.state.contacts.size(), 0);
        for (std::size_t k = 0; k < a_.state.contacts.size(); ++k) cracked_[k] = !is_bonded(a_.state.contacts.state[k].mode);
        if (solver_.implicit) {
            const Extent box = initial_extent(a_.model.disks);
            implicit_ = std::make_unique<ImplicitSolver>(a_.model, a_.state, implicit_state_, law_, solver_.implicit_settings,
                                                         box.top - box.bottom, 1.0);
            implicit_->set_external_forces(&loads_.fx, &loads_.fy, &loads_.moment);
        } else {
            explicit_ = std::make_unique<ExplicitSolver>(a_.model, a_.state, explicit_state_, law_, solver_.explicit_settings);
            explicit_->set_external_forces(&loads_.fx, &loads_.fy, &loads_.moment);
        }
    }

    void count(const StepReport& r, ExcavationResult& result) {
        counts_.yielded += r.yielded;
        counts_.softened += r.softened;
        counts_.broken_tension += r.broken_tension;
        counts_.broken_shear += r.broken_shear;
        if (!r.broke()) return;
        const Contacts& c = a_.state.contacts;
        cracked_.resize(c.size(), 0);
        for (std::size_t k = std::size_t(std::max(r.first_broken_contact, 0)); k < c.size(); ++k) {
            if (cracked_[k] || is_bonded(c.state[k].mode) || c.state[k].mode == ContactMode::frictional) continue;
            cracked_[k] = 1;
            Crack crack;
            crack.contact = std::int32_t(k);
            crack.step = stage_number;
            const std::size_t i = std::size_t(c.i[k]), j = std::size_t(c.j[k]);
            crack.x = 0.5 * (a_.model.disks.x0[i] + a_.model.disks.x0[j]);
            crack.y = 0.5 * (a_.model.disks.y0[i] + a_.model.disks.y0[j]);
            crack.tension = c.state[k].mode == ContactMode::broken_tension;
            result.cracks.push_back(crack);
        }
    }

    Assembly& a_;
    const ContactChoice& law_;
    const SolverChoice& solver_;
    const ExcavationProtocol& p_;
    ExplicitState explicit_state_;
    ImplicitState implicit_state_;
    std::unique_ptr<ExplicitSolver> explicit_;
    std::unique_ptr<ImplicitSolver> implicit_;
    DiskLoads loads_;  // what the solver reads
    std::vector<std::uint8_t> cracked_;     // per contact: broken before, or already in the cracks
    StepReport counts_;
};

}  // namespace

ExcavationResult run_excavation(Assembly& a, const ContactChoice& law, const SolverChoice& solver, const ExcavationProtocol& p,
                                const PerimeterShares& outline, const std::function<void(const Assembly&)>& on_installed) {
    ExcavationResult result;
    Stepper stepper(a, law, solver, p);
    const auto stop_if_broken = [&](const ExcavationStage& s) {
        result.stages.push_back(s);
        if ((result.non_finite_disk = first_non_finite_disk(a.state.disks)) >= 0) {
            result.stopped_because = "non-finite state";
            return true;
        }
        if (!s.settled) {
            result.stopped_because = std::string(s.excavation ? "excavation" : "installation") + " stage " + std::to_string(s.stage) +
                                     (solver.implicit ? " found no equilibrium (Newton did not converge)"
                                                      : " did not settle within " + std::to_string(p.max_stage_steps) + " steps");
            return true;
        }
        return false;
    };
    const DiskLoads full = traction_loads(outline, p.in_situ, a.model.disks, a.model.thickness);
    const int installation = std::max(p.installation_stages, 1);
    for (int k = 1; k <= installation; ++k) {
        const double load = double(k) / double(installation);
        DiskLoads part = full;
        for (std::vector<double>* v : {&part.fx, &part.fy, &part.moment})
            for (double& f : *v) f *= load;
        stepper.stage_number = k;
        ExcavationStage s = stepper.stage(part, result);
        s.stage = k;
        s.load = load;
        if (stop_if_broken(s)) return result;
    }
    if (on_installed) on_installed(a);
    if (p.excavation.empty()) {
        result.stopped_because = "done";
        return result;
    }
    std::vector<std::uint8_t> removed(a.size(), 0);
    for (std::int32_t d : disks_inside(a.model.disks, p.excavation)) removed[std::size_t(d)] = 1;
    result.removed = std::size_t(std::count(removed.begin(), removed.end(), std::uint8_t(1)));
    DiskLoads support;
    result.kept = remove_disks(a, removed, support.fx, support.fy, support.moment);
    // The outline's tractions stay on the disks left, the support with them at first.
    DiskLoads kept;
    for (std::int32_t d : result.kept) {
        kept.fx.push_back(full.fx[std::size_t(d)]);
        kept.fy.push_back(full.fy[std::size_t(d)]);
        kept.moment.push_back(full.moment[std::size_t(d)]);
    }
    const auto with_support = [&](double left) {
        DiskLoads loads = kept;
        for (std::size_t d = 0; d < kept.fx.size(); ++d) {
            loads.fx[d] += left * support.fx[d];
            loads.fy[d] += left * support.fy[d];
            loads.moment[d] += left * support.moment[d];
        }
        return loads;
    };
    for (std::size_t d = 0; d < kept.fx.size(); ++d)
        if (support.fx[d] != 0.0 || support.fy[d] != 0.0 || support.moment[d] != 0.0) result.wall.push_back(std::int32_t(d));
    stepper.restart(with_support(1.0));
    const int stages = std::max(p.stages, 1);
    for (int k = 1; k <= stages; ++k) {
        const double left = 1.0 - double(k) / double(stages);
        stepper.stage_number = installation + k;
        ExcavationStage s = stepper.stage(with_support(left), result);
        s.excavation = true;
        s.stage = k;
        s.load = left;
        if (stop_if_broken(s)) return result;
    }
    result.stopped_because = "done";
    return result;
}

}  // namespace rockdem::sim
