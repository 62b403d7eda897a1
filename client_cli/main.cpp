// mudcrack CLI entry point (foundation placeholder): commands are not built yet; see issues 5 and 6.
#include <cstdio>
#include <cstring>

int main(int argc, char** argv) {
  for (int k = 1; k < argc; ++k)
    if (std::strcmp(argv[k], "--help") == 0 || std::strcmp(argv[k], "-h") == 0) {
      std::puts("mudcrack — run and submit desiccation-cracking cases (not built yet)");
      return 0;
    }
  std::fputs("mudcrack: no commands are built yet\n", stderr);
  return 1;
}
