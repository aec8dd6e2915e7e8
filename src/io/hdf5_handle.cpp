#include "io/hdf5_handle.hpp"

#include <sys/statvfs.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <limits>
#include <sstream>

#include "mesotherm/error.hpp"

namespace mesotherm::hdf5 {

Handle& Handle::operator=(Handle&& other) noexcept {
    if (this != &other) {
        reset();
        id_ = other.id_;
        closer_ = other.closer_;
        other.id_ = H5I_INVALID_HID;
    }
    return *this;
}

bool Handle::reset() noexcept {
    bool ok = true;
    if (id_ >= 0 && closer_ != nullptr) ok = closer_(id_) >= 0;
    id_ = H5I_INVALID_HID;
    return ok;
}

QuietErrors::QuietErrors() {
    H5Eget_auto2(H5E_DEFAULT, &previous_function_, &previous_data_);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}

QuietErrors::~QuietErrors() { H5Eset_auto2(H5E_DEFAULT, previous_function_, previous_data_); }

namespace {

herr_t keep_innermost(unsigned position, const H5E_error2_t* entry, void* client) {
    // Walking upward, position 0 is where the library detected the problem.
    if (position == 0 && entry->desc != nullptr) *static_cast<std::string*>(client) = entry->desc;
    return 0;
}

}  // namespace

void require_free_space(const std::string& path, std::uint64_t bytes) {
    const auto slash = path.find_last_of('/');
    const std::string directory = slash == std::string::npos ? "." : slash == 0 ? "/" : path.substr(0, slash);
    struct statvfs status {};
    // A directory that cannot be queried (missing, no permission) is left to the write itself,
    // which then fails naming its own cause ("cannot create the file: ...").
    if (::statvfs(directory.c_str(), &status) != 0) return;
    const std::uint64_t free_bytes = static_cast<std::uint64_t>(status.f_bavail) * status.f_frsize;
    const std::uint64_t needed = bytes + close_reserve_bytes;
    if (free_bytes >= needed) return;
    const auto kilobytes = [](std::uint64_t count) {
        char text[32];
        std::snprintf(text, sizeof text, "%.1f kB", static_cast<double>(count) / 1024.0);
        return std::string(text);
    };
    throw Error(std::string(std::strerror(ENOSPC)) + ": " + kilobytes(free_bytes) + " free in '" + directory +
                "', writing needs " + kilobytes(needed) + " (" + kilobytes(bytes) + " of data and " +
                kilobytes(close_reserve_bytes) + " kept free for closing the file)");
}

std::string last_error_description() {
    std::string description;
    H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, keep_innermost, &description);
    return description;
}

void check(herr_t status, const std::string& what) {
    if (status >= 0) return;
    const std::string cause = last_error_description();
    throw Error(cause.empty() ? what : what + ": " + cause);
}

Handle checked(hid_t id, Handle::Closer closer, const std::string& what) {
    if (id < 0) check(-1, what);
    return Handle(id, closer);
}

Handle checked_group(hid_t id, const std::string& what) { return checked(id, H5Gclose, what); }
Handle checked_dataset(hid_t id, const std::string& what) { return checked(id, H5Dclose, what); }
Handle checked_space(hid_t id, const std::string& what) { return checked(id, H5Sclose, what); }
Handle checked_type(hid_t id, const std::string& what) { return checked(id, H5Tclose, what); }
Handle checked_plist(hid_t id, const std::string& what) { return checked(id, H5Pclose, what); }
Handle checked_attribute(hid_t id, const std::string& what) { return checked(id, H5Aclose, what); }

bool path_exists(hid_t location, const std::string& path) {
    // H5Lexists fails (rather than answering false) when an intermediate group is missing,
    // so test one component at a time.
    std::string prefix;
    std::istringstream parts(path);
    std::string part;
    while (std::getline(parts, part, '/')) {
        if (part.empty()) continue;
        prefix += (prefix.empty() ? "" : "/") + part;
        if (H5Lexists(location, prefix.c_str(), H5P_DEFAULT) <= 0) return false;
    }
    return true;
}

Handle create_group(hid_t location, const std::string& name) {
    return checked_group(H5Gcreate2(location, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                         "cannot create group '" + name + "'");
}

Handle open_group(hid_t location, const std::string& path) {
    return checked_group(H5Gopen2(location, path.c_str(), H5P_DEFAULT), "cannot open group '" + path + "'");
}

Handle open_dataset(hid_t location, const std::string& path) {
    return checked_dataset(H5Dopen2(location, path.c_str(), H5P_DEFAULT),
                           "cannot open dataset '" + path + "'");
}

Handle string_type(std::size_t length) {
    Handle type = checked_type(H5Tcopy(H5T_C_S1), "cannot copy the string type");
    check(H5Tset_size(type.get(), length < 1 ? 1 : length), "cannot size a string type");
    check(H5Tset_strpad(type.get(), H5T_STR_NULLTERM), "cannot set string padding");
    check(H5Tset_cset(type.get(), H5T_CSET_UTF8), "cannot set string character set");
    return type;
}

namespace {

void write_attribute_raw(hid_t object, const std::string& name, hid_t file_type, hid_t memory_type,
                         const std::vector<hsize_t>& dims, const void* data) {
    if (H5Aexists(object, name.c_str()) > 0) check(H5Adelete(object, name.c_str()), "cannot replace attribute '" + name + "'");
    Handle space = dims.empty() ? checked_space(H5Screate(H5S_SCALAR), "cannot create a scalar space")
                                : checked_space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr),
                                                "cannot create an attribute space");
    Handle attribute = checked_attribute(H5Acreate2(object, name.c_str(), file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT),
                                         "cannot create attribute '" + name + "'");
    check(H5Awrite(attribute.get(), memory_type, data), "cannot write attribute '" + name + "'");
}

Handle open_attribute(hid_t object, const std::string& name) {
    return checked_attribute(H5Aopen(object, name.c_str(), H5P_DEFAULT), "cannot open attribute '" + name + "'");
}

hssize_t attribute_size(hid_t attribute, const std::string& name) {
    Handle space = checked_space(H5Aget_space(attribute), "cannot read the shape of attribute '" + name + "'");
    return H5Sget_simple_extent_npoints(space.get());
}

}  // namespace

void write_attribute(hid_t object, const std::string& name, const std::vector<int>& values) {
    write_attribute_raw(object, name, H5T_STD_I32LE, H5T_NATIVE_INT, {values.size()}, values.data());
}

void write_attribute(hid_t object, const std::string& name, std::int64_t value) {
    write_attribute_raw(object, name, H5T_STD_I64LE, H5T_NATIVE_INT64, {}, &value);
}

void write_attribute(hid_t object, const std::string& name, double value) {
    write_attribute_raw(object, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {}, &value);
}

void write_attribute(hid_t object, const std::string& name, const std::string& value) {
    Handle type = string_type(value.size() + 1);
    write_attribute_raw(object, name, type.get(), type.get(), {}, value.c_str());
}

void write_attribute(hid_t object, const std::string& name, const std::vector<std::string>& values) {
    std::size_t width = 1;
    for (const auto& value : values) width = std::max(width, value.size() + 1);
    std::vector<char> packed(width * values.size(), '\0');
    for (std::size_t i = 0; i < values.size(); ++i) values[i].copy(packed.data() + i * width, values[i].size());
    Handle type = string_type(width);
    write_attribute_raw(object, name, type.get(), type.get(), {values.size()}, packed.data());
}

bool has_attribute(hid_t object, const std::string& name) { return H5Aexists(object, name.c_str()) > 0; }

namespace {

herr_t collect_attribute_name(hid_t, const char* name, const H5A_info_t*, void* client) {
    static_cast<std::vector<std::string>*>(client)->emplace_back(name);
    return 0;
}

herr_t collect_link_name(hid_t, const char* name, const H5L_info_t*, void* client) {
    static_cast<std::vector<std::string>*>(client)->emplace_back(name);
    return 0;
}

}  // namespace

std::vector<std::string> attribute_names(hid_t object) {
    std::vector<std::string> names;
    hsize_t position = 0;
    check(H5Aiterate2(object, H5_INDEX_NAME, H5_ITER_INC, &position, collect_attribute_name, &names),
          "cannot list attributes");
    return names;
}

bool attribute_is_integer(hid_t object, const std::string& name) {
    Handle attribute = open_attribute(object, name);
    Handle type = checked_type(H5Aget_type(attribute.get()), "cannot read the type of attribute '" + name + "'");
    return H5Tget_class(type.get()) == H5T_INTEGER;
}

std::vector<int> read_int_attribute(hid_t object, const std::string& name) {
    Handle attribute = open_attribute(object, name);
    std::vector<int> values(static_cast<std::size_t>(attribute_size(attribute.get(), name)));
    check(H5Aread(attribute.get(), H5T_NATIVE_INT, values.data()), "cannot read attribute '" + name + "'");
    return values;
}

std::int64_t read_int64_attribute(hid_t object, const std::string& name) {
    Handle attribute = open_attribute(object, name);
    if (attribute_size(attribute.get(), name) != 1) throw Error("attribute '" + name + "' is not a scalar");
    std::int64_t value = 0;
    check(H5Aread(attribute.get(), H5T_NATIVE_INT64, &value), "cannot read attribute '" + name + "'");
    return value;
}

double read_double_attribute(hid_t object, const std::string& name) {
    Handle attribute = open_attribute(object, name);
    if (attribute_size(attribute.get(), name) != 1) throw Error("attribute '" + name + "' is not a scalar");
    double value = 0.0;
    check(H5Aread(attribute.get(), H5T_NATIVE_DOUBLE, &value), "cannot read attribute '" + name + "'");
    return value;
}

namespace {

/// The buffers of a variable-length string read, freed on every path (a read that fails part
/// way may already have allocated some).
struct VariableStrings {
    explicit VariableStrings(std::size_t count) : pointers(count, nullptr) {}
    ~VariableStrings() {
        for (char* pointer : pointers) H5free_memory(pointer);
    }
    VariableStrings(const VariableStrings&) = delete;
    VariableStrings& operator=(const VariableStrings&) = delete;
    std::vector<char*> pointers;
};

/// Reads @p count strings stored with file type @p stored_type through @p read.
template <class ReadFunction>
std::vector<std::string> read_strings(hid_t stored_type, std::size_t count, const std::string& what,
                                      ReadFunction read) {
    if (H5Tget_class(stored_type) != H5T_STRING) throw Error(what + " is not a string");
    std::vector<std::string> values;
    if (H5Tis_variable_str(stored_type) > 0) {
        Handle memory_type = checked_type(H5Tcopy(H5T_C_S1), "cannot copy the string type");
        check(H5Tset_size(memory_type.get(), H5T_VARIABLE), "cannot make a variable string type");
        VariableStrings strings(count);
        check(read(memory_type.get(), strings.pointers.data()), "cannot read " + what);
        for (const char* pointer : strings.pointers) values.emplace_back(pointer != nullptr ? pointer : "");
        return values;
    }
    const std::size_t width = H5Tget_size(stored_type);
    Handle memory_type = checked_type(H5Tcopy(stored_type), "cannot copy a string type");
    std::vector<char> packed(width * count + 1, '\0');
    check(read(memory_type.get(), packed.data()), "cannot read " + what);
    for (std::size_t i = 0; i < count; ++i) {
        const char* start = packed.data() + i * width;
        std::size_t length = 0;
        while (length < width && start[length] != '\0') ++length;
        values.emplace_back(start, length);
    }
    return values;
}

}  // namespace

std::vector<std::string> read_string_attribute(hid_t object, const std::string& name) {
    Handle attribute = open_attribute(object, name);
    Handle type = checked_type(H5Aget_type(attribute.get()), "cannot read the type of attribute '" + name + "'");
    const auto count = static_cast<std::size_t>(attribute_size(attribute.get(), name));
    return read_strings(type.get(), count, "attribute '" + name + "'",
                        [&](hid_t memory_type, void* buffer) { return H5Aread(attribute.get(), memory_type, buffer); });
}

void write_double_dataset(hid_t location, const std::string& name, const std::vector<hsize_t>& dims,
                          const double* data) {
    Handle space = checked_space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr),
                                 "cannot create the space of '" + name + "'");
    Handle dataset = checked_dataset(H5Dcreate2(location, name.c_str(), H5T_IEEE_F64LE, space.get(), H5P_DEFAULT,
                                                H5P_DEFAULT, H5P_DEFAULT),
                                     "cannot create dataset '" + name + "'");
    check(H5Dwrite(dataset.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data),
          "cannot write dataset '" + name + "'");
}

void write_string_dataset(hid_t location, const std::string& name, const std::string& text) {
    Handle type = string_type(text.size() + 1);
    Handle space = checked_space(H5Screate(H5S_SCALAR), "cannot create a scalar space");
    Handle dataset = checked_dataset(H5Dcreate2(location, name.c_str(), type.get(), space.get(), H5P_DEFAULT,
                                                H5P_DEFAULT, H5P_DEFAULT),
                                     "cannot create dataset '" + name + "'");
    check(H5Dwrite(dataset.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, text.c_str()),
          "cannot write dataset '" + name + "'");
}

std::vector<hsize_t> dataset_dims(hid_t dataset) {
    Handle space = checked_space(H5Dget_space(dataset), "cannot read a dataset's shape");
    const int rank = H5Sget_simple_extent_ndims(space.get());
    if (rank < 0) check(-1, "cannot read a dataset's rank");
    std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
    if (rank > 0) check(H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr), "cannot read a dataset's shape");
    return dims;
}

std::uint64_t stored_element_count(hid_t dataset, std::size_t element_size, const std::string& what) {
    std::uint64_t count = 1;
    for (hsize_t extent : dataset_dims(dataset)) {
        if (extent != 0 && count > std::numeric_limits<std::uint64_t>::max() / element_size / extent)
            throw Error(what + " declares more elements than any file can hold");
        count *= extent;
    }
    Handle creation(H5Dget_create_plist(dataset), H5Pclose);
    if (creation.get() < 0) check(-1, "cannot read the properties of " + what);
    const int filters = H5Pget_nfilters(creation.get());
    if (filters < 0) check(-1, "cannot read the filters of " + what);
    // Uncompressed data takes its full size on disk; mesotherm writes every element.
    if (filters == 0 && H5Dget_storage_size(dataset) < count * element_size)
        throw Error(what + " declares " + std::to_string(count) + " elements but stores only " +
                    std::to_string(H5Dget_storage_size(dataset)) + " bytes (a damaged or unfinished file)");
    return count;
}

void require_storage_within_file(hid_t dataset, const std::string& what) {
    Handle file(H5Iget_file_id(dataset), H5Fclose);
    if (file.get() < 0) check(-1, "cannot find the file of " + what);
    hsize_t file_size = 0;
    check(H5Fget_filesize(file.get(), &file_size), "cannot read the size of the file of " + what);
    const hsize_t storage = H5Dget_storage_size(dataset);
    if (storage > file_size)
        throw Error(what + " claims " + std::to_string(storage) + " bytes of storage in a file of " +
                    std::to_string(file_size) + " bytes (a damaged file)");
}

std::vector<double> read_doubles(hid_t dataset, std::size_t expected, const std::string& what) {
    const std::uint64_t count = stored_element_count(dataset, sizeof(double), what);
    require_storage_within_file(dataset, what);
    if (count != expected)
        throw Error(what + " holds " + std::to_string(count) + " values, expected " + std::to_string(expected));
    std::vector<double> values(static_cast<std::size_t>(count));
    if (count > 0)
        check(H5Dread(dataset, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()),
              "cannot read a dataset");
    return values;
}

std::string read_string_dataset(hid_t dataset) {
    require_storage_within_file(dataset, "a text dataset");
    Handle type = checked_type(H5Dget_type(dataset), "cannot read a dataset's type");
    const auto strings = read_strings(type.get(), 1, "a text dataset", [&](hid_t memory_type, void* buffer) {
        return H5Dread(dataset, memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, buffer);
    });
    return strings.front();
}

std::vector<std::string> child_names(hid_t group) {
    std::vector<std::string> names;
    hsize_t position = 0;
    check(H5Literate(group, H5_INDEX_NAME, H5_ITER_INC, &position, collect_link_name, &names),
          "cannot list a group");
    return names;
}

}  // namespace mesotherm::hdf5
