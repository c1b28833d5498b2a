// The explicit DEM solver: central differences (leapfrog) on translations and rotations,
// Cundall's local non-viscous damping, optional viscous contact damping, the critical time
// step from the stiffest contact and lightest disk (architecture.md, "Performance design").
//
// A step is four stages:
//   contact_forces  reads positions and half-step velocities, updates each contact's law
//                   state and writes its force and moments (parallel over contacts);
//   gather          sums each disk's contact forces in its fixed CSR order (parallel over disks);
//   integrate       damped leapfrog update of velocities and positions; grips prescribed;
//   detect          every so often, new touching pairs become frictional contacts.
// Every sum has a fixed order, so results are bitwise identical on any number of threads.
#pragma once

#include "sim/model/assembly.h"
#include "sim/law/contact_events.h"
#include "sim/law/contact_choice.h"
#include "sim/law/contact_law.h"
#include "sim/law/nardin_law.h"
#include "sim/law/parallel_bond.h"
#include "sim/packing/contact_search.h"
#include "sim/support/thread_choice.h"

#include <cstdint>
#include <vector>

namespace rockdem::sim {

struct ExplicitSettings {
    // Cundall's coefficient a in F − a |F| sign(v − v_ref), [0, 1). v_ref is the grips' affine
    // velocity field (v_bottom at the bottom grip, v_top at the top one, linear in the initial
    // height): damping acts on departures from the imposed homogeneous motion, so it neither
    // drags the imposed motion nor the fragments' rigid motion with it (plain sign(v) would put
    // a steady force on a fragment that moves with a grip).
    double local_damping = 0.7;
    double viscous_damping = 0.0;   // contact dashpots, fraction of critical damping
    double safety = 0.8;            // Δt = safety × Δt_crit
    double density_scaling = 1.0;   // mass and inertia multiplied by this (Δt grows with its root)
    int threads = 1;                // at most: fewer where the machine is busy (thread_choice.h)
    bool lateral_grips_fixed = false;  // grips free to move sideways (lubricated ends) by default
    double wall_friction = 0.5;        // Coulomb coefficient of disk–platen contacts
};

// What an explicit run carries from step to step besides the assembly's state: the solver
// steps it in place, and with it (and the assembly's state) a run continues bit for bit (a
// checkpoint holds both).
struct ExplicitState {
    double time_step = 0.0;  // s, fixed at the start from the stiffness and masses then; 0: not started
    double top_velocity = 0.0, bottom_velocity = 0.0;  // the grips' velocities of the last step
    double moved_since_search = 0.0;  // m, the largest displacement since the last search
    SearchState search;

    bool started() const { return time_step > 0.0; }
};

class ExplicitSolver : SolverLaw {
public:
    // Steps `state` of a specimen of `model`, carrying `run` (both outlive the solver). A run
    // not started (ExplicitState{}) gets the critical time step and the contact search from
    // the state as it is; a started one (a checkpoint's) goes on from where it was.
    // `law`: the paper's (a ContactParams) or the parallel bond (its disk–platen contacts are
    // PFC's linear ones, with the platens' friction).
    ExplicitSolver(const Model& model, AssemblyState& state, ExplicitState& run, const ContactChoice& law,
                   const ExplicitSettings& settings);

    double time_step() const { return run_.time_step; }
    // The step anew from the contacts there are now: contacts made since the solver was built
    // stiffen the packing beyond what the step's margin covers where many are made at once.
    void update_time_step();

    // One step with the grips' prescribed vertical velocities (m/s).
    StepReport step(double top_velocity, double bottom_velocity);

    // Loads applied to the disks besides their contacts' (N and N m, per disk: a biaxial test's
    // confinement in x, a boundary-value problem's tractions and excavation support), read at
    // every step from the vectors, which outlive the solver; null: none.
    void set_external_forces(const std::vector<double>* fx, const std::vector<double>* fy = nullptr,
                             const std::vector<double>* moment = nullptr) {
        external_fx_ = fx;
        external_fy_ = fy;
        external_moment_ = moment;
    }

    // Σ ½ m |v − v_ref|² + ½ I ω² (J): the kinetic energy of the departure from the grips'
    // affine velocity field (the imposed quasi-static motion), and the elastic energy stored
    // in the contacts (J). Their ratio shows whether a run is quasi-static.
    double kinetic_energy() const;
    // Under the parallel bond, the elastic energy its bonds and linear contacts hold (J):
    // ½ (F̄_n²/(k̄_n Ā) + F̄_s²/(k̄_s Ā) + M̄²/(k̄_n Ī)) per bond, ½ (F_n²/k_n + F_s²/k_s) per contact.
    double stored_energy() const;

    // The bytes a step reads and writes if each array it touches streams through memory once
    // (the working set of a large lattice is many times the cache): the contact loop, the
    // gather and the integration, walls and searches left out. Against the machine's measured
    // bandwidth it says how far a step's rate is from the memory limit.
    double streamed_bytes_per_step() const;

private:
    template <class Law>
    void law_forces(const Law& law, std::vector<typename Law::State>& states, StepReport& report);
    void integrate(double top_velocity, double bottom_velocity);
    void detect_new_contacts(StepReport& report);
    void set_dashpots(std::size_t from_contact);
    void wall_forces();
    template <class Law>
    double critical_time_step(const Law& law) const;
    void platen_stiffness(const std::vector<double>& v, std::vector<double>& w) const;

    const Model& model_;
    AssemblyState& state_;
    ExplicitState& run_;
    const ExplicitSettings settings_;
    ThreadChoice thread_choice_{settings_.threads};
    int threads_ = 1;  // of this step's parallel loops
    Adjacency adjacency_;
    std::vector<double> inverse_mass_, inverse_inertia_;   // with density scaling
    // (y0 − y0 of the bottom grip)/H, or 0 without grips: computed where it is used, not
    // stored (8 MB at a million disks).
    double reference_height(std::size_t k) const {
        return reference_span_ > 0.0 ? (model_.disks.y0[k] - reference_bottom_) / reference_span_ : 0.0;
    }
    double reference_bottom_ = 0.0, reference_span_ = 0.0;  // m
    std::vector<double> normal_dashpot_, tangential_dashpot_;  // per contact, N s/m (none without viscous damping)
    double platen_normal_stiffness_ = 0.0;  // under the parallel bond, N/m
    const std::vector<double>* external_fx_ = nullptr;
    const std::vector<double>* external_fy_ = nullptr;
    const std::vector<double>* external_moment_ = nullptr;
};

}  // namespace rockdem::sim
