// Disks and contact elements as flat arrays (architecture.md, "Performance design").
#pragma once

#include "sim/law/contact_choice.h"
#include "sim/law/contact_law.h"
#include "sim/law/parallel_bond.h"

#include <cstdint>
#include <vector>

namespace rockdem::sim {

enum class DiskRole : std::uint8_t { free, bottom_grip, top_grip };

// What a run changes of the disks, per disk (index i): positions m, angles rad, velocities m/s
// and rad/s, forces N, moments N m. Declared once: a running state (AssemblyState), a past state
// kept for its picture (ViewState) and a packing's disks hold these fields.
struct DiskMotion {
    std::vector<double> x, y, theta;
    std::vector<double> vx, vy, omega;
    std::vector<double> fx, fy, moment;  // resultant of this step's contact forces

    std::size_t size() const { return x.size(); }
    void stop();  // every velocity to zero
};

// f(m.field, …) on each field of DiskMotion in the order above, of every argument alike.
template <class F, class... M>
void for_each_motion_field(F f, M&... m) {
    f(m.x...);
    f(m.y...);
    f(m.theta...);
    f(m.vx...);
    f(m.vy...);
    f(m.omega...);
    f(m.fx...);
    f(m.fy...);
    f(m.moment...);
}

// The disks' model, per disk: fixed once the specimen is built.
struct DiskModel {
    std::vector<double> radius, mass, inertia;  // m, kg, kg m²
    std::vector<double> x0, y0;                 // initial positions, for displacement fields
    std::vector<DiskRole> role;

    std::size_t size() const { return radius.size(); }
    void set_mass(double density, double thickness);  // plane strain: m = ρ π R² t, I = ½ m R²
};

// A packing's disks, model and motion side by side, before they become a specimen (Assembly).
struct Disks : DiskMotion, DiskModel {
    std::size_t size() const { return x.size(); }
    void add(double px, double py, double r, DiskRole disk_role = DiskRole::free);
};

// Per contact element, index c, between disks i < j.
struct Contacts {
    std::vector<std::int32_t> i, j;
    std::vector<double> length;         // ℓ = w = R̄ = 2 R_i R_j/(R_i + R_j), m
    std::vector<double> rest_distance;  // d0, centre distance at creation, m
    std::vector<ContactState> state;    // under the parallel bond: what pictures read of it (mode, stresses)
    std::vector<double> fx, fy;         // force on disk i this step (disk j gets the opposite), N
    std::vector<double> moment_i, moment_j;  // N m
    std::vector<ParallelBondState> bond_state;  // the parallel bond's, per contact (empty under the paper's law)

    std::size_t size() const { return i.size(); }
    // A contact between i and j at their current positions; bonded or (touching) frictional.
    void add(const DiskModel& model, const DiskMotion& motion, std::int32_t a, std::int32_t b, ContactMode mode);
    // Contact k's rest geometry and creation state as if made with the disks at (x, y): the
    // implicit solver dates a contact found mid-step back to the step's start.
    void set_rest(std::size_t k, const DiskModel& model, const std::vector<double>& x, const std::vector<double>& y);
};

// Where each law's per-contact states live (law_step.h's policies).
inline std::vector<ContactState>& states_of(Contacts& c, const NardinLaw&) { return c.state; }
inline std::vector<ParallelBondState>& states_of(Contacts& c, const ParallelBondLaw&) { return c.bond_state; }

// Each disk's contacts in ascending contact order (CSR): the fixed gather order that makes
// sums identical on any number of threads.
struct Adjacency {
    std::vector<std::int32_t> offset;   // size disks + 1
    std::vector<std::int32_t> contact;  // contact index
    std::vector<std::int8_t> side;      // +1: the disk is the contact's i, −1: its j

    void build(std::size_t disk_count, const Contacts& contacts);
};

// A rigid platen's model: the horizontal line at y0 where it starts (the running state holds
// where it is, AssemblyState::wall_y); `facing` is +1 for the bottom platen (its contacts push
// disks up) and −1 for the top one.
struct Wall {
    double y0 = 0.0;  // m
    double facing = 1.0;
};

// Frictional disk–wall contacts (unilateral, Coulomb; model.md §2 with R̄ = R_i).
struct WallContacts {
    std::vector<std::int32_t> disk, wall;
    std::vector<double> length;     // ℓ = w = R_i, m
    std::vector<double> rest_gap;   // gap at creation (y − y_wall) facing − R_i, m
    std::vector<ContactState> state;
    std::vector<double> fx, fy, moment;  // on the disk, N and N m

    std::size_t size() const { return disk.size(); }
    // A contact between disk d and wall w where both are now.
    void add(const DiskModel& model, const DiskMotion& motion, const std::vector<Wall>& walls,
             const std::vector<double>& wall_y, std::int32_t d, std::int32_t w);
    // Contact k's rest gap and creation state with its disk at height y[disk] and the wall at wall_y.
    void set_rest(std::size_t k, const DiskModel& model, const std::vector<double>& y, double wall_y, double facing);
};

// m, negative when overlapping: disk d (its radius, its height y) and a wall at wall_y.
double wall_gap(const DiskModel& model, const DiskMotion& motion, const Wall& wall, double wall_y, std::int32_t d);

// A specimen's model: each disk's radius, mass, inertia, role and initial position, the
// platens' initial positions and facing, the thickness. Fixed once the specimen is built; the
// solvers and the tests read it (const) and step an AssemblyState.
struct Model {
    DiskModel disks;
    std::vector<Wall> walls;  // platens: [0] bottom, [1] top (none for grip tests)
    double thickness = 1.0;   // t, m
};

// What a run changes in an assembly: the disks' motion and resultants, the contact elements
// with their states and forces, the platens' positions. The bonds made with the specimen are
// the first contacts; frictional ones follow as disks touch (one list: its order is the order
// of every sum over contacts).
struct AssemblyState {
    DiskMotion disks;
    Contacts contacts;
    std::vector<double> wall_y;  // m, per platen
    WallContacts wall_contacts;
};

// A built specimen: its model and the state a run steps.
struct Assembly {
    Model model;
    AssemblyState state;

    std::size_t size() const { return model.disks.size(); }
    // The model and the state of `disks` (moved in), their masses from ρ and t.
    void set_disks(Disks disks, double density, double thickness);
    void add_wall(double y, double facing);  // a platen at y, at rest
    void add_bond(std::int32_t i, std::int32_t j) { state.contacts.add(model.disks, state.disks, i, j, ContactMode::bonded); }
};

// Under the parallel bond, each contact's section from contact `from` on (`sections` sized to
// the contacts), its strengths drawn from the law's seed; contacts from there without a bond
// state (a run starting, or contacts just made) get one, bonded where the specimen bonded them,
// else frictional. Both solvers make theirs so.
void make_bond_sections(const ContactChoice& law, const Model& model, Contacts& contacts, std::vector<BondSection>& sections,
                        std::size_t from);

// What pictures and VTK files read of a contact's law state (its ContactView, the stresses,
// the plastic strains, the damage α): 64 bytes of the state's 120.
struct ShownContactState {
    double normal_stress = 0.0, tangential_stress = 0.0;
    double normal_plastic_strain = 0.0, tangential_plastic_strain = 0.0;
    double alpha_tension = 0.0, alpha_compression = 0.0, alpha_shear = 0.0;
    std::uint32_t history = event_none;
    ContactMode mode = ContactMode::bonded;
    bool in_touch = true;
};

// f(x.field, …) on each field of ShownContactState, of every argument alike (a ContactState
// or a ShownContactState).
template <class F, class... S>
void for_each_shown_field(F f, S&... s) {
    f(s.normal_stress...);
    f(s.tangential_stress...);
    f(s.normal_plastic_strain...);
    f(s.tangential_plastic_strain...);
    f(s.alpha_tension...);
    f(s.alpha_compression...);
    f(s.alpha_shear...);
    f(s.history...);
    f(s.mode...);
    f(s.in_touch...);
}

// What is shown of a running contact's state.
inline ShownContactState shown_of(const ContactState& s) {
    ShownContactState shown;
    for_each_shown_field([](auto& to, const auto& from) { to = from; }, shown, s);
    return shown;
}

// A past state as pictures and VTK files show it, kept beside a running assembly: the disks'
// motion, what is shown of each contact's law state, and its force. The model and the
// contacts' topology are the running assembly's (contacts are only ever added, so a past
// state's are a prefix of the list); ShownPacking (assembly_fields.h) puts the two together. At the million-disk lattice's peak the full law states
// were 240 of the view's 250 MB, and the run's peak 998 bytes per disk.
struct ViewState {
    DiskMotion disks;  // positions; velocities only where they are wanted; no resultants
    std::vector<ShownContactState> contacts;
    std::vector<double> contact_fx, contact_fy;
    std::vector<double> wall_y;
    WallContacts wall_contacts;

    // Into the vectors already there (no fresh pages). Without `velocities` (no VTK file
    // shows them), vx, vy and ω stay empty, and the running assembly's show in their place.
    void capture(const AssemblyState& a, bool velocities);
};
// Refuses (std::invalid_argument) a state that is not of `model`'s number of disks or platens.
void check_state_fits(const Model& model, const AssemblyState& state);
// FNV-1a of the model's fields: equal for the specimen a state was taken from and the same
// specimen built again from its preset.
std::uint64_t model_fingerprint(const Model& model);

// The box the disks' surfaces fill at their initial positions (x0, y0), m.
struct Extent {
    double left = 0.0, right = 0.0, bottom = 0.0, top = 0.0;
};
Extent initial_extent(const DiskModel& d);

// Coordination number: 2 × bonded-or-touching contacts / disks.
double coordination_number(const AssemblyState& s);

// Each disk's resultant of its contacts' forces and moments (fx, fy, moment), summed in the
// fixed CSR order of `adjacency` and then the disk–wall contacts in contact order: the same
// bits on any number of threads.
void gather_contact_forces(AssemblyState& s, const Adjacency& adjacency, int threads);

// The y force the specimen exerts on platen `wall` (N): compression pushes the top one up.
double platen_force(const AssemblyState& s, std::size_t wall);

// The Love–Weber average stress σ = (1/(A t)) Σ f ⊗ l over the disk–disk contacts whose midpoint
// lies within `radius` of (cx, cy): f the contact's force on disk i, l the branch vector from i
// to j, A the circle's area (Pa, tension positive).
struct AverageStress {
    double xx = 0.0, yy = 0.0, xy = 0.0;
    std::size_t contacts = 0;  // averaged over
};
AverageStress average_stress(const Model& m, const AssemblyState& s, double cx, double cy, double radius);

// Elastic energy stored in the disk–disk contacts (J).
double strain_energy(const Model& m, const AssemblyState& s, const ContactParams& params);

// The first disk with a non-finite state, or −1 (a run stops with this as its diagnosis).
std::int32_t first_non_finite_disk(const DiskMotion& d);

// Mean |unbalanced force| over free disks / mean |contact force| over loaded contacts; with
// `external_fx` and `external_fy`, per disk, the forces applied besides the contacts' count as unbalanced too.
double unbalanced_force_ratio(const Model& m, const AssemblyState& s, const std::vector<double>* external_fx = nullptr,
                              const std::vector<double>* external_fy = nullptr);

}  // namespace rockdem::sim
