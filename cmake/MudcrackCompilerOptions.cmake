# Warnings, sanitizers and optimisation flags shared by every mudcrack target (via mudcrack_options).
add_library(mudcrack_options INTERFACE)
target_compile_options(mudcrack_options INTERFACE
  -Wall -Wextra -Wpedantic -Wno-unused-parameter
  $<$<CONFIG:Release>:-O3>)
if(MUDCRACK_NATIVE)
  target_compile_options(mudcrack_options INTERFACE -march=native)
endif()
if(MUDCRACK_SANITIZE)
  # -Wno-maybe-uninitialized: GCC's manual warns that sanitizers raise the rate of false positives of that
  # warning; with them, GCC 12 reports std::function members inside libstdc++'s <regex> (included through
  # httplib.h) as maybe uninitialized. The plain build keeps the warning.
  set(MUDCRACK_SANITIZE_FLAGS -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined
      -Wno-maybe-uninitialized)
  if(MUDCRACK_SANITIZE_ENGINE)
    target_compile_options(mudcrack_options INTERFACE ${MUDCRACK_SANITIZE_FLAGS})
  else()
    # every target but the engine library, whose objects are then those of a plain build; the linked
    # programs carry the runtime, which still intercepts the engine's allocations
    target_compile_options(mudcrack_options INTERFACE
      "$<$<NOT:$<STREQUAL:$<TARGET_PROPERTY:NAME>,mudcrack_engine>>:${MUDCRACK_SANITIZE_FLAGS}>")
  endif()
  target_link_options(mudcrack_options INTERFACE -fsanitize=address,undefined)
endif()
