# Warnings, sanitizers and optimisation flags shared by every mudcrack target (via mudcrack_options).
add_library(mudcrack_options INTERFACE)
target_compile_options(mudcrack_options INTERFACE
  -Wall -Wextra -Wpedantic -Wno-unused-parameter
  $<$<CONFIG:Release>:-O3>)
if(MUDCRACK_NATIVE)
  target_compile_options(mudcrack_options INTERFACE -march=native)
endif()
if(MUDCRACK_SANITIZE)
  target_compile_options(mudcrack_options INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(mudcrack_options INTERFACE -fsanitize=address,undefined)
endif()
