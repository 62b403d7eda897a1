// mudcrackd entry point (foundation placeholder): the daemon is not built yet; see issue 6.
#include <cstdio>
#include <cstring>

int main(int argc, char** argv) {
  for (int k = 1; k < argc; ++k)
    if (std::strcmp(argv[k], "--help") == 0 || std::strcmp(argv[k], "-h") == 0) {
      std::puts("mudcrackd — the mudcrack simulation daemon (not built yet)");
      return 0;
    }
  std::fputs("mudcrackd: the daemon is not built yet\n", stderr);
  return 1;
}
