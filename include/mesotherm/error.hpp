#pragma once
/// @file error.hpp
/// @brief The one exception type mesotherm throws, and an always-on check.

#include <stdexcept>
#include <string>

namespace mesotherm {

/// Every failure mesotherm reports: bad input, a solver that gave up, an I/O error.
/// The message names the cause (and, where known, the file, key, time or return code).
class Error : public std::runtime_error {
public:
    /// An error whose what() is @p message.
    explicit Error(const std::string& message) : std::runtime_error(message) {}
};

/// A trial state the model refuses because the step moved a particle too far (beyond half the
/// neighbour skin): recoverable, a smaller step helps. For a fixed-step method it is a blow-up.
class StepTooLarge : public Error {
public:
    /// An error whose what() is @p message.
    explicit StepTooLarge(const std::string& message) : Error(message) {}
};

/// Thrown once a stop flag (Integrator::set_stop_flag, Model::set_stop_flag) is raised: by
/// Integrator::advance_to() and step(), whose time() and state() are then the last completed
/// step, and by an evaluation the model abandons part way.
class StopRequested : public Error {
public:
    /// A stop whose what() is @p message.
    explicit StopRequested(const std::string& message) : Error(message) {}
};

/// A programming error inside mesotherm (a violated invariant, a Jacobian entry outside its
/// pattern): not caused by the input or by a too-large step, so a solver must not retry.
class InternalError : public Error {
public:
    /// An error whose what() is "internal error: <message>".
    explicit InternalError(const std::string& message) : Error("internal error: " + message) {}
};

/// Throws mesotherm::InternalError with @p message when the invariant @p condition is false.
inline void require_invariant(bool condition, const std::string& message) {
    if (!condition) throw InternalError(message);
}

/// Throws mesotherm::Error with @p message when @p condition is false.
/// Always on, unlike assert: these guard user input and physical validity. This overload
/// builds nothing unless the check fails, so it is the one for hot paths.
inline void require(bool condition, const char* message) {
    if (!condition) throw Error(message);
}

/// Same, for a message built by the caller (it is built before the test: keep it off hot paths,
/// or use require_that).
inline void require(bool condition, const std::string& message) {
    if (!condition) throw Error(message);
}

/// Throws mesotherm::Error with the message @p make_message() returns, calling it only when
/// @p condition is false: formatting costs nothing while the check passes.
template <class MakeMessage>
void require_that(bool condition, MakeMessage&& make_message) {
    if (!condition) throw Error(make_message());
}

}  // namespace mesotherm
