// SPDX-License-Identifier: MIT
// LD_PRELOAD heap-allocation counter: counts every malloc/calloc/realloc/memalign family
// call of the process and writes the total to $LRNAV_ALLOC_COUNT_FILE (or stderr) at exit.
// Used to check from outside the code that a steady-state run allocates nothing: two runs of
// different length must report the same count.
#define _GNU_SOURCE
#include <stdatomic.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

extern void* __libc_malloc(size_t);
extern void* __libc_calloc(size_t, size_t);
extern void* __libc_realloc(void*, size_t);
extern void* __libc_memalign(size_t, size_t);
extern void __libc_free(void*);

static atomic_ulong g_allocs;

void* malloc(size_t n) { atomic_fetch_add(&g_allocs, 1); return __libc_malloc(n); }
void* calloc(size_t a, size_t b) { atomic_fetch_add(&g_allocs, 1); return __libc_calloc(a, b); }
void* realloc(void* p, size_t n) { atomic_fetch_add(&g_allocs, 1); return __libc_realloc(p, n); }
void free(void* p) { __libc_free(p); }
void* memalign(size_t al, size_t n) { atomic_fetch_add(&g_allocs, 1); return __libc_memalign(al, n); }
void* aligned_alloc(size_t al, size_t n) { atomic_fetch_add(&g_allocs, 1); return __libc_memalign(al, n); }
int posix_memalign(void** out, size_t al, size_t n) {
  atomic_fetch_add(&g_allocs, 1);
  void* p = __libc_memalign(al, n);
  if (!p) return 12;  // ENOMEM
  *out = p;
  return 0;
}

__attribute__((destructor)) static void report(void) {
  const char* path = getenv("LRNAV_ALLOC_COUNT_FILE");
  FILE* f = path ? fopen(path, "w") : NULL;
  unsigned long n = atomic_load(&g_allocs);
  if (f) {
    fprintf(f, "%lu\n", n);
    fclose(f);
  } else {
    fprintf(stderr, "alloc_count: %lu allocations\n", n);
  }
}
