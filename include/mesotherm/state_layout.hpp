#pragma once
/// @file state_layout.hpp
/// @brief Where x, v and T sit inside the flat ODE state y = [x (N*D), v (N*D), T (N)].

#include <cstdint>

#include "mesotherm/types.hpp"

namespace mesotherm {

/// The three blocks of the state vector.
enum class Block { Position = 0, Velocity = 1, Temperature = 2 };

/// "position", "velocity" or "temperature".
inline const char* block_long_name(Block b) {
    return b == Block::Position ? "position" : b == Block::Velocity ? "velocity" : "temperature";
}

/// Offsets and sizes of the x, v and T blocks for N particles in D dimensions.
struct StateLayout {
    int dim = 2;        ///< D, 2 or 3
    int particles = 0;  ///< N

    /// Number of entries of block @p b: N * D for x and v, N for T.
    std::int64_t block_size(Block b) const {
        return b == Block::Temperature ? particles : std::int64_t(particles) * dim;
    }
    /// Index in y of the first entry of block @p b.
    std::int64_t offset(Block b) const {
        switch (b) {
        case Block::Position: return 0;
        case Block::Velocity: return std::int64_t(particles) * dim;
        case Block::Temperature: return 2 * std::int64_t(particles) * dim;
        }
        return 0;
    }
    /// Length of y: (2 D + 1) N.
    std::int64_t size() const { return (2 * std::int64_t(dim) + 1) * particles; }
    /// Index in y of component @p c of particle @p i in block @p b (c = 0 for temperature).
    std::int64_t index(Block b, int i, int c = 0) const {
        return offset(b) + (b == Block::Temperature ? i : std::int64_t(i) * dim + c);
    }

    /// The block entry @p i of y belongs to.
    Block block_of(std::int64_t i) const {
        return i < offset(Block::Velocity) ? Block::Position
               : i < offset(Block::Temperature) ? Block::Velocity
                                                : Block::Temperature;
    }
    /// The particle entry @p i of y belongs to.
    int particle_of(std::int64_t i) const {
        const Block b = block_of(i);
        const std::int64_t within = i - offset(b);
        return static_cast<int>(b == Block::Temperature ? within : within / dim);
    }

    /// Writable D x N view of the positions in @p y.
    MatrixMap positions(double* y) const { return {y + offset(Block::Position), dim, particles}; }
    /// Writable D x N view of the velocities in @p y.
    MatrixMap velocities(double* y) const { return {y + offset(Block::Velocity), dim, particles}; }
    /// Writable length-N view of the temperatures in @p y.
    VectorMap temperatures(double* y) const { return {y + offset(Block::Temperature), particles}; }
    /// Read-only D x N view of the positions in @p y.
    ConstMatrixMap positions(const double* y) const { return {y + offset(Block::Position), dim, particles}; }
    /// Read-only D x N view of the velocities in @p y.
    ConstMatrixMap velocities(const double* y) const { return {y + offset(Block::Velocity), dim, particles}; }
    /// Read-only length-N view of the temperatures in @p y.
    ConstVectorMap temperatures(const double* y) const { return {y + offset(Block::Temperature), particles}; }
};

}  // namespace mesotherm
