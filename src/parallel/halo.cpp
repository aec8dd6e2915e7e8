#include "parallel/halo.hpp"

#include <algorithm>
#include <cmath>

#include "mesotherm/error.hpp"
#include "parallel/decomposition.hpp"

namespace mesotherm {
namespace {

constexpr int halo_tag = 17;

/// Centre and half-width of a set of folded coordinates, per axis (6 values).
struct BoundingBox {
    double centre[3] = {0.0, 0.0, 0.0};
    double half[3] = {0.0, 0.0, 0.0};
};

BoundingBox bounding_box(const Box& box, const Matrix& x) {
    BoundingBox b;
    for (int axis = 0; axis < box.dim; ++axis) {
        double lo = INFINITY, hi = -INFINITY;
        for (Eigen::Index p = 0; p < x.cols(); ++p) {
            const double c = folded_coordinate(box, axis, x(axis, p));
            lo = std::min(lo, c);
            hi = std::max(hi, c);
        }
        b.centre[axis] = 0.5 * (lo + hi);
        b.half[axis] = 0.5 * (hi - lo);
    }
    return b;
}

/// Distance from @p point to the box @p b (minimum image on periodic axes).
double distance_to(const Box& box, const BoundingBox& b, const double* point) {
    double squared = 0.0;
    for (int axis = 0; axis < box.dim; ++axis) {
        double d = folded_coordinate(box, axis, point[axis]) - b.centre[axis];
        if (box.periodic(axis)) d -= box.length(axis) * std::round(d / box.length(axis));
        const double outside = std::max(0.0, std::abs(d) - b.half[axis]);
        squared += outside * outside;
    }
    return std::sqrt(squared);
}

}  // namespace

Halo::Halo(MPI_Comm comm, const Box& box, const Matrix& owned_x, const std::vector<int>& owned_ids, double width)
    : comm_(comm) {
    int rank = 0, size = 1;
    MPI_Comm_rank(comm, &rank);
    MPI_Comm_size(comm, &size);
    require_invariant(owned_x.cols() >= 1 && owned_x.cols() == Eigen::Index(owned_ids.size()),
                      "Halo: every rank owns at least one particle, one id each");
    std::vector<BoundingBox> boxes(size);
    const BoundingBox mine = bounding_box(box, owned_x);
    MPI_Allgather(&mine, 6, MPI_DOUBLE, boxes.data(), 6, MPI_DOUBLE, comm);

    std::vector<int> send_counts(size, 0), receive_counts(size, 0);
    std::vector<std::vector<int>> to(size);
    for (int r = 0; r < size; ++r) {
        if (r == rank) continue;
        for (Eigen::Index p = 0; p < owned_x.cols(); ++p)
            if (distance_to(box, boxes[r], owned_x.col(p).data()) < width) to[r].push_back(static_cast<int>(p));
        send_counts[r] = static_cast<int>(to[r].size());
    }
    MPI_Alltoall(send_counts.data(), 1, MPI_INT, receive_counts.data(), 1, MPI_INT, comm);

    // Ids once, then only values in fill().
    std::vector<std::vector<int>> sent_ids(size), received_ids(size);
    std::vector<MPI_Request> requests;
    for (int r = 0; r < size; ++r) {
        if (receive_counts[r] == 0) continue;
        received_ids[r].resize(receive_counts[r]);
        requests.emplace_back();
        MPI_Irecv(received_ids[r].data(), receive_counts[r], MPI_INT, r, halo_tag, comm, &requests.back());
    }
    for (int r = 0; r < size; ++r) {
        if (send_counts[r] == 0) continue;
        for (int p : to[r]) sent_ids[r].push_back(owned_ids[p]);
        requests.emplace_back();
        MPI_Isend(sent_ids[r].data(), send_counts[r], MPI_INT, r, halo_tag, comm, &requests.back());
    }
    MPI_Waitall(static_cast<int>(requests.size()), requests.data(), MPI_STATUSES_IGNORE);

    for (int r = 0; r < size; ++r) {
        if (send_counts[r] > 0) {
            send_ranks_.push_back(r);
            send_particles_.push_back(std::move(to[r]));
        }
        if (receive_counts[r] > 0) {
            receive_ranks_.push_back(r);
            receive_counts_.push_back(receive_counts[r]);
            ghost_ids_.insert(ghost_ids_.end(), received_ids[r].begin(), received_ids[r].end());
        }
    }
    send_buffers_.resize(send_ranks_.size());
    receive_buffers_.resize(receive_ranks_.size());
}

std::int64_t Halo::values_sent_per_exchange(int dim) const {
    std::int64_t particles = 0;
    for (const std::vector<int>& list : send_particles_) particles += static_cast<std::int64_t>(list.size());
    return particles * (2 * dim + 1);
}

void Halo::fill(const StateLayout& owned, const double* owned_state, const StateLayout& local, double* local_state) {
    require_invariant(local.particles == owned.particles + ghosts() && local.dim == owned.dim,
                      "Halo::fill: the local layout holds the owned particles and the ghosts");
    const int dim = owned.dim, stride = 2 * dim + 1;
    requests_.clear();
    for (std::size_t k = 0; k < receive_ranks_.size(); ++k) {
        receive_buffers_[k].resize(static_cast<std::size_t>(receive_counts_[k]) * stride);
        requests_.emplace_back();
        MPI_Irecv(receive_buffers_[k].data(), receive_counts_[k] * stride, MPI_DOUBLE, receive_ranks_[k], halo_tag,
                  comm_, &requests_.back());
    }
    for (std::size_t k = 0; k < send_ranks_.size(); ++k) {
        std::vector<double>& buffer = send_buffers_[k];
        buffer.resize(send_particles_[k].size() * stride);
        double* out = buffer.data();
        for (int p : send_particles_[k]) {
            for (int a = 0; a < dim; ++a) *out++ = owned_state[owned.index(Block::Position, p, a)];
            for (int a = 0; a < dim; ++a) *out++ = owned_state[owned.index(Block::Velocity, p, a)];
            *out++ = owned_state[owned.index(Block::Temperature, p)];
        }
        requests_.emplace_back();
        MPI_Isend(buffer.data(), static_cast<int>(buffer.size()), MPI_DOUBLE, send_ranks_[k], halo_tag, comm_,
                  &requests_.back());
    }
    // The owned particles while the messages travel.
    const std::int64_t n = owned.particles;
    std::copy_n(owned_state + owned.offset(Block::Position), n * dim, local_state + local.offset(Block::Position));
    std::copy_n(owned_state + owned.offset(Block::Velocity), n * dim, local_state + local.offset(Block::Velocity));
    std::copy_n(owned_state + owned.offset(Block::Temperature), n, local_state + local.offset(Block::Temperature));
    MPI_Waitall(static_cast<int>(requests_.size()), requests_.data(), MPI_STATUSES_IGNORE);
    int ghost = owned.particles;
    for (std::size_t k = 0; k < receive_ranks_.size(); ++k) {
        const double* in = receive_buffers_[k].data();
        for (int g = 0; g < receive_counts_[k]; ++g, ++ghost) {
            for (int a = 0; a < dim; ++a) local_state[local.index(Block::Position, ghost, a)] = *in++;
            for (int a = 0; a < dim; ++a) local_state[local.index(Block::Velocity, ghost, a)] = *in++;
            local_state[local.index(Block::Temperature, ghost)] = *in++;
        }
    }
}

}  // namespace mesotherm
