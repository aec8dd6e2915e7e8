#pragma once
// Internal: the few collective operations a distributed model needs, on one communicator.

#include <mpi.h>

#include <cstdint>
#include <functional>
#include <vector>

namespace mesotherm {

/// Sums @p values over every rank, in place (the same result on every rank).
void sum_over_ranks(MPI_Comm comm, double* values, int count);
/// The sum of @p value over every rank.
double sum_over_ranks(MPI_Comm comm, double value);
/// The sum of @p value over every rank.
std::int64_t sum_over_ranks(MPI_Comm comm, std::int64_t value);
/// The largest @p value of any rank.
double max_over_ranks(MPI_Comm comm, double value);
/// True when @p value is true on every rank.
bool all_ranks(MPI_Comm comm, bool value);

/// Runs @p body on every rank. When it throws on some ranks, every rank throws the error of
/// the lowest of them (same message; StepTooLarge, StopRequested and InternalError keep their
/// type, anything else becomes mesotherm::Error), so that all ranks take the same branch
/// (a SUNDIALS callback returns the same code everywhere) and none waits for the others forever.
void agree_on_failure(MPI_Comm comm, const std::function<void()>& body);

/// Every rank receives rank 0's @p count values of @p values (in place).
void broadcast_from_root(MPI_Comm comm, double* values, std::int64_t count);

/// Rank 0 receives every rank's @p local values, concatenated in rank order (empty elsewhere).
std::vector<double> gather_to_root(MPI_Comm comm, const std::vector<double>& local);
/// The same for integers.
std::vector<int> gather_to_root(MPI_Comm comm, const std::vector<int>& local);

}  // namespace mesotherm
