#pragma once
/// @file types.hpp
/// @brief Eigen aliases shared by the whole library.
///
/// Particle arrays are column-major D x N matrices: column i holds particle i, so the
/// storage order is x0, y0, (z0), x1, ... exactly as in the ODE state vector.

#include <Eigen/Core>

namespace mesotherm {

using Matrix = Eigen::MatrixXd;                       ///< D x N particle array
using Vector = Eigen::VectorXd;                       ///< one value per particle (or per unknown)
using MatrixMap = Eigen::Map<Eigen::MatrixXd>;        ///< view of a D x N block of a flat array
using ConstMatrixMap = Eigen::Map<const Eigen::MatrixXd>;  ///< read-only view of a D x N block of a flat array
using VectorMap = Eigen::Map<Eigen::VectorXd>;        ///< view of a length-N block of a flat array
using ConstVectorMap = Eigen::Map<const Eigen::VectorXd>;  ///< read-only view of a length-N block of a flat array
/// Read-only D x N argument: binds a Matrix, a map or a block without copying.
using ConstMatrixRef = Eigen::Ref<const Eigen::MatrixXd>;
/// Read-only vector argument: binds a Vector, a map or a segment without copying.
using ConstVectorRef = Eigen::Ref<const Eigen::VectorXd>;
using Vec3 = Eigen::Vector3d;                         ///< a point or displacement; unused trailing entries are 0

}  // namespace mesotherm
