// The implicit solver's set-up and state: unknowns, the converged state and the iterate
// (implicit_solver.h; evaluation, Newton and the path controller have files of their own).
#include "sim/solvers/implicit/implicit_solver_linear.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace rockdem::sim {

const char* path_control_name(PathControl control) {
    switch (control) {
        case PathControl::dynamic: return "dynamic";
        case PathControl::displacement: return "displacement";
        case PathControl::opening: return "opening";
        case PathControl::relaxation: return "relaxation";
    }
    return "?";
}

ImplicitSolver::ImplicitSolver(const Model& model, AssemblyState& state, ImplicitState& run, const ContactChoice& law,
                               const ImplicitSettings& settings, double height, double loading_sign)
    : SolverLaw(law, settings.wall_friction, model.thickness), model_(model), state_(state), run_(run), modulus_(stiffness_modulus(law)),
      settings_(settings), height_(height), sign_(loading_sign), linear_(std::make_unique<Linear>()) {
    const bool starting = !run_.started();
    if (law_.kind == LawKind::parallel_bond && !starting && run_.converged.bonds.size() != run_.converged.contacts.size())
        throw std::invalid_argument("a parallel-bond run goes on only from its own bond states: this state holds none");
    if (starting) run_.search = start_search(model_, state_);
    make_sections();
    number_unknowns();
    // Each disk's share of the grip's motion in the affine field: its initial height over H.
    double bottom = model_.walls.size() == 2 ? model_.walls[0].y0 : 0.0;
    if (model_.walls.size() != 2) {
        double sum = 0.0;
        std::size_t count = 0;
        for (std::size_t k = 0; k < model_.disks.size(); ++k)
            if (model_.disks.role[k] == DiskRole::bottom_grip) { sum += model_.disks.y0[k]; ++count; }
        bottom = count > 0 ? sum / double(count) : 0.0;
    }
    affine_.resize(model_.disks.size());
    for (std::size_t k = 0; k < model_.disks.size(); ++k) affine_[k] = (model_.disks.y0[k] - bottom) / height_;
    adjacency_.build(model_.disks.size(), state_.contacts);
    double squares = 0.0;  // of the reference coordinates of each contact's two disks
    for (std::size_t k = 0; k < state_.contacts.size(); ++k)
        for (const std::int32_t disk : {state_.contacts.i[k], state_.contacts.j[k]})
            squares += model_.disks.x0[disk] * model_.disks.x0[disk] + model_.disks.y0[disk] * model_.disks.y0[disk];
    roundoff_force_ = 0.5 * std::numeric_limits<double>::epsilon() * modulus_ * model_.thickness * std::sqrt(squares);
    double mean_radius = 0.0;
    for (double r : model_.disks.radius) mean_radius += r;
    mean_radius /= double(std::max<std::size_t>(model_.disks.size(), 1));
    // A spring of 1e-9 contact stiffness on every unknown, in the Jacobian only: it makes the
    // free rigid motions of loose fragments solvable (their residual is zero) and leaves the
    // equilibrium itself unchanged.
    regularization_ = 1e-9 * modulus_ * model_.thickness;
    rotational_regularization_ = regularization_ * mean_radius * mean_radius;
    if (!starting) {  // the assembly's state holds the forces of the converged state
        restore_factorization();
        return;
    }
    run_.path.step = settings_.initial_step;
    save_converged();
    Control none;
    evaluate(false, none, nullptr);
}

ImplicitSolver::~ImplicitSolver() = default;

FactoredJacobian ImplicitSolver::factored_jacobian() const {
    FactoredJacobian f;
    const Linear& linear = *linear_;
    if (linear.factored_unknowns < 0) return f;
    const Eigen::SparseMatrix<double>& m = linear.factored;
    f.rows = m.rows();
    f.outer.assign(m.outerIndexPtr(), m.outerIndexPtr() + m.outerSize() + 1);
    f.inner.assign(m.innerIndexPtr(), m.innerIndexPtr() + m.nonZeros());
    f.values.assign(m.valuePtr(), m.valuePtr() + m.nonZeros());
    f.unknowns = linear.factored_unknowns;
    f.contact = linear.factored_contact;
    f.opening = linear.factored_opening;
    f.multigrid = linear.multigrid;
    f.krylov_spent = linear.krylov_spent;
    for (const ContactTangent& t : factored_tangents_) f.tangents.insert(f.tangents.end(), {t.nn, t.nt, t.tn, t.tt});
    return f;
}

void ImplicitSolver::restore_factorization() {
    const FactoredJacobian& f = run_.factored;
    if (f.unknowns < 0) return;
    Linear& linear = *linear_;
    linear.current = Eigen::Map<const Eigen::SparseMatrix<double>>(f.rows, f.rows, std::int64_t(f.values.size()), f.outer.data(), f.inner.data(),
                                                                 f.values.data());
    if (f.multigrid && !linear.layout) linear.layout = multigrid_layout();
    if (!linear.factorize(f.unknowns, f.opening, f.contact, f.multigrid))
        throw std::invalid_argument("the saved run state's Jacobian does not factor again");
    linear.krylov_spent = f.krylov_spent;
    factored_tangents_.clear();
    for (std::size_t k = 0; k + 3 < f.tangents.size(); k += 4) factored_tangents_.push_back({f.tangents[k], f.tangents[k + 1], f.tangents[k + 2], f.tangents[k + 3]});
    run_.factored = {};
}

void ImplicitSolver::make_sections() {
    if (law_.kind == LawKind::parallel_bond) make_bond_sections(law_, model_, state_.contacts, sections_, 0);
}

void ImplicitSolver::number_unknowns() {
    const DiskModel& md = model_.disks;
    const DiskMotion& d = state_.disks;
    const std::size_t n = d.size();
    unknown_.assign(disk_dofs * n, -1);
    // With free lateral grips nothing holds the specimen's sideways rigid motion: the x of
    // the bottom grip disk nearest its middle is fixed (no lateral load, so no reaction).
    std::int32_t pinned = -1;
    if (!settings_.lateral_grips_fixed) {
        double middle = 0.0;
        std::size_t count = 0;
        for (std::size_t k = 0; k < n; ++k)
            if (md.role[k] == DiskRole::bottom_grip) { middle += md.x0[k]; ++count; }
        middle /= double(std::max<std::size_t>(count, 1));
        for (std::size_t k = 0; k < n; ++k)
            if (md.role[k] == DiskRole::bottom_grip && (pinned < 0 || std::abs(md.x0[k] - middle) < std::abs(md.x0[pinned] - middle)))
                pinned = std::int32_t(k);
    }
    std::int32_t next = 0;
    std::vector<std::size_t> top;
    for (std::size_t k = 0; k < n; ++k) {
        const DiskRole role = md.role[k];
        const bool x_free = role == DiskRole::free || (!settings_.lateral_grips_fixed && std::int32_t(k) != pinned);
        if (x_free) unknown_[disk_dofs * k] = next++;
        if (role == DiskRole::free) unknown_[disk_dofs * k + 1] = next++;
        if (role == DiskRole::top_grip) top.push_back(k);
        unknown_[disk_dofs * k + 2] = next++;
    }
    for (std::size_t k : top) unknown_[disk_dofs * k + 1] = next;  // every top grip disk moves with λ
    unknowns_ = next + 1;
    translation_.assign(unknowns_, 1);
    double smallest_radius = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < n; ++k) {
        translation_[unknown_[disk_dofs * k + 2]] = 0;
        smallest_radius = std::min(smallest_radius, md.radius[k]);
    }
    largest_move_ = 0.1 * smallest_radius;
}

void ImplicitSolver::save_converged() {
    run_.converged.disks.x = state_.disks.x;
    run_.converged.disks.y = state_.disks.y;
    run_.converged.disks.theta = state_.disks.theta;
    run_.converged.wall_y = state_.wall_y;
    run_.converged.contacts = state_.contacts.state;
    run_.converged.bonds = state_.contacts.bond_state;
    run_.converged.walls = state_.wall_contacts.state;
    run_.converged.lambda = run_.lambda;
}

void ImplicitSolver::restore_converged() {
    state_.disks.x = run_.converged.disks.x;
    state_.disks.y = run_.converged.disks.y;
    state_.disks.theta = run_.converged.disks.theta;
    state_.wall_y = run_.converged.wall_y;
    state_.contacts.state = run_.converged.contacts;
    state_.contacts.bond_state = run_.converged.bonds;
    state_.wall_contacts.state = run_.converged.walls;
    run_.lambda = run_.converged.lambda;
    evaluate(false, Control{}, nullptr);
}

std::vector<double> ImplicitSolver::iterate() const {
    const DiskMotion& d = state_.disks;
    std::vector<double> z;
    z.reserve(disk_dofs * d.size() + 2);
    z.insert(z.end(), d.x.begin(), d.x.end());
    z.insert(z.end(), d.y.begin(), d.y.end());
    z.insert(z.end(), d.theta.begin(), d.theta.end());
    z.push_back(run_.lambda);
    z.push_back(model_.walls.size() == 2 ? state_.wall_y[1] : 0.0);
    return z;
}

void ImplicitSolver::set_iterate(const std::vector<double>& base, const std::vector<double>& correction, double scale) {
    DiskMotion& d = state_.disks;
    const std::size_t n = d.size();
    std::vector<double>* coordinate[disk_dofs] = {&d.x, &d.y, &d.theta};
    for (int c = 0; c < disk_dofs; ++c)
        for (std::size_t k = 0; k < n; ++k) {
            const std::int32_t u = unknown_[disk_dofs * k + c];
            (*coordinate[c])[k] = base[c * n + k] + (u >= 0 ? scale * correction[u] : 0.0);
        }
    const double step = scale * correction[unknowns_ - 1];
    run_.lambda = base[disk_dofs * n] + step;
    if (model_.walls.size() == 2) state_.wall_y[1] = base[disk_dofs * n + 1] + step;
}

double ImplicitSolver::grip_force() const {
    if (model_.walls.size() == 2) return platen_force(state_, 1);
    double f = 0.0;
    for (std::size_t k = 0; k < model_.disks.size(); ++k)
        if (model_.disks.role[k] == DiskRole::top_grip) f -= state_.disks.fy[k];
    return f;
}

double ImplicitSolver::opening_of(std::int32_t c) const {
    const DiskMotion& d = state_.disks;
    const std::int32_t i = state_.contacts.i[c], j = state_.contacts.j[c];
    return std::hypot(d.x[j] - d.x[i], d.y[j] - d.y[i]) - state_.contacts.rest_distance[c];
}

bool ImplicitSolver::multigrid_applies(const Control& control) {
    if (control.opening || unknowns_ < settings_.multigrid_unknowns || run_.softening_contacts > 0) return false;
    // Once a bond has broken the Jacobians turn indefinite and near-singular (loose fragments)
    // and are factored often: on the Tako lattice of 20,000 disks through its post-peak,
    // hierarchies there (437, GMRES failing on many) made it take 522 s, 376 s without them.
    const auto& states = state_.contacts.state;
    if (std::any_of(states.begin(), states.end(), [](const ContactState& s) { return s.mode == ContactMode::broken_tension || s.mode == ContactMode::broken_shear; }))
        return false;
    if (!linear_->layout) linear_->layout = multigrid_layout();
    return true;
}

// The rigid rotation is about the reference positions' centre: at these strains the modes need
// not follow the motion, and a run resumed from a checkpoint makes the same modes.
std::unique_ptr<MultigridLayout> ImplicitSolver::multigrid_layout() const {
    const DiskModel& md = model_.disks;
    const DiskMotion& d = state_.disks;
    const std::size_t n = d.size();
    const std::int32_t lambda = unknowns_ - 1;
    // The gear mode's sign: a breadth-first 2-colouring of the disks by their contacts.
    std::vector<std::int8_t> colour(n, 0);
    std::vector<std::int32_t> queue;
    queue.reserve(n);
    for (std::size_t start = 0; start < n; ++start) {
        if (colour[start] != 0) continue;
        colour[start] = 1;
        queue.assign(1, std::int32_t(start));
        for (std::size_t head = 0; head < queue.size(); ++head) {
            const std::int32_t i = queue[head];
            for (std::int32_t e = adjacency_.offset[i]; e < adjacency_.offset[i + 1]; ++e) {
                const std::int32_t k = adjacency_.contact[e];
                const std::int32_t j = state_.contacts.i[k] == i ? state_.contacts.j[k] : state_.contacts.i[k];
                if (colour[j] != 0) continue;
                colour[j] = std::int8_t(-colour[i]);
                queue.push_back(j);
            }
        }
    }
    double centre_x = 0.0, centre_y = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
        centre_x += md.x0[k];
        centre_y += md.y0[k];
    }
    centre_x /= double(std::max<std::size_t>(n, 1));
    centre_y /= double(std::max<std::size_t>(n, 1));
    auto layout = std::make_unique<MultigridLayout>();
    layout->node.assign(std::size_t(lambda), -1);
    layout->modes = Eigen::MatrixXd::Zero(lambda, 4);
    std::int32_t nodes = 0;
    for (std::size_t k = 0; k < n; ++k) {
        bool counted = false;
        for (int q = 0; q < disk_dofs; ++q) {
            const std::int32_t u = unknown_[disk_dofs * k + q];
            if (u < 0 || u == lambda) continue;
            if (!counted) ++nodes;
            counted = true;
            layout->node[std::size_t(u)] = nodes - 1;
            if (q == 0) layout->modes.row(u) << 1.0, 0.0, -(md.y0[k] - centre_y), 0.0;
            if (q == 1) layout->modes.row(u) << 0.0, 1.0, md.x0[k] - centre_x, 0.0;
            if (q == 2) layout->modes.row(u) << 0.0, 0.0, 1.0, double(colour[k]) / md.radius[k];
        }
    }
    return layout;
}

double ImplicitSolver::constraint(const Control& control) const {
    return control.opening ? opening_of(control.contact) - control.target : run_.lambda - control.target;
}

}  // namespace rockdem::sim
