// DisplayText: any string from a user made safe to print, log or echo in an error — control characters
// escaped (newline as \n, NUL as \0, ESC and the rest of C0, DEL and the C1 controls as \xNN), so no
// value can forge a log line, move a terminal's cursor or cut a C string short; and bounded: a text
// over `max_bytes` keeps its first max_bytes (at a UTF-8 boundary) and ends "… (N bytes)", N the
// original length. Shared by the case resolver's messages, the daemon and the CLI.
#ifndef MUDCRACK_PROTO_CONVERT_DISPLAY_TEXT_H_
#define MUDCRACK_PROTO_CONVERT_DISPLAY_TEXT_H_

#include <cstddef>
#include <string>
#include <string_view>

namespace mudcrack {

std::string DisplayText(std::string_view text, size_t max_bytes = 300);

}  // namespace mudcrack

#endif  // MUDCRACK_PROTO_CONVERT_DISPLAY_TEXT_H_
