/*
 * fmu_state.h -- FMU state snapshots, the same for every FMU here.
 *
 * An fmi2FMUstate is an fmu_snapshot: its size and the serialised layout
 * itself, so that fmi2SerializeFMUstate is a copy and a deserialised state
 * is checked once. Each FMU defines its layout (arm_fmu/state.c,
 * pid/pid_state.c): this header, then its payload, every field written and
 * read through one function so that writing, reading and counting agree:
 *
 *   char magic[4], uint32 version, uint32 byte-order marker 0x01020304,
 *   uint32 total size, uint32 number of variables
 *
 * (native byte order, no pointers). fmi2FreeFMUstate,
 * fmi2SerializedFMUstateSize and fmi2SerializeFMUstate are defined once, in
 * fmu_common_fmi2.c.
 */
#ifndef FMU_STATE_H
#define FMU_STATE_H

#include <stddef.h>
#include <stdint.h>

#include "fmu_common.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    size_t size;
    unsigned char data[1]; /* size bytes: the FMU's serialised layout */
} fmu_snapshot;

/* The snapshot to hold `size` bytes: `given` if it is not NULL (it must have
   that size), else a new one. NULL (logged) on a wrong size or no memory. */
fmu_snapshot *fmu_snapshot_slot(const fmu_base *b, const char *fn, fmi2FMUstate given,
                                size_t size);

typedef struct {
    char magic[4];
    uint32_t version, byte_order, size, count;
} fmu_state_header;

/* The header of a layout of `size` bytes with `count` variables. */
fmu_state_header fmu_state_header_make(const char magic[4], uint32_t version, size_t size,
                                       uint32_t count);

/* Writes (reading = 0) or reads n bytes of x. */
void fmu_state_io(fmu_buf *b, void *x, size_t n, int reading);
void fmu_state_header_io(fmu_buf *b, fmu_state_header *h, int reading);

/* 0 if a read header h is that of `expected`; else -1 and a message
   ("not a <model> state (bad magic)", another byte order, another version,
   size or variable count). */
int fmu_state_header_check(const fmu_state_header *h, const fmu_state_header *expected,
                           const char *model, char *msg, size_t msg_size);

#ifdef __cplusplus
}
#endif

#endif /* FMU_STATE_H */
