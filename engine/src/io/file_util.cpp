// File helpers: output directories, atomic replacement (see file_util.h).
#include "io/file_util.h"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

namespace mudcrack {

Status EnsureDirectory(const std::string& dir) {
  if (dir.empty()) return Status::InvalidArgument("output directory: empty path");
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    return Status::IoError("output directory " + dir + ": exists and is not a directory");
  fs::create_directories(dir, ec);
  if (ec) return Status::IoError("output directory " + dir + ": cannot create it (" + ec.message() + ")");
  if (!fs::is_directory(dir, ec)) return Status::IoError("output directory " + dir + ": is not a directory");
  // a probe file proves that files can be made there (permissions, read-only mounts)
  const std::string probe = TemporaryPathFor(JoinPath(dir, ".write-probe"));
  std::FILE* f = std::fopen(probe.c_str(), "wb");
  if (f == nullptr)
    return Status::IoError("output directory " + dir + ": cannot create files in it (" + std::strerror(errno) + ")");
  std::fclose(f);
  std::remove(probe.c_str());
  return Status::Ok();
}

std::string JoinPath(const std::string& dir, const std::string& name) {
  if (dir.empty()) return name;
  if (dir.back() == '/') return dir + name;
  return dir + "/" + name;
}

std::string TemporaryPathFor(const std::string& path) {
  static std::atomic<long> counter{0};
  return path + ".tmp-" + std::to_string(static_cast<long>(::getpid())) + "-" + std::to_string(counter++);
}

Status ReplaceFile(const std::string& from, const std::string& to) {
  if (std::rename(from.c_str(), to.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(from.c_str());
    return Status::IoError(to + ": cannot replace it (" + why + ")");
  }
  return Status::Ok();
}

Status WriteFileAtomically(const std::string& path, std::string_view content, Durability durability) {
  const std::string tmp = TemporaryPathFor(path);
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (f == nullptr) return Status::IoError(path + ": cannot write (" + std::strerror(errno) + ")");
  const size_t n = std::fwrite(content.data(), 1, content.size(), f);
  const bool flushed = std::fflush(f) == 0;
  const bool synced = durability == Durability::kBuffered || ::fsync(::fileno(f)) == 0;
  const bool closed = std::fclose(f) == 0;
  if (n != content.size() || !flushed || !synced || !closed) {
    std::remove(tmp.c_str());
    return Status::IoError(path + ": short write (disk full?)");
  }
  return ReplaceFile(tmp, path);
}

std::string ReadWholeFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace mudcrack
