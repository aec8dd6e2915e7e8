#include "parallel/collectives.hpp"

#include <algorithm>
#include <string>

#include "mesotherm/error.hpp"

namespace mesotherm {
namespace {

enum FailureKind : int { Generic = 1, TooLarge = 2, Stop = 3, Internal = 4 };

const std::string internal_prefix = "internal error: ";

[[noreturn]] void rethrow(int kind, const std::string& message) {
    switch (kind) {
    case TooLarge: throw StepTooLarge(message);
    case Stop: throw StopRequested(message);
    case Internal:
        throw InternalError(message.compare(0, internal_prefix.size(), internal_prefix) == 0
                                ? message.substr(internal_prefix.size())
                                : message);
    default: throw Error(message);
    }
}

template <class T>
std::vector<T> gather_values(MPI_Comm comm, const std::vector<T>& local, MPI_Datatype type) {
    int rank = 0, size = 1;
    MPI_Comm_rank(comm, &rank);
    MPI_Comm_size(comm, &size);
    const int count = static_cast<int>(local.size());
    std::vector<int> counts(rank == 0 ? size : 0), displacements;
    MPI_Gather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, comm);
    std::vector<T> all;
    if (rank == 0) {
        displacements.resize(size);
        std::int64_t total = 0;
        for (int r = 0; r < size; ++r) {
            require_invariant(total <= INT32_MAX, "gather_to_root: more than 2^31 values");
            displacements[r] = static_cast<int>(total);
            total += counts[r];
        }
        all.resize(static_cast<std::size_t>(total));
    }
    MPI_Gatherv(local.data(), count, type, all.data(), counts.data(), displacements.data(), type, 0, comm);
    return all;
}

}  // namespace

void sum_over_ranks(MPI_Comm comm, double* values, int count) {
    MPI_Allreduce(MPI_IN_PLACE, values, count, MPI_DOUBLE, MPI_SUM, comm);
}

double sum_over_ranks(MPI_Comm comm, double value) {
    MPI_Allreduce(MPI_IN_PLACE, &value, 1, MPI_DOUBLE, MPI_SUM, comm);
    return value;
}

std::int64_t sum_over_ranks(MPI_Comm comm, std::int64_t value) {
    MPI_Allreduce(MPI_IN_PLACE, &value, 1, MPI_INT64_T, MPI_SUM, comm);
    return value;
}

double max_over_ranks(MPI_Comm comm, double value) {
    MPI_Allreduce(MPI_IN_PLACE, &value, 1, MPI_DOUBLE, MPI_MAX, comm);
    return value;
}

bool all_ranks(MPI_Comm comm, bool value) {
    int flag = value ? 1 : 0;
    MPI_Allreduce(MPI_IN_PLACE, &flag, 1, MPI_INT, MPI_MIN, comm);
    return flag != 0;
}

void agree_on_failure(MPI_Comm comm, const std::function<void()>& body) {
    int rank = 0, size = 1;
    MPI_Comm_rank(comm, &rank);
    MPI_Comm_size(comm, &size);
    int kind = 0;
    std::string message;
    try {
        body();
    } catch (const StepTooLarge& e) {
        kind = TooLarge, message = e.what();
    } catch (const StopRequested& e) {
        kind = Stop, message = e.what();
    } catch (const InternalError& e) {
        kind = Internal, message = e.what();
    } catch (const std::exception& e) {
        kind = Generic, message = e.what();
    } catch (...) {
        kind = Internal, message = "unknown exception";
    }
    int first_failing = kind != 0 ? rank : size;
    MPI_Allreduce(MPI_IN_PLACE, &first_failing, 1, MPI_INT, MPI_MIN, comm);
    if (first_failing == size) return;
    int header[2] = {kind, static_cast<int>(message.size())};
    MPI_Bcast(header, 2, MPI_INT, first_failing, comm);
    message.resize(static_cast<std::size_t>(header[1]));
    MPI_Bcast(message.data(), header[1], MPI_CHAR, first_failing, comm);
    rethrow(header[0], message);
}

std::vector<double> gather_to_root(MPI_Comm comm, const std::vector<double>& local) {
    return gather_values(comm, local, MPI_DOUBLE);
}

std::vector<int> gather_to_root(MPI_Comm comm, const std::vector<int>& local) {
    return gather_values(comm, local, MPI_INT);
}

void broadcast_from_root(MPI_Comm comm, double* values, std::int64_t count) {
    // In pieces of at most 2^30 values: MPI counts are int.
    constexpr std::int64_t piece = std::int64_t(1) << 30;
    for (std::int64_t start = 0; start < count; start += piece)
        MPI_Bcast(values + start, static_cast<int>(std::min(piece, count - start)), MPI_DOUBLE, 0, comm);
}

}  // namespace mesotherm
