#include "mesotherm/jacobian_check.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace mesotherm {
namespace {

constexpr std::array<Block, 3> kBlocks{Block::Position, Block::Velocity, Block::Temperature};

Block block_of(const StateLayout& layout, std::int64_t k) {
    if (k < layout.offset(Block::Velocity)) return Block::Position;
    if (k < layout.offset(Block::Temperature)) return Block::Velocity;
    return Block::Temperature;
}

/// Dense n x n matrix, column major, enough for the small systems a check runs on.
struct Dense {
    std::int64_t n;
    std::vector<double> a;
    explicit Dense(std::int64_t size) : n(size), a(size * size, 0.0) {}
    double& at(std::int64_t r, std::int64_t c) { return a[c * n + r]; }
    double at(std::int64_t r, std::int64_t c) const { return a[c * n + r]; }
};

Dense finite_difference_jacobian(OdeProblem& problem, double t, const double* y, const JacobianCheckOptions& o) {
    const StateLayout layout = problem.layout();
    const std::int64_t n = layout.size();
    std::array<double, 3> scale{0, 0, 0};
    for (std::int64_t k = 0; k < n; ++k) {
        double& s = scale[int(block_of(layout, k))];
        s = std::max(s, std::abs(y[k]));
    }
    Dense fd(n);
    std::vector<double> yp(y, y + n), fp(n), fm(n);
    for (std::int64_t c = 0; c < n; ++c) {
        const double h = o.relative_step * std::max({std::abs(y[c]), scale[int(block_of(layout, c))], 1.0});
        yp[c] = y[c] + h;
        problem.rhs(t, yp.data(), fp.data(), o.part);
        yp[c] = y[c] - h;
        problem.rhs(t, yp.data(), fm.data(), o.part);
        yp[c] = y[c];
        for (std::int64_t r = 0; r < n; ++r) fd.at(r, c) = (fp[r] - fm[r]) / (2.0 * h);
    }
    return fd;
}

Dense analytic_jacobian(OdeProblem& problem, double t, const double* y, RhsPart part) {
    CsrMatrix jac;
    problem.jacobian(t, y, part, jac);
    Dense dense(jac.rows);
    for (std::int64_t r = 0; r < jac.rows; ++r)
        for (std::int64_t k = jac.row_start[r]; k < jac.row_start[r + 1]; ++k) dense.at(r, jac.col_index[k]) += jac.values[k];
    return dense;
}

}  // namespace

std::string block_name(Block b) {
    switch (b) {
    case Block::Position: return "x";
    case Block::Velocity: return "v";
    case Block::Temperature: return "T";
    }
    return "?";
}

JacobianCheckResult check_jacobian(OdeProblem& problem, double t, const double* y, const JacobianCheckOptions& options) {
    const StateLayout layout = problem.layout();
    const std::int64_t n = layout.size();
    const Dense fd = finite_difference_jacobian(problem, t, y, options);
    const Dense exact = analytic_jacobian(problem, t, y, options.part);

    JacobianCheckResult result;
    for (Block rb : kBlocks) {
        const std::int64_t r0 = layout.offset(rb), r1 = r0 + layout.block_size(rb);
        double row_scale = 0.0;
        for (std::int64_t c = 0; c < n; ++c)
            for (std::int64_t r = r0; r < r1; ++r) row_scale = std::max(row_scale, std::abs(fd.at(r, c)));
        for (Block cb : kBlocks) {
            const std::int64_t c0 = layout.offset(cb), c1 = c0 + layout.block_size(cb);
            double block_scale = 0.0, diff = 0.0;
            for (std::int64_t c = c0; c < c1; ++c)
                for (std::int64_t r = r0; r < r1; ++r) {
                    block_scale = std::max(block_scale, std::abs(fd.at(r, c)));
                    diff = std::max(diff, std::abs(fd.at(r, c) - exact.at(r, c)));
                }
            const double denom = std::max({block_scale, 1e-8 * row_scale, 1e-300});
            const double error = diff == 0.0 ? 0.0 : diff / denom;
            result.block_error[block_name(rb) + "_" + block_name(cb)] = error;
        }
    }

    // The Jacobian-vector product against the finite-difference matrix times a fixed vector.
    std::vector<double> v(n), jv(n);
    for (std::int64_t k = 0; k < n; ++k) v[k] = std::sin(1.0 + 0.37 * double(k));
    problem.jacobian_times_vector(t, y, v.data(), jv.data(), options.part);
    double diff = 0.0, scale = 0.0;
    for (std::int64_t r = 0; r < n; ++r) {
        double ref = 0.0;
        for (std::int64_t c = 0; c < n; ++c) ref += fd.at(r, c) * v[c];
        diff = std::max(diff, std::abs(ref - jv[r]));
        scale = std::max(scale, std::abs(ref));
    }
    result.block_error["Jv"] = diff == 0.0 ? 0.0 : diff / std::max(scale, 1e-300);

    for (const auto& [name, error] : result.block_error) {
        if (error >= result.max_error) {
            result.max_error = error;
            result.worst_block = name;
        }
    }
    return result;
}

}  // namespace mesotherm
