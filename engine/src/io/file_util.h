// File helpers for the output writers: making and checking an output directory, joining paths,
// replacing a file atomically (write a temporary beside it, then rename), each reporting a Status, and
// reading a file back whole.
#ifndef MUDCRACK_IO_FILE_UTIL_H_
#define MUDCRACK_IO_FILE_UTIL_H_

#include <string>
#include <string_view>

#include "mudcrack/status.h"

namespace mudcrack {

// Creates dir (and parents) when missing; IoError when it cannot, when dir names a non-directory,
// or when files cannot be created in it.
Status EnsureDirectory(const std::string& dir);

std::string JoinPath(const std::string& dir, const std::string& name);

// A temporary name beside `path` unique to this process and call ("path.tmp-<pid>-<n>").
std::string TemporaryPathFor(const std::string& path);

// kSynced: the data reach the disk (fsync) before the rename, so a crash of the machine leaves the old
// file or the whole new one (checkpoints); kBuffered leaves that to the kernel (a crash of the process
// alone loses nothing either way).
enum class Durability { kBuffered, kSynced };

// Writes `content` to `path` through a temporary file and a rename, so readers see the old file or
// the new one, never a part. On any failure (a full disk) the temporary file is removed.
Status WriteFileAtomically(const std::string& path, std::string_view content,
                           Durability durability = Durability::kBuffered);

// The whole file as text; "" when it cannot be read.
std::string ReadWholeFile(const std::string& path);

// Renames `from` over `to` (same directory), removing `from` when the rename fails.
Status ReplaceFile(const std::string& from, const std::string& to);

}  // namespace mudcrack

#endif  // MUDCRACK_IO_FILE_UTIL_H_
