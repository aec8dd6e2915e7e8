#pragma once
/// @file hdf5_handle.hpp
/// @brief Internal: RAII ownership of HDF5 identifiers and the few typed helpers the H5MD
/// writer, reader and checkpoint share. Not installed; only src/io uses it.
///
/// Every helper throws mesotherm::Error whose message names what was being done and the
/// innermost HDF5 error description, so callers only add the file name.

#include <hdf5.h>

#include <cstdint>
#include <string>
#include <vector>

namespace mesotherm::hdf5 {

/// Owns one HDF5 identifier and closes it with the matching H5*close function.
class Handle {
public:
    using Closer = herr_t (*)(hid_t);

    /// An empty handle (owns nothing).
    Handle() = default;
    /// Takes ownership of @p id (which must be valid) to be released by @p closer.
    Handle(hid_t id, Closer closer) : id_(id), closer_(closer) {}
    Handle(const Handle&) = delete;
    Handle& operator=(const Handle&) = delete;
    /// Moves ownership; @p other becomes empty.
    Handle(Handle&& other) noexcept : id_(other.id_), closer_(other.closer_) { other.id_ = H5I_INVALID_HID; }
    /// Releases the current id, then takes @p other's.
    Handle& operator=(Handle&& other) noexcept;
    ~Handle() { reset(); }

    /// The raw identifier for HDF5 calls.
    hid_t get() const { return id_; }
    /// True when an identifier is owned.
    bool valid() const { return id_ >= 0; }
    /// Closes the identifier now; returns false when HDF5 reported a failure.
    bool reset() noexcept;

private:
    hid_t id_ = H5I_INVALID_HID;
    Closer closer_ = nullptr;
};

/// Silences HDF5's automatic error printing to stderr for its lifetime (mesotherm reports
/// errors as exceptions instead) and restores the previous handler afterwards.
class QuietErrors {
public:
    QuietErrors();
    ~QuietErrors();
    QuietErrors(const QuietErrors&) = delete;
    QuietErrors& operator=(const QuietErrors&) = delete;

private:
    H5E_auto2_t previous_function_ = nullptr;
    void* previous_data_ = nullptr;
};

/// Bytes kept free beyond each write so that closing a file (which flushes HDF5's metadata
/// cache) always finds room.
inline constexpr std::uint64_t close_reserve_bytes = 256 * 1024;

/// Throws mesotherm::Error("No space left on device: ...") when the file system holding
/// @p path has less than @p bytes + close_reserve_bytes free. Called before HDF5 writes:
/// HDF5 1.10 cannot close a file whose flush failed (H5Fclose fails, its identifier stays
/// behind and the library crashes or loops at exit), so a full disk must be found first.
void require_free_space(const std::string& path, std::uint64_t bytes);

/// The innermost description on the current HDF5 error stack ("" when empty).
std::string last_error_description();

/// Throws mesotherm::Error("<what>: <HDF5 description>") when @p status is negative.
void check(herr_t status, const std::string& what);
/// Wraps @p id in a Handle, throwing like check() when @p id is invalid.
Handle checked(hid_t id, Handle::Closer closer, const std::string& what);

/// Shorthands for the common identifier kinds.
Handle checked_group(hid_t id, const std::string& what);
Handle checked_dataset(hid_t id, const std::string& what);
Handle checked_space(hid_t id, const std::string& what);
Handle checked_type(hid_t id, const std::string& what);
Handle checked_plist(hid_t id, const std::string& what);
Handle checked_attribute(hid_t id, const std::string& what);

/// True when every component of slash-separated @p path below @p location exists.
bool path_exists(hid_t location, const std::string& path);
/// Creates group @p name below @p location.
Handle create_group(hid_t location, const std::string& name);
/// Opens existing group @p path below @p location.
Handle open_group(hid_t location, const std::string& path);
/// Opens existing dataset @p path below @p location.
Handle open_dataset(hid_t location, const std::string& path);

/// A fixed-length, null-terminated UTF-8 string type of @p length bytes (at least 1).
Handle string_type(std::size_t length);

// Attributes on any object; an existing attribute of the same name is replaced.
void write_attribute(hid_t object, const std::string& name, const std::vector<int>& values);
void write_attribute(hid_t object, const std::string& name, std::int64_t value);
void write_attribute(hid_t object, const std::string& name, double value);
void write_attribute(hid_t object, const std::string& name, const std::string& value);
void write_attribute(hid_t object, const std::string& name, const std::vector<std::string>& values);

/// True when @p object carries attribute @p name.
bool has_attribute(hid_t object, const std::string& name);
/// Names of every attribute of @p object, in creation (or name) order.
std::vector<std::string> attribute_names(hid_t object);
/// True when attribute @p name of @p object has an integer type.
bool attribute_is_integer(hid_t object, const std::string& name);
std::vector<int> read_int_attribute(hid_t object, const std::string& name);
std::int64_t read_int64_attribute(hid_t object, const std::string& name);
double read_double_attribute(hid_t object, const std::string& name);
/// Reads a string or string-array attribute (fixed or variable length).
std::vector<std::string> read_string_attribute(hid_t object, const std::string& name);

/// Writes a contiguous double dataset of shape @p dims (row-major) holding @p data.
void write_double_dataset(hid_t location, const std::string& name,
                          const std::vector<hsize_t>& dims, const double* data);
/// Writes a scalar string dataset holding @p text.
void write_string_dataset(hid_t location, const std::string& name, const std::string& text);
/// Current dimensions of dataset @p dataset.
std::vector<hsize_t> dataset_dims(hid_t dataset);
/// Number of elements of dataset @p dataset; throws mesotherm::Error when the product of its
/// dimensions overflows or its unfiltered storage holds fewer bytes than @p element_size times
/// that (a damaged file claiming a huge dataset must not make the reader allocate it).
std::uint64_t stored_element_count(hid_t dataset, std::size_t element_size, const std::string& what);
/// Throws mesotherm::Error when dataset @p dataset claims more bytes of storage than its whole
/// file holds: libhdf5 allocates what a damaged chunk index claims before it finds the file too
/// short (a 160 kB file claiming a 2.3 GB chunk, tests/data/h5md/damaged-chunk-size.h5).
void require_storage_within_file(hid_t dataset, const std::string& what);
/// Reads a whole double dataset, which must hold @p expected values (checked before
/// anything is allocated); @p what names it in the error.
std::vector<double> read_doubles(hid_t dataset, std::size_t expected, const std::string& what);
/// Reads a scalar string dataset (fixed or variable length).
std::string read_string_dataset(hid_t dataset);

/// Names of the links directly below group @p group, in name order.
std::vector<std::string> child_names(hid_t group);

}  // namespace mesotherm::hdf5
