// H5File: HDF5 C API calls behind Status-returning methods (see hdf5_file.h).
#include "io/hdf5_file.h"

#include <hdf5.h>

#include <algorithm>
#include <cstring>
#include <functional>

#include "io/file_util.h"

namespace mudcrack {
namespace {

// HDF5 prints its error stack to stderr by default; the stack (per thread) is read back instead.
// First, before the library's first call (every call goes through this file and starts here): no clean-up
// of HDF5 at the process's exit. When a flush fails (a full disk), HDF5 1.10.8's H5Fclose fails and leaves
// the file half-released ("slist already enabled?" on the next one); its exit handler H5_term_library then
// closes it again and crashes in H5F__close_cb (a null read; seen as ASan's SEGV report in mudcrackd after
// the full-disk test). Every file this program opens is closed by H5File, so that handler has nothing
// else to do.
void Quiet() {
  static const bool no_exit_cleanup = H5dont_atexit() >= 0;
  (void)no_exit_cleanup;
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}

herr_t TakeMessage(unsigned n, const H5E_error2_t* err, void* out) {
  auto* msg = static_cast<std::string*>(out);
  if (err != nullptr && err->desc != nullptr && err->desc[0] != '\0') *msg = err->desc;  // innermost wins
  return 0;
}

std::string HdfMessage() {
  std::string msg;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, TakeMessage, &msg);
  H5Eclear2(H5E_DEFAULT);
  return msg;
}

template <typename T>
hid_t NativeType();
template <>
hid_t NativeType<double>() { return H5T_NATIVE_DOUBLE; }
template <>
hid_t NativeType<float>() { return H5T_NATIVE_FLOAT; }
template <>
hid_t NativeType<int32_t>() { return H5T_NATIVE_INT32; }
template <>
hid_t NativeType<int64_t>() { return H5T_NATIVE_INT64; }
template <>
hid_t NativeType<uint8_t>() { return H5T_NATIVE_UINT8; }
template <>
hid_t NativeType<uint64_t>() { return H5T_NATIVE_UINT64; }

// Closes an HDF5 id with the right function when it goes out of scope.
class Handle {
 public:
  using Closer = herr_t (*)(hid_t);
  Handle(hid_t id, Closer close) : id_(id), close_(close) {}
  ~Handle() {
    if (id_ >= 0) close_(id_);
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  hid_t get() const { return id_; }
  bool ok() const { return id_ >= 0; }

 private:
  hid_t id_;
  Closer close_;
};

constexpr size_t kTargetChunkBytes = 256 * 1024;
// An in-memory file grows by this much at a time (untouched pages of the last step cost no memory).
constexpr size_t kCoreIncrementBytes = 16u << 20;

}  // namespace

Status H5File::Fail(const std::string& what) const {
  std::string msg = HdfMessage();
  return Status::IoError(path_ + ": " + what + (msg.empty() ? "" : " (HDF5: " + msg + ")"));
}

Status H5File::Open(const std::string& path, Mode mode, std::unique_ptr<H5File>* out) {
  Quiet();
  hid_t id = -1;
  if (mode == Mode::kCreate) {
    id = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  } else if (mode == Mode::kCreateInMemory) {
    Handle fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
    if (fapl.ok() && H5Pset_fapl_core(fapl.get(), kCoreIncrementBytes, /*backing_store=*/0) >= 0)
      id = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get());
  } else {
    if (H5Fis_hdf5(path.c_str()) <= 0) {
      H5Eclear2(H5E_DEFAULT);
      return Status::IoError(path + ": not a readable HDF5 file");
    }
    id = H5Fopen(path.c_str(), mode == Mode::kRead ? H5F_ACC_RDONLY : H5F_ACC_RDWR, H5P_DEFAULT);
  }
  if (id < 0) {
    std::string msg = HdfMessage();
    const bool create = mode == Mode::kCreate || mode == Mode::kCreateInMemory;
    return Status::IoError(path + ": cannot " + (create ? "create" : "open") + " HDF5 file" +
                           (msg.empty() ? "" : " (HDF5: " + msg + ")"));
  }
  out->reset(new H5File(path, id, mode == Mode::kCreateInMemory));
  return Status::Ok();
}

H5File::~H5File() {
  if (id_ >= 0) {
    Quiet();
    H5Fclose(id_);
  }
}

Status H5File::Close() {
  Quiet();
  if (id_ < 0) return Status::IoError(path_ + ": already closed");
  if (in_memory_) return CloseInMemory();
  const herr_t flushed = H5Fflush(id_, H5F_SCOPE_LOCAL);
  const herr_t closed = H5Fclose(id_);
  id_ = -1;
  if (flushed < 0 || closed < 0) return Fail("cannot flush and close");
  return Status::Ok();
}

Status H5File::CloseInMemory() {
  // the image is taken and the in-memory file released before anything touches the disk
  std::string image;
  const ssize_t size = H5Fflush(id_, H5F_SCOPE_LOCAL) < 0 ? -1 : H5Fget_file_image(id_, nullptr, 0);
  if (size > 0) {
    image.resize(static_cast<size_t>(size));
    if (H5Fget_file_image(id_, image.data(), image.size()) != size) image.clear();
  }
  Status st = image.empty() ? Fail("cannot take the in-memory file's image") : Status::Ok();
  if (H5Fclose(id_) < 0 && st.ok()) st = Fail("cannot close the in-memory file");
  id_ = -1;
  if (!st.ok()) return st;
  return WriteFileAtomically(path_, image, Durability::kSynced);
}

int64_t H5File::OpenFileCount() {
  Quiet();
  return static_cast<int64_t>(H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_FILE));
}

Status H5File::CreateGroup(const std::string& path) {
  Quiet();
  if (path.empty() || path == "/" || Exists(path)) return Status::Ok();
  Handle lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
  H5Pset_create_intermediate_group(lcpl.get(), 1);
  Handle g(H5Gcreate2(id_, path.c_str(), lcpl.get(), H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
  if (!g.ok()) return Fail("cannot create group " + path);
  return Status::Ok();
}

Status H5File::Remove(const std::string& path) {
  Quiet();
  if (!Exists(path)) return Status::Ok();
  if (H5Ldelete(id_, path.c_str(), H5P_DEFAULT) < 0) return Fail("cannot remove " + path);
  return Status::Ok();
}

bool H5File::Exists(const std::string& path) const {
  Quiet();
  if (path.empty() || path == "/") return true;
  // every prefix must exist for H5Lexists to answer without an error
  size_t pos = 0;
  while (true) {
    pos = path.find('/', pos + 1);
    const std::string prefix = path.substr(0, pos);
    if (!prefix.empty() && prefix != "/") {
      const htri_t e = H5Lexists(id_, prefix.c_str(), H5P_DEFAULT);
      if (e <= 0) {
        H5Eclear2(H5E_DEFAULT);
        return false;
      }
    }
    if (pos == std::string::npos) return true;
  }
}

template <typename T>
Status H5File::Write(const std::string& path, const T* data, const std::vector<uint64_t>& dims) {
  Quiet();
  if (Exists(path)) return Status::IoError(path_ + ": dataset " + path + " exists already");
  std::vector<hsize_t> hd(dims.begin(), dims.end());
  uint64_t count = 1;
  for (uint64_t d : dims) count *= d;
  Handle space(hd.empty() ? H5Screate(H5S_SCALAR) : H5Screate_simple(static_cast<int>(hd.size()), hd.data(), nullptr),
               H5Sclose);
  if (!space.ok()) return Fail("cannot make the dataspace of " + path);
  Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  if (!hd.empty() && count > 0 && compression_ > 0) {
    // chunks of whole rows, about kTargetChunkBytes each
    std::vector<hsize_t> chunk = hd;
    size_t row_bytes = sizeof(T);
    for (size_t k = 1; k < hd.size(); ++k) row_bytes *= hd[k];
    chunk[0] = std::clamp<hsize_t>(kTargetChunkBytes / std::max<size_t>(1, row_bytes), 1, hd[0]);
    if (H5Pset_chunk(dcpl.get(), static_cast<int>(chunk.size()), chunk.data()) < 0 || H5Pset_shuffle(dcpl.get()) < 0 ||
        H5Pset_deflate(dcpl.get(), static_cast<unsigned>(std::min(compression_, 9))) < 0)
      return Fail("cannot set chunking and compression of " + path);
  }
  Handle lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
  H5Pset_create_intermediate_group(lcpl.get(), 1);
  Handle ds(H5Dcreate2(id_, path.c_str(), NativeType<T>(), space.get(), lcpl.get(), dcpl.get(), H5P_DEFAULT),
            H5Dclose);
  if (!ds.ok()) return Fail("cannot create dataset " + path);
  if (count > 0 && H5Dwrite(ds.get(), NativeType<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    return Fail("cannot write dataset " + path);
  return Status::Ok();
}

Status H5File::Shape(const std::string& path, std::vector<uint64_t>* dims) const {
  Quiet();
  if (!Exists(path)) return Status::NotFound(path_ + ": no dataset " + path);
  Handle ds(H5Dopen2(id_, path.c_str(), H5P_DEFAULT), H5Dclose);
  if (!ds.ok()) return Fail("cannot open dataset " + path);
  Handle space(H5Dget_space(ds.get()), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 0) return Fail("cannot read the shape of " + path);
  std::vector<hsize_t> hd(rank);
  if (rank > 0) H5Sget_simple_extent_dims(space.get(), hd.data(), nullptr);
  dims->assign(hd.begin(), hd.end());
  return Status::Ok();
}

template <typename T>
Status H5File::Read(const std::string& path, std::vector<T>* data, std::vector<uint64_t>* dims) const {
  std::vector<uint64_t> shape;
  Status st = Shape(path, &shape);
  if (!st.ok()) return st;
  uint64_t count = 1;
  for (uint64_t d : shape) count *= d;
  data->resize(count);
  if (dims != nullptr) *dims = shape;
  if (count == 0) return Status::Ok();
  Handle ds(H5Dopen2(id_, path.c_str(), H5P_DEFAULT), H5Dclose);
  if (!ds.ok() || H5Dread(ds.get(), NativeType<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data->data()) < 0)
    return Fail("cannot read dataset " + path);
  return Status::Ok();
}

namespace {

template <typename T>
Status WriteScalarAttribute(hid_t file, const std::string& object, const std::string& name, hid_t type, const T* v,
                            const std::function<Status(const std::string&)>& fail) {
  Handle obj(H5Oopen(file, object.c_str(), H5P_DEFAULT), H5Oclose);
  if (!obj.ok()) return fail("cannot open " + object + " for attribute " + name);
  if (H5Aexists(obj.get(), name.c_str()) > 0) H5Adelete(obj.get(), name.c_str());
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  Handle attr(H5Acreate2(obj.get(), name.c_str(), type, space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (!attr.ok() || H5Awrite(attr.get(), type, v) < 0) return fail("cannot write attribute " + object + "@" + name);
  return Status::Ok();
}

}  // namespace

Status H5File::WriteAttribute(const std::string& object, const std::string& name, double v) {
  Quiet();
  return WriteScalarAttribute(id_, object, name, H5T_NATIVE_DOUBLE, &v,
                              [this](const std::string& w) { return Fail(w); });
}

Status H5File::WriteAttribute(const std::string& object, const std::string& name, int64_t v) {
  Quiet();
  return WriteScalarAttribute(id_, object, name, H5T_NATIVE_INT64, &v,
                              [this](const std::string& w) { return Fail(w); });
}

Status H5File::WriteAttribute(const std::string& object, const std::string& name, const std::string& v) {
  Quiet();
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type.get(), std::max<size_t>(1, v.size()));
  H5Tset_strpad(type.get(), H5T_STR_NULLPAD);
  std::string buf = v.empty() ? std::string(1, '\0') : v;
  return WriteScalarAttribute(id_, object, name, type.get(), buf.data(),
                              [this](const std::string& w) { return Fail(w); });
}

namespace {

// Opens attribute object@name into *attr; NotFound when either is missing.
Status OpenAttribute(hid_t file, const std::string& path, const std::string& object, const std::string& name,
                     hid_t* attr) {
  Handle obj(H5Oopen(file, object.c_str(), H5P_DEFAULT), H5Oclose);
  Status st;
  if (!obj.ok())
    st = Status::NotFound(path + ": no object " + object);
  else if (H5Aexists(obj.get(), name.c_str()) <= 0)
    st = Status::NotFound(path + ": no attribute " + object + "@" + name);
  else if ((*attr = H5Aopen(obj.get(), name.c_str(), H5P_DEFAULT)) < 0)
    st = Status::IoError(path + ": cannot open attribute " + object + "@" + name);
  if (!st.ok()) H5Eclear2(H5E_DEFAULT);
  return st;
}

}  // namespace

Status H5File::ReadAttribute(const std::string& object, const std::string& name, double* v) const {
  Quiet();
  hid_t a = -1;
  Status st = OpenAttribute(id_, path_, object, name, &a);
  if (!st.ok()) return st;
  Handle attr(a, H5Aclose);
  if (H5Aread(attr.get(), H5T_NATIVE_DOUBLE, v) < 0) return Fail("cannot read attribute " + object + "@" + name);
  return Status::Ok();
}

Status H5File::ReadAttribute(const std::string& object, const std::string& name, int64_t* v) const {
  Quiet();
  hid_t a = -1;
  Status st = OpenAttribute(id_, path_, object, name, &a);
  if (!st.ok()) return st;
  Handle attr(a, H5Aclose);
  if (H5Aread(attr.get(), H5T_NATIVE_INT64, v) < 0) return Fail("cannot read attribute " + object + "@" + name);
  return Status::Ok();
}

Status H5File::ReadAttribute(const std::string& object, const std::string& name, std::string* v) const {
  Quiet();
  hid_t a = -1;
  Status st = OpenAttribute(id_, path_, object, name, &a);
  if (!st.ok()) return st;
  Handle attr(a, H5Aclose);
  Handle type(H5Aget_type(attr.get()), H5Tclose);
  if (H5Tget_class(type.get()) != H5T_STRING || H5Tis_variable_str(type.get()) > 0)
    return Status::IoError(path_ + ": attribute " + object + "@" + name + " is not a fixed-length string");
  std::string buf(H5Tget_size(type.get()), '\0');
  if (H5Aread(attr.get(), type.get(), buf.data()) < 0) return Fail("cannot read attribute " + object + "@" + name);
  buf.resize(std::strlen(buf.c_str()));
  *v = buf;
  return Status::Ok();
}

#define MUDCRACK_H5_INSTANTIATE(T)                                                                       \
  template Status H5File::Write<T>(const std::string&, const T*, const std::vector<uint64_t>&);      \
  template Status H5File::Read<T>(const std::string&, std::vector<T>*, std::vector<uint64_t>*) const;
MUDCRACK_H5_INSTANTIATE(double)
MUDCRACK_H5_INSTANTIATE(float)
MUDCRACK_H5_INSTANTIATE(int32_t)
MUDCRACK_H5_INSTANTIATE(int64_t)
MUDCRACK_H5_INSTANTIATE(uint8_t)
MUDCRACK_H5_INSTANTIATE(uint64_t)
#undef MUDCRACK_H5_INSTANTIATE

}  // namespace mudcrack
