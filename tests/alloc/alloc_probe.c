// SPDX-License-Identifier: MIT
// Test program for alloc_count: allocates argv[1] times.
#include <stdlib.h>
int main(int argc, char** argv) {
  int n = argc > 1 ? atoi(argv[1]) : 0;
  for (int i = 0; i < n; ++i) {
    volatile char* p = malloc(16);
    p[0] = 1;
    free((void*)p);
  }
  return 0;
}
