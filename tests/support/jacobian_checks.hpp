#pragma once
// The checks every new term's suite makes of a model at one state: its Jacobian matches central
// differences in every block of every IMEX part, and the explicit and implicit parts add up to
// the whole rate.

#include <string>

#include "mesotherm/model.hpp"

namespace mesotherm::testing {

/// Every block error of check_jacobian() below @p tolerance, for the full, explicit and implicit
/// parts at (@p t, @p y); @p where names the case in failure messages.
void expect_exact_jacobian(Model& model, double t, const Vector& y, const std::string& where = "",
                           double tolerance = 1e-6);

/// f_explicit + f_implicit = f_full at (@p t, @p y), to 1e-12 of the largest rate.
void expect_parts_sum_to_whole(Model& model, double t, const Vector& y);

}  // namespace mesotherm::testing
