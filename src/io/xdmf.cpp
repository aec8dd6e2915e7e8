#include "mesotherm/io/xdmf.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <sstream>

#include "mesotherm/error.hpp"
#include "mesotherm/io/h5md_reader.hpp"

namespace mesotherm {

namespace {

std::string xml_escaped(const std::string& text) {
    std::string escaped;
    for (char c : text) {
        switch (c) {
            case '&': escaped += "&amp;"; break;
            case '<': escaped += "&lt;"; break;
            case '>': escaped += "&gt;"; break;
            case '"': escaped += "&quot;"; break;
            case '\'': escaped += "&apos;"; break;
            default: escaped += c;
        }
    }
    return escaped;
}

/// Dimensions as XDMF writes them: "a b c".
std::string dims_text(const std::vector<std::int64_t>& dims) {
    std::string text;
    for (std::size_t i = 0; i < dims.size(); ++i) text += (i ? " " : "") + std::to_string(dims[i]);
    return text;
}

/// An HDF DataItem taking entry @p frame of dataset @p path (whose entries have shape
/// @p entry_shape, out of @p frames entries) with Xdmf 3's "path|start:stride:count:dims"
/// selection. ParaView's default reader (Xdmf3ReaderS) reads this, but not HyperSlab items.
void write_frame_slab(std::ostream& out, const std::string& file, const std::string& path, std::int64_t frame,
                      std::int64_t frames, const std::vector<std::int64_t>& entry_shape, const char* indent) {
    std::vector<std::int64_t> count{1}, full{frames}, start{frame}, stride{1};
    for (std::int64_t extent : entry_shape) {
        count.push_back(extent);
        full.push_back(extent);
        start.push_back(0);
        stride.push_back(1);
    }
    out << indent << "<DataItem Dimensions=\"" << dims_text(entry_shape)
        << "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << file << ":" << path << "|"
        << dims_text(start) << ":" << dims_text(stride) << ":" << dims_text(count) << ":" << dims_text(full)
        << "</DataItem>\n";
}

void write_frame_attribute(std::ostream& out, const XdmfLayout& layout, const std::string& file, const char* name,
                           bool vector, std::int64_t frame) {
    const std::int64_t frames = static_cast<std::int64_t>(layout.times.size());
    std::vector<std::int64_t> entry_shape{layout.particle_count};
    if (vector) entry_shape.push_back(layout.dimension);
    out << "        <Attribute Name=\"" << name << "\" AttributeType=\"" << (vector ? "Vector" : "Scalar")
        << "\" Center=\"Node\">\n";
    write_frame_slab(out, file, std::string("/particles/all/") + name + "/value", frame, frames, entry_shape,
                     "          ");
    out << "        </Attribute>\n";
}

}  // namespace

std::string xdmf_text(const XdmfLayout& layout) {
    const std::string file = xml_escaped(layout.h5_file_name);
    const std::int64_t n = layout.particle_count;
    const std::int64_t frames = static_cast<std::int64_t>(layout.times.size());
    std::ostringstream out;
    out.precision(17);
    out << "<?xml version=\"1.0\" ?>\n"
        << "<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
        << "<Xdmf Version=\"3.0\">\n"
        << "  <Domain>\n"
        << "    <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (std::int64_t frame = 0; frame < frames; ++frame) {
        out << "      <Grid Name=\"frame " << frame << "\" GridType=\"Uniform\">\n"
            << "        <Time Value=\"" << layout.times[static_cast<std::size_t>(frame)] << "\"/>\n"
            // N one-vertex cells with implicit connectivity 0..N-1 (a single N-vertex cell
            // without connectivity crashes Xdmf3ReaderS).
            << "        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n
            << "\" NodesPerElement=\"1\"/>\n"
            << "        <Geometry GeometryType=\"" << (layout.dimension == 2 ? "XY" : "XYZ") << "\">\n";
        write_frame_slab(out, file, "/particles/all/position/value", frame, frames, {n, layout.dimension},
                         "          ");
        out << "        </Geometry>\n";
        write_frame_attribute(out, layout, file, "temperature", false, frame);
        write_frame_attribute(out, layout, file, "velocity", true, frame);
        if (layout.has_forces) write_frame_attribute(out, layout, file, "force", true, frame);
        for (const std::string& name : layout.particle_scalars)
            write_frame_attribute(out, layout, file, xml_escaped(name).c_str(), false, frame);
        out << "        <Attribute Name=\"mass\" AttributeType=\"Scalar\" Center=\"Node\">\n"
            << "          <DataItem Dimensions=\"" << n << "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">"
            << file << ":/particles/all/mass</DataItem>\n"
            << "        </Attribute>\n"
            << "      </Grid>\n";
    }
    out << "    </Grid>\n"
        << "  </Domain>\n"
        << "</Xdmf>\n";
    return out.str();
}

void write_xdmf(const std::string& xmf_path, const XdmfLayout& layout) {
    const std::string text = xdmf_text(layout);
    const std::string temporary = xmf_path + ".tmp-" + std::to_string(::getpid());
    auto fail = [&](const std::string& what) {
        const std::string cause = std::strerror(errno);
        std::remove(temporary.c_str());
        throw Error("XDMF sidecar '" + xmf_path + "': " + what + ": " + cause);
    };
    std::FILE* stream = std::fopen(temporary.c_str(), "wb");
    if (stream == nullptr) fail("cannot create '" + temporary + "'");
    const bool written = std::fwrite(text.data(), 1, text.size(), stream) == text.size();
    const bool closed = std::fclose(stream) == 0;
    if (!written || !closed) fail("cannot write '" + temporary + "'");
    // rename() replaces atomically: a viewer sees the old sidecar or the new one, never half.
    if (std::rename(temporary.c_str(), xmf_path.c_str()) != 0) fail("cannot rename '" + temporary + "'");
}

std::string xdmf_path_for(const std::string& h5_path) {
    const auto slash = h5_path.find_last_of('/');
    const auto dot = h5_path.find_last_of('.');
    const bool has_extension = dot != std::string::npos && (slash == std::string::npos || dot > slash + 1);
    return (has_extension ? h5_path.substr(0, dot) : h5_path) + ".xmf";
}

std::string write_xdmf_for(const std::string& h5_path) {
    const H5mdReader reader(h5_path);
    XdmfLayout layout;
    const auto slash = h5_path.find_last_of('/');
    layout.h5_file_name = slash == std::string::npos ? h5_path : h5_path.substr(slash + 1);
    layout.dimension = reader.dimension();
    layout.particle_count = reader.particle_count();
    layout.times = reader.times();
    layout.has_forces = reader.has_forces();
    layout.particle_scalars = reader.particle_scalar_names();
    const std::string xmf_path = xdmf_path_for(h5_path);
    write_xdmf(xmf_path, layout);
    return xmf_path;
}

}  // namespace mesotherm
