/*
 * clock.h -- the benchmarks' clock: CPU time of the calling thread [s]. On a
 * shared machine a run that is descheduled for a while is not charged for the
 * wait, as wall-clock time would be; best-of-runs then removes the rest of
 * the disturbance (caches, a sibling hyperthread).
 */
#ifndef ARM_BENCH_CLOCK_H
#define ARM_BENCH_CLOCK_H

#include <time.h>

static inline double cpu_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

#endif /* ARM_BENCH_CLOCK_H */
