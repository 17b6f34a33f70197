#include "io/hdf5_file.hpp"

#include <algorithm>
#include <atomic>
#include <cstring>
#include <exception>
#include <mutex>
#include <numeric>
#include <system_error>
#include <utility>

#include <hdf5.h>
#include <unistd.h>

namespace madcones::io {

namespace {

// ---------------------------------------------------------------------------------------
// Handles and errors

// Owns one hid_t and closes it with the matching H5?close.
class Handle {
public:
    Handle() = default;
    Handle(hid_t id, herr_t (*closer)(hid_t)) : id_(id), closer_(closer) {}
    Handle(Handle&& other) noexcept : id_(std::exchange(other.id_, -1)), closer_(other.closer_) {}
    Handle& operator=(Handle&& other) noexcept {
        if (this != &other) {
            reset();
            id_ = std::exchange(other.id_, -1);
            closer_ = other.closer_;
        }
        return *this;
    }
    Handle(const Handle&) = delete;
    Handle& operator=(const Handle&) = delete;
    ~Handle() { reset(); }
    void reset() {
        if (id_ >= 0 && closer_) closer_(id_);
        id_ = -1;
    }
    hid_t get() const { return id_; }
    hid_t release() { return std::exchange(id_, -1); }

private:
    hid_t id_ = -1;
    herr_t (*closer_)(hid_t) = nullptr;
};

void silence_hdf5_errors() {
    static std::once_flag once;
    std::call_once(once, [] {
        H5open();
        H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    });
}

// The innermost entry of HDF5's error stack (the actual reason), then clears the stack.
// For system errors only the strerror text is kept ("Permission denied").
std::string hdf5_reason() {
    std::string reason;
    H5Ewalk2(
        H5E_DEFAULT, H5E_WALK_UPWARD,
        [](unsigned n, const H5E_error2_t* error, void* data) -> herr_t {
            if (n == 0 && error->desc) *static_cast<std::string*>(data) = error->desc;
            return 0;
        },
        &reason);
    H5Eclear2(H5E_DEFAULT);
    const std::string marker = "error message = '";
    if (const auto start = reason.find(marker); start != std::string::npos) {
        const auto end = reason.find('\'', start + marker.size());
        if (end != std::string::npos) reason = reason.substr(start + marker.size(), end - start - marker.size());
    }
    return reason;
}

std::string normalize(const std::string& path) {
    std::string p = path.empty() || path.front() != '/' ? "/" + path : path;
    while (p.size() > 1 && p.back() == '/') p.pop_back();
    return p;
}

std::vector<std::string> components(const std::string& normalized) {
    std::vector<std::string> parts;
    std::size_t start = 1;
    while (start < normalized.size()) {
        const std::size_t end = std::min(normalized.find('/', start), normalized.size());
        if (end > start) parts.push_back(normalized.substr(start, end - start));
        start = end + 1;
    }
    return parts;
}

std::size_t product(const std::vector<std::size_t>& shape) {
    return std::accumulate(shape.begin(), shape.end(), std::size_t{1}, std::multiplies<>());
}

std::string shape_text(const std::vector<std::size_t>& shape) {
    std::string s = "(";
    for (std::size_t i = 0; i < shape.size(); ++i) s += (i ? ", " : "") + std::to_string(shape[i]);
    return s + (shape.size() == 1 ? ",)" : ")");
}

constexpr std::size_t kChunkBytes = 256 * 1024;  // target chunk size
constexpr unsigned kGzipLevel = 4;

}  // namespace

// ---------------------------------------------------------------------------------------
// Impl

struct Hdf5File::Impl {
    std::filesystem::path path;       // as requested
    std::filesystem::path temporary;  // create(): where the file is built; empty otherwise
    bool parallel_rows = false;       // open_parallel(): only write_rows may change it
    Handle file;
    int uncaught_at_creation = 0;

    [[noreturn]] void fail(const std::string& what, const std::string& object = {}) const {
        const std::string reason = hdf5_reason();
        std::string message = path.string() + ": " + what;
        if (!object.empty()) message += " (" + object + ")";
        if (!reason.empty()) message += ": " + reason;
        throw Hdf5Error(message);
    }
    [[noreturn]] void fail_plain(const std::string& what, const std::string& object = {}) const {
        H5Eclear2(H5E_DEFAULT);
        std::string message = path.string() + ": " + what;
        if (!object.empty()) message += " (" + object + ")";
        throw Hdf5Error(message);
    }
    Handle check(hid_t id, herr_t (*closer)(hid_t), const std::string& what, const std::string& object = {}) const {
        if (id < 0) fail(what, object);
        return Handle(id, closer);
    }
    void check(herr_t status, const std::string& what, const std::string& object = {}) const {
        if (status < 0) fail(what, object);
    }

    hid_t id() const { return file.get(); }

    // Objects and attributes are created only in a file made by create(): a file opened for
    // reading is not writable, and one opened for parallel row writes has its layout fixed.
    void require_creatable(const std::string& what, const std::string& where) const {
        if (parallel_rows) fail_plain("file is open for parallel row writes only, cannot " + what, where);
        if (temporary.empty()) fail_plain("file is open read-only, cannot " + what, where);
    }

    void check_no_nul(const std::string& value, const std::string& where) const {
        if (value.find('\0') != std::string::npos) fail_plain("string contains a NUL character", where);
    }

    // Link creation: intermediate groups, UTF-8 names.
    Handle link_plist() const {
        Handle lcpl = check(H5Pcreate(H5P_LINK_CREATE), H5Pclose, "cannot create a property list");
        check(H5Pset_create_intermediate_group(lcpl.get(), 1), "cannot set a property");
        check(H5Pset_char_encoding(lcpl.get(), H5T_CSET_UTF8), "cannot set a property");
        return lcpl;
    }

    bool exists(const std::string& object) const {
        const std::string p = normalize(object);
        if (p == "/") return true;
        std::string prefix;
        for (const std::string& part : components(p)) {
            prefix += "/" + part;
            if (H5Lexists(id(), prefix.c_str(), H5P_DEFAULT) <= 0) {
                H5Eclear2(H5E_DEFAULT);
                return false;
            }
        }
        const htri_t ok = H5Oexists_by_name(id(), p.c_str(), H5P_DEFAULT);
        H5Eclear2(H5E_DEFAULT);
        return ok > 0;
    }

    H5I_type_t type_of(const std::string& object) const {
        if (!exists(object)) return H5I_BADID;
        const std::string p = normalize(object);
        Handle o = check(H5Oopen(id(), p.c_str(), H5P_DEFAULT), H5Oclose, "cannot open object", p);
        return H5Iget_type(o.get());
    }

    Handle open_object(const std::string& object) const {
        const std::string p = normalize(object);
        if (!exists(p)) fail_plain("no such object", p);
        return check(H5Oopen(id(), p.c_str(), H5P_DEFAULT), H5Oclose, "cannot open object", p);
    }
    Handle open_dataset(const std::string& object) const {
        const std::string p = normalize(object);
        if (!exists(p)) fail_plain("no such dataset", p);
        if (type_of(p) != H5I_DATASET) fail_plain("not a dataset", p);
        return check(H5Dopen2(id(), p.c_str(), H5P_DEFAULT), H5Dclose, "cannot open dataset", p);
    }

    // Chunked + shuffle + gzip for datasets of more than kCompressAbove values.
    Handle dataset_plist(const std::vector<hsize_t>& dims, std::size_t element_bytes, std::size_t values) const {
        Handle dcpl = check(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, "cannot create a property list");
        std::size_t count = 1;
        for (hsize_t d : dims) count *= d;
        if (values > Hdf5File::kCompressAbove && count > 0 && H5Zfilter_avail(H5Z_FILTER_DEFLATE) > 0) {
            std::vector<hsize_t> chunk = dims;
            const std::size_t inner_bytes = element_bytes * (count / dims[0]);
            chunk[0] = std::clamp<hsize_t>(kChunkBytes / std::max<std::size_t>(inner_bytes, 1), 1, dims[0]);
            check(H5Pset_chunk(dcpl.get(), static_cast<int>(chunk.size()), chunk.data()), "cannot set chunking");
            check(H5Pset_shuffle(dcpl.get()), "cannot set the shuffle filter");
            check(H5Pset_deflate(dcpl.get(), kGzipLevel), "cannot set the gzip filter");
        }
        return dcpl;
    }

    // A new dataset of `shape` (chunked and compressed as dataset_plist decides), unwritten.
    Handle create_numeric(const std::string& p, const std::vector<std::size_t>& shape, hid_t file_type,
                          std::size_t element_bytes) const {
        require_creatable("write dataset", p);
        if (shape.empty() || shape.size() > 32) fail_plain("dataset rank must be 1 to 32", p);
        const std::vector<hsize_t> dims(shape.begin(), shape.end());
        Handle space = check(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose,
                             "cannot create dataspace", p);
        Handle lcpl = link_plist();
        Handle dcpl = dataset_plist(dims, element_bytes, product(shape));
        return check(H5Dcreate2(id(), p.c_str(), file_type, space.get(), lcpl.get(), dcpl.get(), H5P_DEFAULT), H5Dclose,
                     "cannot create dataset", p);
    }

    void write_numeric(const std::string& object, const void* data, std::size_t size,
                       const std::vector<std::size_t>& shape, hid_t file_type, hid_t memory_type,
                       std::size_t element_bytes) const {
        const std::string p = normalize(object);
        require_creatable("write dataset", p);
        if (product(shape) != size)
            fail_plain(std::to_string(size) + " values do not fill shape " + shape_text(shape), p);
        Handle dset = create_numeric(p, shape, file_type, element_bytes);
        if (size > 0)
            check(H5Dwrite(dset.get(), memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "cannot write dataset", p);
    }

    // Collective (open_parallel): rows first_row .. first_row + count − 1 of a dataset, all its
    // columns, from `data` (count × the row's values); count 0 takes part without writing.
    void write_rows(const std::string& object, std::size_t first_row, const void* data, std::size_t size,
                    hid_t memory_type, bool integer) const {
        const std::string p = normalize(object);
        if (!parallel_rows) fail_plain("write_rows needs a file opened by open_parallel", p);
        Handle dset = open_dataset(p);
        Handle type = check(H5Dget_type(dset.get()), H5Tclose, "cannot get datatype", p);
        if ((H5Tget_class(type.get()) == H5T_INTEGER) != integer)
            fail_plain(std::string("dataset does not hold ") + (integer ? "integers" : "floating-point values"), p);
        const std::vector<std::size_t> shape = shape_of(dset.get(), p);
        const std::size_t width = shape.empty() ? 1 : product(shape) / std::max<std::size_t>(shape[0], 1);
        if (shape.empty() || size % std::max<std::size_t>(width, 1) != 0)
            fail_plain(std::to_string(size) + " values are not whole rows of shape " + shape_text(shape), p);
        const std::size_t count = width ? size / width : 0;
        if (first_row + count > shape[0])
            fail_plain("rows " + std::to_string(first_row) + " .. " + std::to_string(first_row + count) +
                           " do not fit shape " + shape_text(shape), p);
        Handle file_space = check(H5Dget_space(dset.get()), H5Sclose, "cannot get dataspace", p);
        std::vector<hsize_t> start(shape.size(), 0), extent(shape.begin(), shape.end());
        start[0] = first_row;
        extent[0] = count;
        const hsize_t memory_extent = size;
        Handle memory_space = check(H5Screate_simple(1, &memory_extent, nullptr), H5Sclose, "cannot create dataspace", p);
        if (count == 0) {
            check(H5Sselect_none(file_space.get()), "cannot select", p);
            check(H5Sselect_none(memory_space.get()), "cannot select", p);
        } else {
            check(H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start.data(), nullptr, extent.data(), nullptr),
                  "cannot select rows", p);
        }
        Handle transfer = check(H5Pcreate(H5P_DATASET_XFER), H5Pclose, "cannot create a property list");
        // Collective: every rank takes part in each write, which HDF5 needs for the
        // compressed (filtered) datasets and which lets MPI-IO merge the ranks' pieces.
        check(H5Pset_dxpl_mpio(transfer.get(), H5FD_MPIO_COLLECTIVE), "cannot set collective transfer", p);
        check(H5Dwrite(dset.get(), memory_type, memory_space.get(), file_space.get(), transfer.get(), data),
              "cannot write rows", p);
    }

    std::vector<std::size_t> shape_of(hid_t dset, const std::string& p) const {
        Handle space = check(H5Dget_space(dset), H5Sclose, "cannot get dataspace", p);
        const int rank = H5Sget_simple_extent_ndims(space.get());
        if (rank < 0) fail("cannot get rank", p);
        std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
        if (rank > 0 && H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr) < 0) fail("cannot get shape", p);
        return std::vector<std::size_t>(dims.begin(), dims.end());
    }

    // Reads a numeric dataset of the given rank into `out` (resized by `resize(shape)`).
    template <class Resize>
    void read_numeric(const std::string& object, int rank, bool integer_only, hid_t memory_type,
                      Resize resize) const {
        const std::string p = normalize(object);
        Handle dset = open_dataset(p);
        Handle type = check(H5Dget_type(dset.get()), H5Tclose, "cannot get datatype", p);
        const H5T_class_t cls = H5Tget_class(type.get());
        if (integer_only ? cls != H5T_INTEGER : cls != H5T_INTEGER && cls != H5T_FLOAT)
            fail_plain(integer_only ? "dataset is not an integer dataset" : "dataset is not numeric", p);
        const auto shape = shape_of(dset.get(), p);
        if (static_cast<int>(shape.size()) != rank)
            fail_plain("expected a " + std::to_string(rank) + "-D dataset, found shape " + shape_text(shape), p);
        void* buffer = resize(shape);
        if (product(shape) > 0)
            check(H5Dread(dset.get(), memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, buffer), "cannot read dataset", p);
    }

    // Variable-length UTF-8 string type.
    Handle vlen_string(H5T_cset_t cset = H5T_CSET_UTF8) const {
        Handle t = check(H5Tcopy(H5T_C_S1), H5Tclose, "cannot create string type");
        check(H5Tset_size(t.get(), H5T_VARIABLE), "cannot create string type");
        check(H5Tset_cset(t.get(), cset), "cannot create string type");
        return t;
    }

    // Reads `count` strings (variable or fixed length) with `read(memory_type, buffer)`.
    template <class Read>
    std::vector<std::string> read_string_values(hid_t file_type, hid_t space, std::size_t count, const std::string& p,
                                                Read read) const {
        if (H5Tget_class(file_type) != H5T_STRING) fail_plain("not a string", p);
        const H5T_cset_t cset = H5Tget_cset(file_type);
        std::vector<std::string> result;
        const htri_t variable = H5Tis_variable_str(file_type);
        if (variable < 0) fail("cannot inspect string type", p);
        if (variable) {
            Handle memory = vlen_string(cset);
            std::vector<char*> pointers(count, nullptr);
            if (count > 0) {
                if (read(memory.get(), pointers.data()) < 0) fail("cannot read strings", p);
                for (char* s : pointers) result.emplace_back(s ? s : "");
                H5Dvlen_reclaim(memory.get(), space, H5P_DEFAULT, pointers.data());
            }
        } else {
            const std::size_t size = H5Tget_size(file_type);
            Handle memory = check(H5Tcopy(file_type), H5Tclose, "cannot copy string type", p);
            std::vector<char> buffer(count * size + 1, '\0');
            if (count > 0 && read(memory.get(), buffer.data()) < 0) fail("cannot read strings", p);
            const bool space_padded = H5Tget_strpad(file_type) == H5T_STR_SPACEPAD;
            for (std::size_t i = 0; i < count; ++i) {
                std::string s(buffer.data() + i * size, size);
                if (const auto nul = s.find('\0'); nul != std::string::npos) s.resize(nul);
                if (space_padded) s.erase(s.find_last_not_of(' ') + 1);
                result.push_back(std::move(s));
            }
        }
        return result;
    }

    // Attributes -------------------------------------------------------------------------
    void write_attribute(const std::string& object, const std::string& name, hid_t file_type, hid_t memory_type,
                         const std::vector<hsize_t>& dims, const void* data) const {
        const std::string p = normalize(object);
        const std::string where = p + " attribute '" + name + "'";
        require_creatable("write", where);
        if (name.empty()) fail_plain("attribute name is empty", p);
        Handle obj = open_object(p);
        const htri_t present = H5Aexists(obj.get(), name.c_str());
        if (present < 0) fail("cannot check attribute", where);
        if (present > 0) check(H5Adelete(obj.get(), name.c_str()), "cannot replace attribute", where);
        Handle space = dims.empty() ? check(H5Screate(H5S_SCALAR), H5Sclose, "cannot create dataspace", where)
                                    : check(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr),
                                            H5Sclose, "cannot create dataspace", where);
        Handle acpl = check(H5Pcreate(H5P_ATTRIBUTE_CREATE), H5Pclose, "cannot create a property list");
        check(H5Pset_char_encoding(acpl.get(), H5T_CSET_UTF8), "cannot set a property");
        Handle attr = check(H5Acreate2(obj.get(), name.c_str(), file_type, space.get(), acpl.get(), H5P_DEFAULT),
                            H5Aclose, "cannot create attribute", where);
        std::size_t count = 1;
        for (hsize_t d : dims) count *= d;
        if (count > 0) check(H5Awrite(attr.get(), memory_type, data), "cannot write attribute", where);
    }

    struct OpenAttribute {
        Handle object, attribute, type, space;
        std::size_t count = 0;
        std::string where;
    };
    OpenAttribute open_attribute(const std::string& object, const std::string& name) const {
        OpenAttribute a;
        const std::string p = normalize(object);
        a.where = p + " attribute '" + name + "'";
        a.object = open_object(p);
        const htri_t present = H5Aexists(a.object.get(), name.c_str());
        if (present < 0) fail("cannot check attribute", a.where);
        if (present == 0) fail_plain("no such attribute", a.where);
        a.attribute = check(H5Aopen(a.object.get(), name.c_str(), H5P_DEFAULT), H5Aclose, "cannot open attribute",
                            a.where);
        a.type = check(H5Aget_type(a.attribute.get()), H5Tclose, "cannot get attribute type", a.where);
        a.space = check(H5Aget_space(a.attribute.get()), H5Sclose, "cannot get attribute dataspace", a.where);
        const hssize_t n = H5Sget_simple_extent_npoints(a.space.get());
        if (n < 0) fail("cannot get attribute size", a.where);
        a.count = static_cast<std::size_t>(n);
        return a;
    }

    // Tables -----------------------------------------------------------------------------
    Handle open_table(const std::string& p, Handle& dset) const {
        dset = open_dataset(p);
        Handle type = check(H5Dget_type(dset.get()), H5Tclose, "cannot get datatype", p);
        if (H5Tget_class(type.get()) != H5T_COMPOUND) fail_plain("not a table (compound dataset)", p);
        if (shape_of(dset.get(), p).size() != 1) fail_plain("table is not 1-D", p);
        return type;
    }

    template <class T>
    std::vector<T> read_column(const std::string& object, const std::string& column, bool integer_only) const {
        const std::string p = normalize(object);
        const std::string where = p + " column '" + column + "'";
        Handle dset;
        Handle type = open_table(p, dset);
        const int index = H5Tget_member_index(type.get(), column.c_str());
        if (index < 0) fail_plain("no such column", where);
        const H5T_class_t cls = H5Tget_member_class(type.get(), static_cast<unsigned>(index));
        if (integer_only ? cls != H5T_INTEGER : cls != H5T_INTEGER && cls != H5T_FLOAT)
            fail_plain(integer_only ? "column is not an integer column" : "column is not numeric", where);
        Handle memory = check(H5Tcreate(H5T_COMPOUND, sizeof(T)), H5Tclose, "cannot create datatype", where);
        check(H5Tinsert(memory.get(), column.c_str(), 0, std::is_same_v<T, int> ? H5T_NATIVE_INT : H5T_NATIVE_DOUBLE),
              "cannot create datatype", where);
        std::vector<T> values(shape_of(dset.get(), p)[0]);
        if (!values.empty())
            check(H5Dread(dset.get(), memory.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()),
                  "cannot read column", where);
        return values;
    }
};

// ---------------------------------------------------------------------------------------
// Life cycle

Hdf5File::Hdf5File(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Hdf5File::Hdf5File(Hdf5File&&) noexcept = default;

Hdf5File& Hdf5File::operator=(Hdf5File&& other) noexcept {
    if (this != &other) {
        Hdf5File discarded(std::move(*this));  // closes (commits) what this held
        impl_ = std::move(other.impl_);
    }
    return *this;
}

Hdf5File::~Hdf5File() {
    if (!impl_ || impl_->file.get() < 0) return;
    if (impl_->temporary.empty()) {
        impl_->file.reset();
        return;
    }
    if (std::uncaught_exceptions() > impl_->uncaught_at_creation) {  // unwinding: discard
        impl_->file.reset();
        std::error_code ignored;
        std::filesystem::remove(impl_->temporary, ignored);
        return;
    }
    try {
        close();  // on failure close() has removed the temporary
    } catch (...) {
    }
}

Hdf5File Hdf5File::create(const std::filesystem::path& path) {
    silence_hdf5_errors();
    static std::atomic<unsigned> counter{0};
    auto impl = std::make_unique<Impl>();
    impl->path = path;
    const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
    impl->temporary = dir / ("." + path.stem().string() + ".partial-" + std::to_string(::getpid()) + "-" +
                             std::to_string(counter++) + path.extension().string());
    if (path.filename().empty()) impl->fail_plain("cannot create file: not a file name");
    impl->uncaught_at_creation = std::uncaught_exceptions();
    impl->file = impl->check(H5Fcreate(impl->temporary.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose,
                             "cannot create file");
    return Hdf5File(std::move(impl));
}

Hdf5File Hdf5File::open_read(const std::filesystem::path& path) {
    silence_hdf5_errors();
    auto impl = std::make_unique<Impl>();
    impl->path = path;
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) impl->fail_plain("cannot open file: no such file");
    const htri_t is_hdf5 = H5Fis_hdf5(path.c_str());
    if (is_hdf5 <= 0) {
        if (is_hdf5 < 0) impl->fail("cannot open file");
        impl->fail_plain("not an HDF5 file");
    }
    impl->file = impl->check(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, "cannot open file");
    return Hdf5File(std::move(impl));
}

Hdf5File Hdf5File::open_parallel(const std::filesystem::path& path, MPI_Comm comm) {
    silence_hdf5_errors();
    auto impl = std::make_unique<Impl>();
    impl->path = path;
    impl->parallel_rows = true;
    Handle access = impl->check(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, "cannot create a property list");
    impl->check(H5Pset_fapl_mpio(access.get(), comm, MPI_INFO_NULL), "cannot use the MPI-IO driver");
    // Every rank must agree on the file's metadata: only rank 0 reads it, then broadcasts.
    impl->check(H5Pset_all_coll_metadata_ops(access.get(), true), "cannot set collective metadata reads");
    impl->file = impl->check(H5Fopen(path.c_str(), H5F_ACC_RDWR, access.get()), H5Fclose, "cannot open file");
    return Hdf5File(std::move(impl));
}

void Hdf5File::close() {
    Impl& self = impl();
    const hid_t id = self.file.release();
    const bool writing = !self.temporary.empty();
    std::error_code ignored;
    if (H5Fclose(id) < 0) {
        if (writing) std::filesystem::remove(self.temporary, ignored);
        self.fail("cannot close file");
    }
    if (!writing) return;
    std::error_code ec;
    std::filesystem::rename(self.temporary, self.path, ec);
    if (ec) {
        std::filesystem::remove(self.temporary, ignored);
        self.fail_plain("cannot move the written file into place: " + ec.message());
    }
}

Hdf5File::Impl& Hdf5File::impl() const {
    if (!impl_) throw Hdf5Error("Hdf5File: empty (moved from)");
    if (impl_->file.get() < 0) throw Hdf5Error(impl_->path.string() + ": HDF5 file is closed");
    return *impl_;
}

const std::filesystem::path& Hdf5File::path() const {
    if (!impl_) throw Hdf5Error("Hdf5File: empty (moved from)");
    return impl_->path;
}

// ---------------------------------------------------------------------------------------
// Structure

void Hdf5File::create_group(const std::string& path) {
    const Impl& self = impl();
    const std::string p = normalize(path);
    self.require_creatable("create group", p);
    if (self.exists(p)) {
        if (self.type_of(p) != H5I_GROUP) self.fail_plain("cannot create group: a dataset has that name", p);
        return;
    }
    Handle lcpl = self.link_plist();
    Handle group = self.check(H5Gcreate2(self.id(), p.c_str(), lcpl.get(), H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
                              "cannot create group", p);
}

void Hdf5File::copy_from(const Hdf5File& source, const std::string& source_object, const std::string& destination) {
    const Impl& self = impl();
    const Impl& from = source.impl();
    const std::string src = normalize(source_object), dst = normalize(destination);
    self.require_creatable("copy into it", dst);
    if (!from.exists(src)) from.fail_plain("no such object to copy", src);
    if (self.exists(dst)) self.fail_plain("cannot copy: the destination exists", dst);
    Handle lcpl = self.link_plist();
    self.check(H5Ocopy(from.id(), src.c_str(), self.id(), dst.c_str(), H5P_DEFAULT, lcpl.get()),
               "cannot copy " + from.path.string() + ":" + src, dst);
}

bool Hdf5File::exists(const std::string& path) const { return impl().exists(path); }
bool Hdf5File::is_group(const std::string& path) const { return impl().type_of(path) == H5I_GROUP; }
bool Hdf5File::is_dataset(const std::string& path) const { return impl().type_of(path) == H5I_DATASET; }

std::vector<std::string> Hdf5File::list(const std::string& group_path) const {
    const Impl& self = impl();
    const std::string p = normalize(group_path);
    if (self.type_of(p) != H5I_GROUP) self.fail_plain("no such group", p);
    Handle group = self.check(H5Gopen2(self.id(), p.c_str(), H5P_DEFAULT), H5Gclose, "cannot open group", p);
    std::vector<std::string> names;
    hsize_t index = 0;
    self.check(H5Literate(
                   group.get(), H5_INDEX_NAME, H5_ITER_INC, &index,
                   [](hid_t, const char* name, const H5L_info_t*, void* data) -> herr_t {
                       static_cast<std::vector<std::string>*>(data)->emplace_back(name);
                       return 0;
                   },
                   &names),
               "cannot list group", p);
    std::sort(names.begin(), names.end());
    return names;
}

// ---------------------------------------------------------------------------------------
// Numeric datasets

void Hdf5File::write_dataset(const std::string& path, std::span<const double> data,
                             const std::vector<std::size_t>& shape) {
    impl().write_numeric(path, data.data(), data.size(), shape, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, sizeof(double));
}

void Hdf5File::write_dataset(const std::string& path, std::span<const int> data,
                             const std::vector<std::size_t>& shape) {
    static_assert(sizeof(int) == 4);
    impl().write_numeric(path, data.data(), data.size(), shape, H5T_STD_I32LE, H5T_NATIVE_INT, sizeof(int));
}

void Hdf5File::reserve_dataset(const std::string& path, Hdf5Element element, const std::vector<std::size_t>& shape) {
    const Impl& self = impl();
    const bool integer = element == Hdf5Element::int32;
    self.create_numeric(normalize(path), shape, integer ? H5T_STD_I32LE : H5T_IEEE_F64LE, integer ? sizeof(int) : sizeof(double));
}

void Hdf5File::write_rows(const std::string& path, std::size_t first_row, std::span<const double> rows) {
    impl().write_rows(path, first_row, rows.data(), rows.size(), H5T_NATIVE_DOUBLE, false);
}

void Hdf5File::write_rows(const std::string& path, std::size_t first_row, std::span<const int> rows) {
    impl().write_rows(path, first_row, rows.data(), rows.size(), H5T_NATIVE_INT, true);
}

std::vector<std::size_t> Hdf5File::dataset_shape(const std::string& path) const {
    const Impl& self = impl();
    const std::string p = normalize(path);
    Handle dset = self.open_dataset(p);
    return self.shape_of(dset.get(), p);
}

bool Hdf5File::is_compressed(const std::string& path) const {
    const Impl& self = impl();
    const std::string p = normalize(path);
    Handle dset = self.open_dataset(p);
    Handle dcpl = self.check(H5Dget_create_plist(dset.get()), H5Pclose, "cannot get dataset properties", p);
    const int n = H5Pget_nfilters(dcpl.get());
    for (int i = 0; i < n; ++i) {
        unsigned flags = 0, values[8];
        std::size_t nvalues = 8;
        char name[64];
        unsigned config = 0;
        if (H5Pget_filter2(dcpl.get(), static_cast<unsigned>(i), &flags, &nvalues, values, sizeof name, name,
                           &config) == H5Z_FILTER_DEFLATE)
            return true;
    }
    H5Eclear2(H5E_DEFAULT);
    return false;
}

Eigen::VectorXd Hdf5File::read_vector(const std::string& path) const {
    Eigen::VectorXd v;
    impl().read_numeric(path, 1, false, H5T_NATIVE_DOUBLE, [&](const std::vector<std::size_t>& shape) {
        v.resize(static_cast<Eigen::Index>(shape[0]));
        return static_cast<void*>(v.data());
    });
    return v;
}

Eigen::VectorXi Hdf5File::read_vector_int(const std::string& path) const {
    Eigen::VectorXi v;
    impl().read_numeric(path, 1, true, H5T_NATIVE_INT, [&](const std::vector<std::size_t>& shape) {
        v.resize(static_cast<Eigen::Index>(shape[0]));
        return static_cast<void*>(v.data());
    });
    return v;
}

RowMatrixXd Hdf5File::read_matrix(const std::string& path) const {
    RowMatrixXd m;
    impl().read_numeric(path, 2, false, H5T_NATIVE_DOUBLE, [&](const std::vector<std::size_t>& shape) {
        m.resize(static_cast<Eigen::Index>(shape[0]), static_cast<Eigen::Index>(shape[1]));
        return static_cast<void*>(m.data());
    });
    return m;
}

RowMatrixXi Hdf5File::read_matrix_int(const std::string& path) const {
    RowMatrixXi m;
    impl().read_numeric(path, 2, true, H5T_NATIVE_INT, [&](const std::vector<std::size_t>& shape) {
        m.resize(static_cast<Eigen::Index>(shape[0]), static_cast<Eigen::Index>(shape[1]));
        return static_cast<void*>(m.data());
    });
    return m;
}

// ---------------------------------------------------------------------------------------
// String datasets

void Hdf5File::write_string(const std::string& path, const std::string& value) {
    const Impl& self = impl();
    const std::string p = normalize(path);
    self.require_creatable("write dataset", p);
    self.check_no_nul(value, p);
    Handle type = self.vlen_string();
    Handle space = self.check(H5Screate(H5S_SCALAR), H5Sclose, "cannot create dataspace", p);
    Handle lcpl = self.link_plist();
    Handle dset = self.check(H5Dcreate2(self.id(), p.c_str(), type.get(), space.get(), lcpl.get(), H5P_DEFAULT,
                                        H5P_DEFAULT),
                             H5Dclose, "cannot create dataset", p);
    const char* pointer = value.c_str();
    self.check(H5Dwrite(dset.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, &pointer), "cannot write dataset", p);
}

void Hdf5File::write_strings(const std::string& path, const std::vector<std::string>& values) {
    const Impl& self = impl();
    const std::string p = normalize(path);
    self.require_creatable("write dataset", p);
    std::vector<const char*> pointers;
    for (const std::string& v : values) {
        self.check_no_nul(v, p);
        pointers.push_back(v.c_str());
    }
    Handle type = self.vlen_string();
    const hsize_t n = values.size();
    Handle space = self.check(H5Screate_simple(1, &n, nullptr), H5Sclose, "cannot create dataspace", p);
    Handle lcpl = self.link_plist();
    Handle dset = self.check(H5Dcreate2(self.id(), p.c_str(), type.get(), space.get(), lcpl.get(), H5P_DEFAULT,
                                        H5P_DEFAULT),
                             H5Dclose, "cannot create dataset", p);
    if (n > 0)
        self.check(H5Dwrite(dset.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, pointers.data()),
                   "cannot write dataset", p);
}

std::vector<std::string> Hdf5File::read_strings(const std::string& path) const {
    const Impl& self = impl();
    const std::string p = normalize(path);
    Handle dset = self.open_dataset(p);
    Handle type = self.check(H5Dget_type(dset.get()), H5Tclose, "cannot get datatype", p);
    if (H5Tget_class(type.get()) != H5T_STRING) self.fail_plain("not a string dataset", p);
    const auto shape = self.shape_of(dset.get(), p);
    if (shape.size() > 1) self.fail_plain("string dataset is not 0-D or 1-D: shape " + shape_text(shape), p);
    Handle space = self.check(H5Dget_space(dset.get()), H5Sclose, "cannot get dataspace", p);
    return self.read_string_values(type.get(), space.get(), product(shape), p, [&](hid_t memory, void* buffer) {
        return H5Dread(dset.get(), memory, H5S_ALL, H5S_ALL, H5P_DEFAULT, buffer);
    });
}

std::string Hdf5File::read_string(const std::string& path) const {
    auto values = read_strings(path);
    if (values.size() != 1)
        impl().fail_plain("expected one string, found " + std::to_string(values.size()), normalize(path));
    return values[0];
}

// ---------------------------------------------------------------------------------------
// Attributes

void Hdf5File::set_attribute(const std::string& object, const std::string& name, const std::string& value) {
    const Impl& self = impl();
    self.check_no_nul(value, normalize(object) + " attribute '" + name + "'");
    Handle type = self.vlen_string();
    const char* pointer = value.c_str();
    self.write_attribute(object, name, type.get(), type.get(), {}, &pointer);
}

void Hdf5File::set_attribute(const std::string& object, const std::string& name, double value) {
    impl().write_attribute(object, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {}, &value);
}

void Hdf5File::set_attribute(const std::string& object, const std::string& name, std::int64_t value) {
    impl().write_attribute(object, name, H5T_STD_I64LE, H5T_NATIVE_INT64, {}, &value);
}

void Hdf5File::set_attribute(const std::string& object, const std::string& name, const std::vector<double>& value) {
    impl().write_attribute(object, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {value.size()}, value.data());
}

bool Hdf5File::has_attribute(const std::string& object, const std::string& name) const {
    const Impl& self = impl();
    const std::string p = normalize(object);
    if (!self.exists(p)) return false;
    Handle obj = self.open_object(p);
    const htri_t present = H5Aexists(obj.get(), name.c_str());
    if (present < 0) self.fail("cannot check attribute", p + " attribute '" + name + "'");
    return present > 0;
}

std::vector<std::string> Hdf5File::attribute_names(const std::string& object) const {
    const Impl& self = impl();
    const std::string p = normalize(object);
    Handle obj = self.open_object(p);
    std::vector<std::string> names;
    hsize_t index = 0;
    self.check(H5Aiterate2(
                   obj.get(), H5_INDEX_NAME, H5_ITER_INC, &index,
                   [](hid_t, const char* name, const H5A_info_t*, void* data) -> herr_t {
                       static_cast<std::vector<std::string>*>(data)->emplace_back(name);
                       return 0;
                   },
                   &names),
               "cannot list attributes", p);
    std::sort(names.begin(), names.end());
    return names;
}

std::string Hdf5File::read_string_attribute(const std::string& object, const std::string& name) const {
    const Impl& self = impl();
    auto a = self.open_attribute(object, name);
    if (H5Tget_class(a.type.get()) != H5T_STRING) self.fail_plain("attribute is not a string", a.where);
    if (a.count != 1) self.fail_plain("attribute holds " + std::to_string(a.count) + " strings, not one", a.where);
    auto values = self.read_string_values(a.type.get(), a.space.get(), 1, a.where, [&](hid_t memory, void* buffer) {
        return H5Aread(a.attribute.get(), memory, buffer);
    });
    return values[0];
}

double Hdf5File::read_double_attribute(const std::string& object, const std::string& name) const {
    const Impl& self = impl();
    auto a = self.open_attribute(object, name);
    const H5T_class_t cls = H5Tget_class(a.type.get());
    if (cls != H5T_FLOAT && cls != H5T_INTEGER) self.fail_plain("attribute is not numeric", a.where);
    if (a.count != 1) self.fail_plain("attribute holds " + std::to_string(a.count) + " values, not one", a.where);
    double value = 0;
    self.check(H5Aread(a.attribute.get(), H5T_NATIVE_DOUBLE, &value), "cannot read attribute", a.where);
    return value;
}

std::int64_t Hdf5File::read_int_attribute(const std::string& object, const std::string& name) const {
    const Impl& self = impl();
    auto a = self.open_attribute(object, name);
    if (H5Tget_class(a.type.get()) != H5T_INTEGER) self.fail_plain("attribute is not an integer", a.where);
    if (a.count != 1) self.fail_plain("attribute holds " + std::to_string(a.count) + " values, not one", a.where);
    std::int64_t value = 0;
    self.check(H5Aread(a.attribute.get(), H5T_NATIVE_INT64, &value), "cannot read attribute", a.where);
    return value;
}

std::vector<double> Hdf5File::read_doubles_attribute(const std::string& object, const std::string& name) const {
    const Impl& self = impl();
    auto a = self.open_attribute(object, name);
    const H5T_class_t cls = H5Tget_class(a.type.get());
    if (cls != H5T_FLOAT && cls != H5T_INTEGER) self.fail_plain("attribute is not numeric", a.where);
    std::vector<double> values(a.count);
    if (a.count > 0)
        self.check(H5Aread(a.attribute.get(), H5T_NATIVE_DOUBLE, values.data()), "cannot read attribute", a.where);
    return values;
}

// ---------------------------------------------------------------------------------------
// Tables

void Hdf5File::write_table(const std::string& path, const std::vector<Column>& columns) {
    const Impl& self = impl();
    const std::string p = normalize(path);
    self.require_creatable("write table", p);
    if (columns.empty()) self.fail_plain("table has no columns", p);
    const auto length = [](const Column& c) { return std::visit([](const auto& v) { return v.size(); }, c.values); };
    const std::size_t rows = length(columns[0]);
    std::vector<std::size_t> offsets;
    std::size_t row_bytes = 0;
    for (std::size_t i = 0; i < columns.size(); ++i) {
        const Column& c = columns[i];
        if (c.name.empty()) self.fail_plain("table column " + std::to_string(i) + " has no name", p);
        for (std::size_t j = 0; j < i; ++j)
            if (columns[j].name == c.name) self.fail_plain("table has two columns named '" + c.name + "'", p);
        if (length(c) != rows)
            self.fail_plain("table column '" + c.name + "' has " + std::to_string(length(c)) + " rows, column '" +
                                columns[0].name + "' has " + std::to_string(rows),
                            p);
        offsets.push_back(row_bytes);
        row_bytes += std::holds_alternative<std::vector<double>>(c.values) ? sizeof(double) : sizeof(int);
    }
    Handle file_type = self.check(H5Tcreate(H5T_COMPOUND, row_bytes), H5Tclose, "cannot create datatype", p);
    Handle memory_type = self.check(H5Tcreate(H5T_COMPOUND, row_bytes), H5Tclose, "cannot create datatype", p);
    std::vector<unsigned char> buffer(rows * row_bytes);
    for (std::size_t i = 0; i < columns.size(); ++i) {
        const Column& c = columns[i];
        const bool is_double = std::holds_alternative<std::vector<double>>(c.values);
        self.check(H5Tinsert(file_type.get(), c.name.c_str(), offsets[i], is_double ? H5T_IEEE_F64LE : H5T_STD_I32LE),
                   "cannot create datatype", p + " column '" + c.name + "'");
        self.check(H5Tinsert(memory_type.get(), c.name.c_str(), offsets[i],
                             is_double ? H5T_NATIVE_DOUBLE : H5T_NATIVE_INT),
                   "cannot create datatype", p + " column '" + c.name + "'");
        std::visit(
            [&](const auto& values) {
                for (std::size_t r = 0; r < rows; ++r)
                    std::memcpy(buffer.data() + r * row_bytes + offsets[i], &values[r], sizeof values[r]);
            },
            c.values);
    }
    const hsize_t n = rows;
    Handle space = self.check(H5Screate_simple(1, &n, nullptr), H5Sclose, "cannot create dataspace", p);
    Handle lcpl = self.link_plist();
    // Compress by the number of values, like numeric datasets.
    Handle dcpl = self.dataset_plist({n}, row_bytes, rows * columns.size());
    Handle dset = self.check(H5Dcreate2(self.id(), p.c_str(), file_type.get(), space.get(), lcpl.get(), dcpl.get(),
                                        H5P_DEFAULT),
                             H5Dclose, "cannot create table", p);
    if (rows > 0)
        self.check(H5Dwrite(dset.get(), memory_type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, buffer.data()),
                   "cannot write table", p);
}

std::vector<std::string> Hdf5File::table_columns(const std::string& path) const {
    const Impl& self = impl();
    const std::string p = normalize(path);
    Handle dset;
    Handle type = self.open_table(p, dset);
    const int n = H5Tget_nmembers(type.get());
    if (n < 0) self.fail("cannot inspect table", p);
    std::vector<std::string> names;
    for (int i = 0; i < n; ++i) {
        char* name = H5Tget_member_name(type.get(), static_cast<unsigned>(i));
        if (!name) self.fail("cannot inspect table", p);
        names.emplace_back(name);
        H5free_memory(name);
    }
    return names;
}

std::vector<double> Hdf5File::read_table_column(const std::string& path, const std::string& column) const {
    return impl().read_column<double>(path, column, false);
}

std::vector<int> Hdf5File::read_table_column_int(const std::string& path, const std::string& column) const {
    return impl().read_column<int>(path, column, true);
}

std::vector<Column> Hdf5File::read_table(const std::string& path) const {
    const Impl& self = impl();
    const std::string p = normalize(path);
    std::vector<Column> columns;
    Handle dset;
    Handle type = self.open_table(p, dset);
    const auto names = table_columns(p);
    for (std::size_t i = 0; i < names.size(); ++i) {
        if (H5Tget_member_class(type.get(), static_cast<unsigned>(i)) == H5T_INTEGER)
            columns.push_back({names[i], self.read_column<int>(p, names[i], true)});
        else
            columns.push_back({names[i], self.read_column<double>(p, names[i], false)});
    }
    return columns;
}

}  // namespace madcones::io
