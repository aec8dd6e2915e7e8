#pragma once
/// @file state_layout.hpp
/// @brief Where x, v and T sit inside the flat ODE state y = [x (N*D), v (N*D), T (N)].

#include <cstdint>

#include "mesotherm/types.hpp"

namespace mesotherm {

/// The three blocks of the state vector.
enum class Block { Position = 0, Velocity = 1, Temperature = 2 };

/// Offsets and sizes of the x, v and T blocks for N particles in D dimensions.
struct StateLayout {
    int dim = 2;
    int particles = 0;

    std::int64_t block_size(Block b) const {
        return b == Block::Temperature ? particles : std::int64_t(particles) * dim;
    }
    std::int64_t offset(Block b) const {
        switch (b) {
        case Block::Position: return 0;
        case Block::Velocity: return std::int64_t(particles) * dim;
        case Block::Temperature: return 2 * std::int64_t(particles) * dim;
        }
        return 0;
    }
    std::int64_t size() const { return (2 * std::int64_t(dim) + 1) * particles; }
    /// Index in y of component @p c of particle @p i in block @p b (c = 0 for temperature).
    std::int64_t index(Block b, int i, int c = 0) const {
        return offset(b) + (b == Block::Temperature ? i : std::int64_t(i) * dim + c);
    }

    MatrixMap positions(double* y) const { return {y + offset(Block::Position), dim, particles}; }
    MatrixMap velocities(double* y) const { return {y + offset(Block::Velocity), dim, particles}; }
    VectorMap temperatures(double* y) const { return {y + offset(Block::Temperature), particles}; }
    ConstMatrixMap positions(const double* y) const { return {y + offset(Block::Position), dim, particles}; }
    ConstMatrixMap velocities(const double* y) const { return {y + offset(Block::Velocity), dim, particles}; }
    ConstVectorMap temperatures(const double* y) const { return {y + offset(Block::Temperature), particles}; }
};

}  // namespace mesotherm
