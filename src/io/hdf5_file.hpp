#pragma once
// A small RAII wrapper over the HDF5 C API for result files: groups, numeric datasets
// (1-D/2-D double and int, chunked + gzip for anything but tiny ones), string datasets,
// attributes, and tables stored as compound datasets (structured arrays in h5py). See
// doc/results-io.md for the conventions. hdf5.h stays out of this header (pimpl).
//
// Errors throw Hdf5Error (a std::runtime_error) with the one-line message
// "FILE: what failed (object path): HDF5's innermost reason". HDF5's own automatic
// error printing is switched off process-wide on first use (H5Eset_auto2).
// Not thread-safe (Debian's HDF5 is not built thread-safe).
//
// Parallel output (doc/distributed.md) is two steps: one process create()s the file and
// reserve_dataset()s the large arrays; then every rank of a communicator open_parallel()s it
// (HDF5's MPI-IO driver) and write_rows() its block of rows of each.
#include <mpi.h>

#include <concepts>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include <Eigen/Core>

namespace madcones::io {

class Hdf5Error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

using RowMatrixXd = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using RowMatrixXi = Eigen::Matrix<int, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// One column of a table (write_table): all columns of a table have the same length.
struct Column {
    std::string name;
    std::variant<std::vector<double>, std::vector<int>> values;
};

enum class Hdf5Element { float64, int32 };

class Hdf5File {
public:
    // Writes a new file. It is built under a hidden temporary name in the same directory
    // and renamed to `path` (replacing any existing file) by close() -- or by the
    // destructor, unless the destructor runs because an exception is propagating, in
    // which case the temporary is deleted: the file appears complete or not at all.
    static Hdf5File create(const std::filesystem::path& path);
    // Opens an existing file read-only.
    static Hdf5File open_read(const std::filesystem::path& path);
    // Collective over `comm`: opens an existing file (complete, e.g. a create()d one after
    // close()) with the MPI-IO driver, for write_rows() into datasets it already has. Nothing
    // else can be created or written; close() (collective) moves nothing.
    static Hdf5File open_parallel(const std::filesystem::path& path, MPI_Comm comm);

    Hdf5File(Hdf5File&&) noexcept;
    Hdf5File& operator=(Hdf5File&&) noexcept;
    ~Hdf5File();

    // Flushes and closes (and for create(), moves the file into place); reports failures.
    // Afterwards the object is empty and every other call throws.
    void close();
    const std::filesystem::path& path() const;  // the requested (final) path

    // ---- structure ----
    // Object paths are absolute ("/results/u") or relative to the root ("results/u").
    void create_group(const std::string& path);  // creates intermediate groups; ok if it exists
    // Copies `source_object` of another open file (a group with everything below it, or a
    // dataset; attributes included) to `destination` here, which must not exist yet
    // (intermediate groups are created). H5Ocopy, so nothing is decoded and re-encoded.
    void copy_from(const Hdf5File& source, const std::string& source_object, const std::string& destination);
    bool exists(const std::string& path) const;  // false (no throw) if any component is missing
    bool is_group(const std::string& path) const;
    bool is_dataset(const std::string& path) const;
    std::vector<std::string> list(const std::string& group_path) const;  // member names, sorted

    // ---- numeric datasets ----
    // Intermediate groups are created. Shape is given by the C++ type: Eigen vectors and
    // std::vector give 1-D datasets, Eigen matrices 2-D (rows x cols, row (i) is [i, :] in
    // h5py whatever Eigen's storage order). double -> 64-bit IEEE float, int -> 32-bit int.
    // More than kCompressAbove elements: chunked, shuffle + gzip level 4.
    static constexpr std::size_t kCompressAbove = 16;
    void write_dataset(const std::string& path, std::span<const double> data, const std::vector<std::size_t>& shape);
    void write_dataset(const std::string& path, std::span<const int> data, const std::vector<std::size_t>& shape);
    void write_dataset(const std::string& path, const std::vector<double>& values) {
        write_dataset(path, std::span<const double>(values), {values.size()});
    }
    void write_dataset(const std::string& path, const std::vector<int>& values) {
        write_dataset(path, std::span<const int>(values), {values.size()});
    }
    template <class Derived>
    void write_dataset(const std::string& path, const Eigen::DenseBase<Derived>& value);

    // A dataset of `shape` as write_dataset would make it (same chunks and compression), its
    // values left to write_rows() from a parallel open; unwritten values read as 0.
    void reserve_dataset(const std::string& path, Hdf5Element element, const std::vector<std::size_t>& shape);
    // Collective over the open_parallel() communicator, every rank calling for the same
    // datasets in the same order: writes rows first_row .. first_row + k − 1 (all columns)
    // from `rows`, k whole rows; a rank with no rows passes an empty span.
    void write_rows(const std::string& path, std::size_t first_row, std::span<const double> rows);
    void write_rows(const std::string& path, std::size_t first_row, std::span<const int> rows);

    std::vector<std::size_t> dataset_shape(const std::string& path) const;
    bool is_compressed(const std::string& path) const;  // gzip filter present
    // Reading checks the rank; double reads accept integer datasets (converted), int
    // reads require an integer dataset.
    Eigen::VectorXd read_vector(const std::string& path) const;
    Eigen::VectorXi read_vector_int(const std::string& path) const;
    RowMatrixXd read_matrix(const std::string& path) const;
    RowMatrixXi read_matrix_int(const std::string& path) const;

    // ---- string datasets (variable-length UTF-8) ----
    void write_string(const std::string& path, const std::string& value);                // scalar
    void write_strings(const std::string& path, const std::vector<std::string>& values);  // 1-D
    std::string read_string(const std::string& path) const;
    std::vector<std::string> read_strings(const std::string& path) const;

    // ---- attributes on a group or dataset (an existing attribute is replaced) ----
    void set_attribute(const std::string& object, const std::string& name, const std::string& value);  // vlen UTF-8
    void set_attribute(const std::string& object, const std::string& name, const char* value) {
        set_attribute(object, name, std::string(value));
    }
    void set_attribute(const std::string& object, const std::string& name, double value);
    void set_attribute(const std::string& object, const std::string& name, std::int64_t value);
    template <std::integral T>
        requires(!std::same_as<T, bool> && !std::same_as<T, std::int64_t>)
    void set_attribute(const std::string& object, const std::string& name, T value) {
        set_attribute(object, name, static_cast<std::int64_t>(value));
    }
    void set_attribute(const std::string& object, const std::string& name, bool value) = delete;  // say 0/1
    void set_attribute(const std::string& object, const std::string& name, const std::vector<double>& value);

    bool has_attribute(const std::string& object, const std::string& name) const;
    std::vector<std::string> attribute_names(const std::string& object) const;  // sorted
    std::string read_string_attribute(const std::string& object, const std::string& name) const;  // vlen or fixed
    double read_double_attribute(const std::string& object, const std::string& name) const;        // float or int
    std::int64_t read_int_attribute(const std::string& object, const std::string& name) const;     // int only
    std::vector<double> read_doubles_attribute(const std::string& object, const std::string& name) const;

    // ---- tables: a 1-D compound dataset, one field per column (in order) ----
    // Column names must be non-empty and distinct; all columns the same length.
    void write_table(const std::string& path, const std::vector<Column>& columns);
    std::vector<std::string> table_columns(const std::string& path) const;  // field names, in order
    std::vector<double> read_table_column(const std::string& path, const std::string& column) const;  // float or int
    std::vector<int> read_table_column_int(const std::string& path, const std::string& column) const;
    std::vector<Column> read_table(const std::string& path) const;  // integer fields -> int, others -> double

private:
    struct Impl;
    explicit Hdf5File(std::unique_ptr<Impl> impl);
    Impl& impl() const;
    std::unique_ptr<Impl> impl_;
};

template <class Derived>
void Hdf5File::write_dataset(const std::string& path, const Eigen::DenseBase<Derived>& value) {
    using Scalar = typename Derived::Scalar;
    static_assert(std::is_same_v<Scalar, double> || std::is_same_v<Scalar, int>,
                  "Hdf5File::write_dataset: only double and int Eigen objects");
    if constexpr (Derived::IsVectorAtCompileTime) {
        const Eigen::Matrix<Scalar, Eigen::Dynamic, 1> plain = value.derived().reshaped();
        write_dataset(path, std::span<const Scalar>(plain.data(), static_cast<std::size_t>(plain.size())),
                      {static_cast<std::size_t>(plain.size())});
    } else {
        const std::vector<std::size_t> shape{static_cast<std::size_t>(value.rows()),
                                             static_cast<std::size_t>(value.cols())};
        if constexpr (std::is_base_of_v<Eigen::PlainObjectBase<Derived>, Derived> && Derived::IsRowMajor) {
            write_dataset(path, std::span<const Scalar>(value.derived().data(), static_cast<std::size_t>(value.size())),
                          shape);
        } else {
            const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> plain = value;
            write_dataset(path, std::span<const Scalar>(plain.data(), static_cast<std::size_t>(plain.size())), shape);
        }
    }
}

}  // namespace madcones::io
