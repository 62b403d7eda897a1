// The daemon's log line format: "<time> <level> <message>", the message escaped and bounded
// (DisplayText, 4096 bytes), so a user's string in a message — a job name, a case value echoed in an
// error, a user name — can neither start a forged log line (newline), nor carry NUL or terminal escape
// sequences, nor make one line of 100 kB.
#ifndef MUDCRACK_SERVER_LOG_FORMAT_H_
#define MUDCRACK_SERVER_LOG_FORMAT_H_

#include <memory>

#include <spdlog/formatter.h>

namespace mudcrack::server {

constexpr size_t kMaxLogMessageBytes = 4096;

// A formatter for every sink of the daemon's logger.
std::unique_ptr<spdlog::formatter> SafeLogFormatter();

}  // namespace mudcrack::server

#endif  // MUDCRACK_SERVER_LOG_FORMAT_H_
