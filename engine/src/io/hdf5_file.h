// H5File: a thin, Status-returning wrapper over the HDF5 C API (1.10) for whole-array datasets and
// scalar attributes, used by the result file and checkpoints. Datasets are row-major; non-empty ones
// are chunked with shuffle + deflate. HDF5's own error printing is silenced; a failure comes back as
// an IoError naming the file, the object and HDF5's innermost message. No HDF5 header leaks out, so
// tests and other engine code can read result files through it.
//
// Thread safety: one H5File per thread; the Debian library is built thread-safe, so several files may
// be written from different threads at once.
#ifndef MUDCRACK_IO_HDF5_FILE_H_
#define MUDCRACK_IO_HDF5_FILE_H_

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "mudcrack/status.h"

namespace mudcrack {

class H5File {
 public:
  // kCreate truncates an existing file. kCreateInMemory builds the file in memory (HDF5's core driver)
  // and Close() puts the whole image at path atomically and durably (a temporary, fsync, rename): a
  // failed write (a full disk) leaves neither a partial file nor HDF5 state behind, where a file on disk
  // whose close fails stays held inside the library.
  enum class Mode { kCreate, kCreateInMemory, kReadWrite, kRead };

  static Status Open(const std::string& path, Mode mode, std::unique_ptr<H5File>* out);
  ~H5File();
  H5File(const H5File&) = delete;
  H5File& operator=(const H5File&) = delete;

  // Flushes and closes (an in-memory file: writes its image to path); later calls fail. The destructor
  // closes silently when this was not called (an in-memory file is then discarded).
  Status Close();

  // Creates the group and any missing parents ("/a/b/c"); OK when it exists.
  Status CreateGroup(const std::string& path);
  // Unlinks a group or dataset (OK when absent).
  Status Remove(const std::string& path);
  // True when a link of that path exists (every parent too).
  bool Exists(const std::string& path) const;

  // Writes a new dataset of shape dims (row-major data, Π dims elements; dims empty: a scalar).
  // T: double, float, int32_t, int64_t, uint8_t, uint64_t. Fails when the dataset exists.
  template <typename T>
  Status Write(const std::string& path, const T* data, const std::vector<uint64_t>& dims);
  template <typename T>
  Status Write(const std::string& path, const std::vector<T>& data) {
    return Write(path, data.data(), {static_cast<uint64_t>(data.size())});
  }
  // Reads a whole dataset, converting to T; *dims gets its shape (may be null).
  template <typename T>
  Status Read(const std::string& path, std::vector<T>* data, std::vector<uint64_t>* dims = nullptr) const;
  Status Shape(const std::string& path, std::vector<uint64_t>* dims) const;

  // Scalar attributes on an existing object (group or dataset; "/" is the file's root). Writing
  // replaces an attribute of that name.
  Status WriteAttribute(const std::string& object, const std::string& name, double v);
  Status WriteAttribute(const std::string& object, const std::string& name, int64_t v);
  Status WriteAttribute(const std::string& object, const std::string& name, const std::string& v);
  Status ReadAttribute(const std::string& object, const std::string& name, double* v) const;
  Status ReadAttribute(const std::string& object, const std::string& name, int64_t* v) const;
  Status ReadAttribute(const std::string& object, const std::string& name, std::string* v) const;

  // Deflate level of datasets written from now on (0: contiguous and uncompressed; default 4).
  void set_compression(int level) { compression_ = level; }

  const std::string& path() const { return path_; }

  // How many files the HDF5 library holds open in this process (this class's and any it failed to
  // release): the leak check of the tests.
  static int64_t OpenFileCount();

 private:
  H5File(std::string path, int64_t id, bool in_memory) : path_(std::move(path)), id_(id), in_memory_(in_memory) {}
  Status Fail(const std::string& what) const;
  Status CloseInMemory();
  std::string path_;
  int64_t id_ = -1;  // hid_t
  bool in_memory_ = false;
  int compression_ = 4;
};

}  // namespace mudcrack

#endif  // MUDCRACK_IO_HDF5_FILE_H_
