// libFuzzer target: the bytes of an H5MD file -> frames, observables and parameters, or a
// mesotherm::Error. The bytes are opened as an in-memory file image (no disk). Besides the
// sanitizers' findings, an HDF5 identifier still open after the reader is gone is a finding:
// every handle must be closed on every path.
#include <hdf5.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "mesotherm/error.hpp"
#include "mesotherm/io/h5md_reader.hpp"

namespace {

void read_everything(const std::uint8_t* data, std::size_t size) {
    const mesotherm::H5mdReader reader = mesotherm::H5mdReader::from_image(data, size, "fuzz.h5");
    (void)reader.box();
    (void)reader.masses();
    (void)reader.steps();
    (void)reader.times();
    for (std::int64_t i = 0; i < reader.frame_count(); ++i) (void)reader.read_frame(i);
    for (const std::string& name : reader.observable_names()) (void)reader.observable(name);
    (void)reader.case_text();
    (void)reader.solver_statistics();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    try {
        read_everything(data, size);
    } catch (const mesotherm::Error&) {
        // The contract: a damaged file is a mesotherm::Error.
    }
    const ssize_t open_ids = H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_ALL);
    if (open_ids != 0) {
        std::fprintf(stderr, "fuzz_h5md_reader: %zd HDF5 identifiers left open\n", open_ids);
        std::abort();
    }
    return 0;
}
