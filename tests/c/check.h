/*
 * check.h -- what the core's C tests share: a CHECK that counts failures and
 * goes on, and a deterministic generator (tests must not depend on libc's rand).
 * Each test file defines `static int failures = 0;` before including this.
 */
#ifndef ARM_TEST_CHECK_H
#define ARM_TEST_CHECK_H

#include <stdio.h>

#define CHECK(cond, ...)                                    \
    do {                                                    \
        if (!(cond)) {                                      \
            failures++;                                     \
            fprintf(stderr, "%s:%d: ", __FILE__, __LINE__); \
            fprintf(stderr, __VA_ARGS__);                   \
            fputc('\n', stderr);                            \
        }                                                   \
    } while (0)

/* Uniform in [lo, hi) from a 64-bit linear congruential state. */
static inline double uniform(unsigned long long *state, double lo, double hi)
{
    *state = *state * 6364136223846793005ULL + 1442695040888963407ULL;
    return lo + (hi - lo) * (double)(*state >> 11) / 9007199254740992.0;
}

#endif /* ARM_TEST_CHECK_H */
