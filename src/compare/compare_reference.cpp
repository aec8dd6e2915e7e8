// The reference of a comparison: its integrator options, the key of its inputs, and the
// cache file (a one-frame checkpoint) that saves recomputing it.

#include <chrono>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "compare/compare_reference.hpp"
#include "mesotherm/error.hpp"
#include "mesotherm/io/checkpoint.hpp"
#include "mesotherm/simulation.hpp"

namespace mesotherm {
namespace {

/// FNV-1a over a stream of typed values; every value is fed bit-exactly.
class KeyHash {
public:
    void bytes(const void* data, std::size_t n) {
        const auto* p = static_cast<const unsigned char*>(data);
        for (std::size_t k = 0; k < n; ++k) {
            hash_ ^= p[k];
            hash_ *= 1099511628211ull;
        }
    }
    void real(double value) { bytes(&value, sizeof value); }
    void integer(std::int64_t value) { bytes(&value, sizeof value); }
    void text(const std::string& value) {
        integer(static_cast<std::int64_t>(value.size()));  // length first: "ab","c" != "a","bc"
        bytes(value.data(), value.size());
    }
    void reals(const double* values, std::int64_t n) {
        integer(n);
        bytes(values, static_cast<std::size_t>(n) * sizeof(double));
    }
    void vec3(const Vec3& v) { reals(v.data(), 3); }
    std::uint64_t value() const { return hash_; }

private:
    std::uint64_t hash_ = 14695981039346656037ull;
};

void hash_system(KeyHash& h, const System& s) {
    const Box& box = s.box();
    h.integer(box.dim);
    h.vec3(box.lo);
    h.vec3(box.hi);
    for (Boundary b : box.boundary) h.integer(static_cast<std::int64_t>(b));
    h.integer(s.size());
    h.reals(s.masses().data(), s.masses().size());
    h.reals(s.positions().data(), s.positions().size());
    h.reals(s.velocities().data(), s.velocities().size());
    h.reals(s.temperatures().data(), s.temperatures().size());
    h.integer(static_cast<std::int64_t>(s.groups().size()));
    for (const Group& g : s.groups()) {
        h.text(g.name);
        h.integer(static_cast<std::int64_t>(g.members.size()));
        for (int m : g.members) h.integer(m);
    }
}

// A vector schedule's knots.
void hash_schedule(KeyHash& h, const VectorTimeFunction& schedule) {
    h.integer(static_cast<std::int64_t>(schedule.times.size()));
    for (std::size_t k = 0; k < schedule.times.size(); ++k) {
        h.real(schedule.times[k]);
        h.vec3(schedule.values[k]);
    }
}

// Every field of ModelOptions: a field added there must be added here (docs/comparing.md).
// Every parameter of a shape, its parts' recursively.
void hash_shape(KeyHash& h, const Shape& s) {
    h.integer(static_cast<std::int64_t>(s.kind));
    h.integer(s.dim);
    for (const Vec3& v : {s.lo, s.hi, s.center, s.axis, s.point, s.normal}) h.vec3(v);
    h.real(s.radius);
    h.real(s.length);
    h.integer(static_cast<std::int64_t>(s.vertices.size()));
    for (const Vec3& v : s.vertices) h.vec3(v);
    h.integer(static_cast<std::int64_t>(s.parts.size()));
    for (const Shape& part : s.parts) hash_shape(h, part);
}

void hash_model(KeyHash& h, const ModelOptions& m) {
    const PotentialParams& p = m.potential;
    for (double x : {p.V0, p.r0, p.pair_cutoff, p.kernel_radius, p.alpha, p.Tc, p.Tm, p.width}) h.real(x);
    h.integer(static_cast<std::int64_t>(p.pair));
    h.integer(static_cast<std::int64_t>(p.exponents));
    h.integer(static_cast<std::int64_t>(p.mixing));
    h.integer(m.dissipation_enabled);
    const DissipationParams& d = m.dissipation;
    for (double x : {d.eta, d.zeta, d.radius, d.isotropy_floor, d.isotropy_full}) h.real(x);
    h.integer(static_cast<std::int64_t>(d.weight));
    const HeatParams& q = m.heat;
    for (double x : {q.capacity, q.conductivity, q.radius}) h.real(x);
    h.integer(static_cast<std::int64_t>(q.heating));
    h.integer(static_cast<std::int64_t>(q.closure));
    h.integer(static_cast<std::int64_t>(m.conditions.size()));
    for (const GroupCondition& c : m.conditions) {
        h.text(c.group);
        h.integer(c.hold_velocity);
        h.vec3(c.velocity);
        h.integer(c.hold_temperature);
        h.real(c.temperature);
        h.vec3(c.force);
        for (bool held : c.hold_axes) h.integer(held);
        h.integer(c.rigid);
        for (bool rigid : c.rigid_axes) h.integer(rigid);
        hash_schedule(h, c.velocity_schedule);
        hash_schedule(h, c.force_schedule);
        h.integer(static_cast<std::int64_t>(c.temperature_schedule.times.size()));
        for (std::size_t k = 0; k < c.temperature_schedule.times.size(); ++k) {
            h.real(c.temperature_schedule.times[k]);
            h.real(c.temperature_schedule.values[k]);
        }
    }
    h.vec3(m.gravity);
    h.integer(static_cast<std::int64_t>(m.walls.size()));
    for (const WallParams& w : m.walls) {
        h.vec3(w.point);
        h.vec3(w.normal);
        h.vec3(w.velocity);
        h.integer(static_cast<std::int64_t>(w.potential));
        for (double x : {w.strength, w.sigma, w.cutoff}) h.real(x);
        h.integer(w.shape.has_value());
        if (w.shape) hash_shape(h, *w.shape);
        h.integer(static_cast<std::int64_t>(w.side));
    }
    h.real(m.skin);
    h.integer(m.implicit_kinematics);
    h.integer(m.amg_cycles);
    h.integer(static_cast<std::int64_t>(m.velocity_block));
    h.real(m.compact_block_radius);
    h.real(m.rebalance_ghost_growth);
    h.integer(static_cast<std::int64_t>(m.materials.size()));
    for (const MaterialAssignment& a : m.materials) {
        h.text(a.group);
        const Material& x = a.material;
        for (double value : {x.Tm, x.width, x.eta, x.zeta, x.capacity, x.conductivity}) h.real(value);
    }
}

void hash_integrator(KeyHash& h, const IntegratorOptions& o) {
    h.integer(static_cast<std::int64_t>(o.method));
    h.integer(static_cast<std::int64_t>(o.linear_solver));
    for (double x : {o.rtol, o.atol_position, o.atol_velocity, o.atol_temperature, o.initial_step, o.max_step, o.dt})
        h.real(x);
    h.integer(o.max_steps);
    h.integer(o.implicit_is_linear);
    h.integer(o.use_preconditioner);
    h.integer(o.krylov_dimension);
    h.integer(static_cast<std::int64_t>(o.preconditioner_side));
    h.real(o.linear_tolerance);
    h.integer(o.stop_at_output);
}

std::uint64_t key_value(const std::string& key) { return std::stoull(key, nullptr, 16); }

ReferenceState compute_reference(const System& system, const ModelOptions& model, const IntegratorOptions& reference,
                                 double t_end) {
    ReferenceState ref;
    try {
        Simulation sim(system, model, reference);
        ref.energy_initial = sim.energy().total();
        const auto start = std::chrono::steady_clock::now();
        sim.advance_to(t_end);
        ref.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        ref.x = sim.positions();
        ref.v = sim.velocities();
        ref.T = sim.temperatures();
        ref.energy_final = sim.energy().total();
        ref.supplied = sim.flows().supplied();
        ref.steps = sim.stats().steps;
    } catch (const Error& e) {
        throw Error("compare: the reference run (cvode-bdf, rtol " + std::to_string(reference.rtol) +
                    ") failed, so nothing can be compared: " + e.what());
    }
    require(ref.x.allFinite() && ref.v.allFinite() && ref.T.allFinite(),
            "compare: the reference run ended with a non-finite state");
    return ref;
}

void write_cache(const std::string& path, const System& system, const ReferenceState& ref, const std::string& key,
                 double t_end) {
    CheckpointData data;
    data.time = t_end;
    data.step = ref.steps;
    data.box = system.box();
    data.masses = system.masses();
    data.x = ref.x;
    data.v = ref.v;
    data.T = ref.T;
    data.case_text = "# mesotherm compare reference cache\nreference_key = \"" + key + "\"\n";
    data.extra = {{"energy_initial", ref.energy_initial},
                  {"energy_final", ref.energy_final},
                  {"supplied", ref.supplied},
                  {"wall_seconds", ref.wall_seconds}};
    std::int64_t key_bits = 0;
    const std::uint64_t value = key_value(key);
    std::memcpy(&key_bits, &value, sizeof value);
    data.counters = {{"compare_reference_key", key_bits}, {"steps", ref.steps}};
    CheckpointOptions options;
    options.write_xdmf = false;
    write_checkpoint(path, data, options);
}

/// The cached reference, or false when the cache holds another key. Throws when @p path is
/// not a comparison cache at all (never overwrite a file we did not write).
bool read_cache(const std::string& path, const std::string& key, ReferenceState& ref) {
    CheckpointData data;
    try {
        data = read_checkpoint(path);
    } catch (const Error& e) {
        throw Error("compare: reference cache '" + path + "' exists but cannot be read (delete it to recompute): " +
                    e.what());
    }
    const auto stored = data.counters.find("compare_reference_key");
    require(stored != data.counters.end(), "compare: '" + path +
                                               "' is a checkpoint but not a comparison reference cache; "
                                               "refusing to overwrite it");
    std::uint64_t stored_key = 0;
    std::memcpy(&stored_key, &stored->second, sizeof stored_key);
    if (stored_key != key_value(key)) return false;
    const auto entry = [&](const auto& map, const std::string& name) {
        const auto found = map.find(name);
        require(found != map.end(), "compare: reference cache '" + path + "' lacks '" + name +
                                        "' (delete it to recompute)");
        return found->second;
    };
    ref.x = data.x;
    ref.v = data.v;
    ref.T = data.T;
    ref.energy_initial = entry(data.extra, "energy_initial");
    ref.energy_final = entry(data.extra, "energy_final");
    ref.supplied = entry(data.extra, "supplied");
    ref.wall_seconds = entry(data.extra, "wall_seconds");
    ref.steps = entry(data.counters, "steps");
    return true;
}

}  // namespace

IntegratorOptions reference_integrator_options(const IntegratorOptions& base, const CompareOptions& options) {
    require(std::isfinite(options.reference_rtol) && options.reference_rtol > 0.0,
            "compare: reference rtol must be positive, got " + std::to_string(options.reference_rtol));
    require(base.rtol > 0.0, "compare: base rtol must be positive (absolute tolerances are scaled by rtol / base.rtol)");
    IntegratorOptions reference = base;
    const double scale = options.reference_rtol / base.rtol;
    reference.method = Method::CvodeBdf;
    reference.linear_solver = LinearSolver::Automatic;
    reference.rtol = options.reference_rtol;
    reference.atol_position *= scale;
    reference.atol_velocity *= scale;
    reference.atol_temperature *= scale;
    reference.dt = 0.0;
    reference.max_steps = options.reference_max_steps;
    reference.stop_at_output = true;
    return reference;
}

std::string reference_key(const System& system, const ModelOptions& model, const IntegratorOptions& reference,
                          double t_end) {
    KeyHash h;
    h.text("mesotherm compare reference v1");
    hash_system(h, system);
    hash_model(h, model);
    hash_integrator(h, reference);
    h.real(t_end);
    char hex[17];
    std::snprintf(hex, sizeof hex, "%016" PRIx64, h.value());
    return hex;
}

namespace detail {

LoadedReference load_or_compute_reference(const System& system, const ModelOptions& model,
                                          const IntegratorOptions& reference, double t_end,
                                          const std::string& cache_path) {
    LoadedReference loaded;
    loaded.key = reference_key(system, model, reference, t_end);
    if (!cache_path.empty() && std::filesystem::exists(cache_path) &&
        read_cache(cache_path, loaded.key, loaded.state)) {
        loaded.from_cache = true;
        return loaded;
    }
    loaded.state = compute_reference(system, model, reference, t_end);
    loaded.computations = 1;
    if (!cache_path.empty()) write_cache(cache_path, system, loaded.state, loaded.key, t_end);
    return loaded;
}

}  // namespace detail
}  // namespace mesotherm
