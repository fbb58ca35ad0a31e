/*
 * fmu_state.h -- FMU state snapshots, the same for every FMU here.
 *
 * An fmi2FMUstate is an fmu_snapshot: its size and the serialised layout
 * itself, so that fmi2SerializeFMUstate is a copy and a deserialised state
 * is checked once. Each FMU defines its layout (arm_fmu/state.c,
 * pid/pid_state.c): a header, then its payload, every field written and
 * read through one function so that writing, reading and counting agree.
 * The header:
 *
 *   char magic[4], uint32 version, uint32 byte-order marker 0x01020304,
 *   uint32 total size, uint32 number of variables
 *
 * (native byte order, no pointers). fmi2FreeFMUstate,
 * fmi2SerializedFMUstateSize, fmi2SerializeFMUstate and
 * fmi2DeSerializeFMUstate are defined once, in fmu_common_fmi2.c.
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
fmu_snapshot *fmu_snapshot_slot(const fmu_base *b, const char *fn, fmi2FMUstate given, size_t size);

/* Checks a serialised layout: 0, or -1 with a message. */
typedef int (*fmu_state_check_fn)(const unsigned char *buf, size_t size, char *msg,
                                  size_t msg_size);

/* The work of fmi2DeSerializeFMUstate: checks the bytes with `check`, then
   copies them into *FMUstate (a new snapshot if NULL). Logs what fails. */
fmi2Status fmu_snapshot_from_bytes(const fmu_base *b, const char *fn, const fmi2Byte data[],
                                   size_t size, fmu_state_check_fn check, fmi2FMUstate *FMUstate);

/* Provided by each FMU, called by fmi2DeSerializeFMUstate of
   fmu_common_fmi2.c: checks a serialised layout (magic, version, size,
   contents). 0, or -1 with a message. */
int fmu_model_state_check(const unsigned char *buf, size_t size, char *msg, size_t msg_size);

/* The identity of a layout: what its header must say. */
typedef struct {
    const char *model; /* for messages: "not a <model> state" */
    char magic[4];
    uint32_t version;
    uint32_t count; /* number of variables */
} fmu_state_layout;

/* Writes (reading = 0) or reads n bytes of x. */
void fmu_state_io(fmu_buf *b, void *x, size_t n, int reading);

/* Starts counting the size of a layout (the header's bytes). */
void fmu_state_open_count(fmu_buf *b, const fmu_state_layout *layout);

/* Starts writing a layout of `size` bytes into buf (puts the header). */
void fmu_state_open_write(fmu_buf *b, const fmu_state_layout *layout, unsigned char *buf,
                          size_t size);

/* Starts reading: size must be `expected`; reads and checks the header
   (magic, byte order, version, size, variable count). 0, or -1 with msg. */
int fmu_state_open_read(fmu_buf *b, const fmu_state_layout *layout, const unsigned char *buf,
                        size_t size, size_t expected, char *msg, size_t msg_size);

/* After the payload: 0 if it was read whole and filled the buffer exactly. */
int fmu_state_close_read(const fmu_buf *b, char *msg, size_t msg_size);

/* 0 if s is one FMU_ST_* bit other than fatal, else -1 with msg. */
int fmu_state_check_fmi_state(uint32_t s, char *msg, size_t msg_size);

#ifdef __cplusplus
}
#endif

#endif /* FMU_STATE_H */
