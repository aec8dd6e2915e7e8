#include "mesotherm/observables.hpp"

#include <cmath>
#include <set>

#include <fmt/format.h>

#include "mesotherm/error.hpp"
#include "mesotherm/particle_model.hpp"
#include "mesotherm/physics/mixing.hpp"
#include "model/particle_materials.hpp"

namespace mesotherm {
namespace {

const char* const axis_suffix[] = {"_x", "_y", "_z"};

/// @p x folded into the box on its periodic axes (a region is given in box coordinates).
Vec3 folded(const Box& box, const double* x) {
    Vec3 p = Vec3::Zero();
    for (int a = 0; a < box.dim; ++a) {
        p[a] = x[a];
        if (box.periodic(a)) p[a] -= box.length(a) * std::floor((p[a] - box.lo[a]) / box.length(a));
    }
    return p;
}

/// How many images of the plane x_axis = at lie at or below @p coordinate: on a periodic axis
/// the planes at + k L (so crossing any of them counts), else the one plane (0 or 1).
double plane_images_below(const Box& box, int axis, double at, double coordinate) {
    if (box.periodic(axis)) return std::floor((coordinate - at) / box.length(axis)) + 1.0;
    return coordinate >= at ? 1.0 : 0.0;
}

void require_usable_name(const std::string& name, const std::string& what) {
    require(!name.empty() && name.find('/') == std::string::npos && name != "." && name != "..",
            fmt::format("observables: {} '{}' cannot name an H5MD element (empty or contains '/')", what, name));
}

}  // namespace

RunObservables::RunObservables(const ParticleModel& model, std::vector<ObservableSpec> specs)
    : dim_(model.system().dim()), specs_(std::move(specs)) {
    const System& system = model.system();
    std::set<std::string> names;
    for (const Group& group : system.groups()) {
        require_usable_name(group.name, "group");
        group_names_.push_back(group.name);
        in_group_.emplace_back(system.size(), 0);
        for (const int id : group.members) in_group_.back()[id] = 1;
        names.insert(group.name);
    }
    for (const ObservableSpec& spec : specs_) {
        require_usable_name(spec.name, "observable");
        require(spec.name.find('.') == std::string::npos,
                fmt::format("observable '{}': a name holds no '.' (those are the groups' `<group>.<quantity>`)",
                            spec.name));
        for (const char* taken : reserved_observable_names)
            require(spec.name != taken, fmt::format("observable '{}' is one every run writes", spec.name));
        require(names.insert(spec.name).second,
                fmt::format("observable '{}' is named twice, or names a group", spec.name));
        require(spec.axis >= 0 && spec.axis < dim_,
                fmt::format("observable '{}': axis {} is not one of the {} axes", spec.name, spec.axis, dim_));
    }
    work_.assign(group_names_.size(), 0.0);
    heat_.assign(group_names_.size(), 0.0);
    // The whole system's particles, indexed by id: each one's own melting, not a local model's.
    ModelOptions options = model.options();
    assign_particle_materials(system, options);
    phase_ = options.potential;
}

std::vector<double> RunObservables::group_rates(ParticleModel& model, const ParticleLoads& loads) const {
    const int stride = dim_ + 2;
    std::vector<double> rates(group_names_.size() * stride, 0.0);
    const Matrix& v = loads.velocity;
    const std::vector<int>& ids = model.particle_ids();
    for (std::size_t g = 0; g < group_names_.size(); ++g) {
        double* r = &rates[g * stride];
        for (int k = 0; k < loads.force.cols(); ++k) {
            if (!in_group_[g][ids[k]]) continue;
            for (int a = 0; a < dim_; ++a) r[a] += loads.force(a, k);
            r[dim_] += loads.force.col(k).dot(v.col(k));
            r[dim_ + 1] += loads.heating[k];
        }
    }
    model.sum_over_processes(rates.data(), static_cast<int>(rates.size()));
    return rates;
}

std::vector<double> RunObservables::plane_sides(const ParticleModel& model, const double* y) const {
    const System& system = model.system();
    const std::vector<int>& ids = model.particle_ids();
    const ConstMatrixMap x = model.layout().positions(y);
    std::vector<double> sides;
    for (const ObservableSpec& spec : specs_) {
        if (spec.kind != ObservableKind::MassFlux) continue;
        std::vector<double> side(system.size(), 0.0);
        for (int k = 0; k < model.layout().particles; ++k)
            side[ids[k]] = plane_images_below(system.box(), spec.axis, spec.at, x(spec.axis, k));
        sides.insert(sides.end(), side.begin(), side.end());
    }
    return sides;
}

void RunObservables::start(ParticleModel& model, double t, const double* y) {
    // Every process has the same groups: all skip the evaluation together when there are none.
    if (!group_names_.empty()) rates_ = group_rates(model, model.local_loads(y, t));
    work_.assign(group_names_.size(), 0.0);
    heat_.assign(group_names_.size(), 0.0);
    carried_flux_.clear();
    sides_at_start_ = plane_sides(model, y);  // each particle on its owner, zero elsewhere
    model.sum_over_processes(sides_at_start_.data(), static_cast<int>(sides_at_start_.size()));
    last_time_ = t;
}

void RunObservables::step_accepted(ParticleModel& model, double t) {
    if (group_names_.empty()) return;
    const std::vector<double> now = group_rates(model, model.accepted_loads());
    const double half_dt = 0.5 * (t - last_time_);
    const int stride = dim_ + 2;
    for (std::size_t g = 0; g < group_names_.size(); ++g) {
        work_[g] += half_dt * (now[g * stride + dim_] + rates_[g * stride + dim_]);
        heat_[g] += half_dt * (now[g * stride + dim_ + 1] + rates_[g * stride + dim_ + 1]);
    }
    rates_ = now;
    last_time_ = t;
}

void RunObservables::continue_from(const std::map<std::string, double>& totals) {
    const auto total = [&](const std::string& name) {
        const auto found = totals.find(name);
        return found == totals.end() ? 0.0 : found->second;
    };
    for (std::size_t g = 0; g < group_names_.size(); ++g) {
        work_[g] += total(group_names_[g] + ".work");
        heat_[g] += total(group_names_[g] + ".heat");
    }
    for (const ObservableSpec& spec : specs_)
        if (spec.kind == ObservableKind::MassFlux) carried_flux_[spec.name] = total(spec.name);
}

std::vector<double> RunObservables::mass_fluxes(const ParticleModel& model, const double* y) const {
    const System& system = model.system();
    const std::vector<int>& ids = model.particle_ids();
    const ConstMatrixMap x = model.layout().positions(y);
    std::vector<double> fluxes;
    for (const ObservableSpec& spec : specs_) {
        if (spec.kind != ObservableKind::MassFlux) continue;
        const double* start = &sides_at_start_[fluxes.size() * system.size()];
        double mass = 0.0;
        for (int k = 0; k < model.layout().particles; ++k)
            mass += system.masses()[ids[k]] *
                    (plane_images_below(system.box(), spec.axis, spec.at, x(spec.axis, k)) - start[ids[k]]);
        fluxes.push_back(mass);
    }
    model.sum_over_processes(fluxes.data(), static_cast<int>(fluxes.size()));
    std::size_t k = 0;
    for (const ObservableSpec& spec : specs_) {
        if (spec.kind != ObservableKind::MassFlux) continue;
        const auto carried = carried_flux_.find(spec.name);
        if (carried != carried_flux_.end()) fluxes[k] += carried->second;
        ++k;
    }
    return fluxes;
}

std::map<std::string, double> RunObservables::cumulative(const ParticleModel& model, const double* y) const {
    std::map<std::string, double> totals;
    for (std::size_t g = 0; g < group_names_.size(); ++g) {
        totals[group_names_[g] + ".work"] = work_[g];
        totals[group_names_[g] + ".heat"] = heat_[g];
    }
    const std::vector<double> fluxes = mass_fluxes(model, y);
    std::size_t k = 0;
    for (const ObservableSpec& spec : specs_)
        if (spec.kind == ObservableKind::MassFlux) totals[spec.name] = fluxes[k++];
    return totals;
}

std::map<std::string, double> RunObservables::values(ParticleModel& model, double t, const double* y) const {
    const System& system = model.system();
    const std::vector<int>& ids = model.particle_ids();
    const StateLayout layout = model.layout();
    const ConstMatrixMap x = layout.positions(y), v = layout.velocities(y);
    const ConstVectorMap T = layout.temperatures(y);
    const std::size_t groups = group_names_.size();
    // One sum over the processes: per group count, sum T, sum v; per observable its sums.
    const int group_stride = dim_ + 2;
    std::vector<double> sums(groups * group_stride + 2 * specs_.size(), 0.0);
    for (int k = 0; k < layout.particles; ++k) {
        for (std::size_t g = 0; g < groups; ++g) {
            if (!in_group_[g][ids[k]]) continue;
            double* s = &sums[g * group_stride];
            s[0] += 1.0;
            s[1] += T[k];
            for (int a = 0; a < dim_; ++a) s[2 + a] += v(a, k);
        }
    }
    for (std::size_t o = 0; o < specs_.size(); ++o) {
        const ObservableSpec& spec = specs_[o];
        if (spec.kind != ObservableKind::MoltenFraction) continue;
        double* s = &sums[groups * group_stride + 2 * o];
        for (int k = 0; k < layout.particles; ++k) {
            if (!spec.region.contains(folded(system.box(), x.col(k).data()).data(), dim_)) continue;
            s[0] += 1.0;
            if (pair_weight(phase_, T[k], ids[k]).value < 0.5) s[1] += 1.0;
        }
    }
    model.sum_over_processes(sums.data(), static_cast<int>(sums.size()));
    const std::vector<double> fluxes = mass_fluxes(model, y);
    const std::vector<double> rates =
        group_names_.empty() ? std::vector<double>{} : group_rates(model, model.local_loads(y, t));

    std::map<std::string, double> out;
    for (std::size_t g = 0; g < groups; ++g) {
        const std::string& name = group_names_[g];
        const double* s = &sums[g * group_stride];
        const double count = s[0];
        out[name + ".count"] = count;
        out[name + ".work"] = work_[g];
        out[name + ".heat"] = heat_[g];
        out[name + ".mean_temperature"] = count > 0.0 ? s[1] / count : 0.0;
        for (int a = 0; a < dim_; ++a) {
            out[name + ".force" + axis_suffix[a]] = rates[g * (dim_ + 2) + a];
            out[name + ".mean_velocity" + axis_suffix[a]] = count > 0.0 ? s[2 + a] / count : 0.0;
        }
    }
    std::size_t flux_index = 0;
    for (std::size_t o = 0; o < specs_.size(); ++o) {
        const double* s = &sums[groups * group_stride + 2 * o];
        out[specs_[o].name] = specs_[o].kind == ObservableKind::MassFlux ? fluxes[flux_index++]
                                                                         : (s[0] > 0.0 ? s[1] / s[0] : 0.0);
    }
    return out;
}

}  // namespace mesotherm
