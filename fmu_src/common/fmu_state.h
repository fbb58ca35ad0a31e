/*
 * fmu_state.h -- FMU state snapshots, the same for every FMU here.
 *
 * An fmi2FMUstate is an fmu_snapshot: its size and the serialised layout
 * itself, so that fmi2SerializeFMUstate is a copy and a deserialised state
 * is checked once. Each FMU defines its layout (arm_fmu/state.c,
 * pid/pid_state.c): a header, then its payload, every field written and
 * read through one transfer function (fmu_state_layout) so that writing,
 * reading and counting agree. The header:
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

/* Checks a serialised state for the instance b: fmi2OK, or fmi2Error after
   logging why (as fn). */
typedef fmi2Status (*fmu_state_check_fn)(const fmu_base *b, const char *fn,
                                         const unsigned char *buf, size_t size);

/* A check that writes its reasons into msg (0, or -1 with one reason per
   line) as an fmu_state_check_fn's answer: fmi2OK, or fmi2Error with each
   line logged. */
fmi2Status fmu_state_check_lines(const fmu_base *b, const char *fn, int check_result,
                                 const char *msg);

/* The work of fmi2DeSerializeFMUstate: checks the bytes with `check`, then
   copies them into *FMUstate (a new snapshot if NULL). Logs what fails. */
fmi2Status fmu_snapshot_from_bytes(const fmu_base *b, const char *fn, const fmi2Byte data[],
                                   size_t size, fmu_state_check_fn check, fmi2FMUstate *FMUstate);

/* Provided by each FMU, called by fmi2DeSerializeFMUstate of
   fmu_common_fmi2.c: checks a serialised state (magic, version, size,
   contents) as fmi2SetFMUstate would. An fmu_state_check_fn. */
fmi2Status fmu_model_state_check(const fmu_base *b, const char *fn, const unsigned char *buf,
                                 size_t size);

/* Writes (reading = 0) or reads (reading = 1) every field of an FMU's
   payload, in layout order, through fmu_state_io: one function, so that
   writing, reading and counting agree by construction. */
typedef void (*fmu_state_transfer_fn)(fmu_buf *b, void *payload, int reading);

/* A layout: what its header must say, and its payload. */
typedef struct {
    const char *model; /* for messages: "not a <model> state" */
    char magic[4];
    uint32_t version;
    uint32_t count;      /* number of variables */
    size_t payload_size; /* sizeof the payload struct that transfer takes */
    fmu_state_transfer_fn transfer;
} fmu_state_layout;

/* Writes (reading = 0) or reads n bytes of x. */
void fmu_state_io(fmu_buf *b, void *x, size_t n, int reading);

/* The serialised size of a layout (header and payload; the payload's
   values do not matter, it is only read). */
size_t fmu_state_size(const fmu_state_layout *layout, void *payload);

/* Serialises payload into buf, which must have fmu_state_size bytes: 0, or -1. */
int fmu_state_write(const fmu_state_layout *layout, void *payload, unsigned char *buf, size_t size);

/* Deserialises buf into payload (zeroed first), checking the size, the
   header (magic, byte order, version, size, variable count) and that the
   payload fills the buffer exactly. 0, or -1 with msg. */
int fmu_state_read(const fmu_state_layout *layout, void *payload, const unsigned char *buf,
                   size_t size, char *msg, size_t msg_size);

/* The work of fmi2GetFMUstate once the FMU has its payload: serialises it
   into *FMUstate (reused if not NULL, else a new snapshot). Logs what fails. */
fmi2Status fmu_snapshot_take(const fmu_base *b, const char *fn, const fmu_state_layout *layout,
                             void *payload, fmi2FMUstate *FMUstate);

/* 0 if s is one FMU_ST_* bit other than fatal, else -1 with msg. */
int fmu_state_check_fmi_state(uint32_t s, char *msg, size_t msg_size);

#ifdef __cplusplus
}
#endif

#endif /* FMU_STATE_H */
