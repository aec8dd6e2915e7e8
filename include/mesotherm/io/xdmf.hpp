#pragma once
/// @file xdmf.hpp
/// @brief The XDMF 3 sidecar that lets ParaView open an H5MD trajectory without plugins.
///
/// The sidecar `<stem>.xmf` sits next to `<stem>.h5` and holds a temporal collection with one
/// uniform grid per frame: N Polyvertex cells of one particle each (implicit connectivity),
/// Geometry XY (2D) or XYZ (3D) selecting frame k of /particles/all/position/value with Xdmf 3's
/// "file:path|start:stride:count:dims" HDF reference (ParaView's default reader, Xdmf3ReaderS,
/// reads that but not HyperSlab DataItems), and node attributes temperature,
/// velocity (vector), force (vector, when stored), mass and any per-particle fields. Data stay in the .h5 file, which
/// the sidecar names by its base name, so the pair can be moved together.

#include <cstdint>
#include <string>
#include <vector>

namespace mesotherm {

/// What a sidecar describes.
struct XdmfLayout {
    std::string h5_file_name;        ///< the .h5 file as the sidecar refers to it (base name)
    int dimension = 2;               ///< D, 2 or 3
    std::int64_t particle_count = 0; ///< N
    std::vector<double> times;       ///< one per frame described, in order
    bool has_forces = false;         ///< add a force attribute
    std::vector<std::string> particle_scalars;  ///< scalar attributes /particles/all/<name> (per-particle fields)
};

/// The sidecar's XML text for @p layout.
std::string xdmf_text(const XdmfLayout& layout);

/// Writes @p layout to @p xmf_path atomically (temporary file in the same directory, then
/// rename), so ParaView never reads half a file. Throws mesotherm::Error naming the path.
void write_xdmf(const std::string& xmf_path, const XdmfLayout& layout);

/// The sidecar path for @p h5_path: its extension (if any) replaced by ".xmf".
std::string xdmf_path_for(const std::string& h5_path);

/// (Re)writes the sidecar of an existing H5MD file from its contents, e.g. after a killed
/// run whose sidecar lags behind its last frames. Returns the sidecar path.
std::string write_xdmf_for(const std::string& h5_path);

}  // namespace mesotherm
