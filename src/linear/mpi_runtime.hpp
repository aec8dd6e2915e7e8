#pragma once
/// @file mpi_runtime.hpp
/// @brief Private: MPI for the libraries that need it on one process too (Debian's hypre is
///        built with MPI and calls it even on MPI_COMM_SELF).
///
/// MPI can be initialised once per process, so this (and the lock below) is the one
/// process-wide state the library keeps: a host that initialises MPI itself keeps ownership (and finalises it); otherwise the
/// first AMG preconditioner initialises it and it is finalised at exit.

#include <mutex>

namespace mesotherm {

/// Initialises MPI (MPI_THREAD_SERIALIZED) unless the host has, and hypre, once per process.
/// Throws mesotherm::Error when MPI was already finalised or cannot start.
void require_mpi_and_hypre();

/// Held around every hypre call: hypre keeps process-wide state (its error flag, its MPI
/// calls under MPI_THREAD_SERIALIZED), so simulations on separate threads take turns in it.
std::unique_lock<std::mutex> lock_hypre();

}  // namespace mesotherm
