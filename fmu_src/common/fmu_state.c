/* fmu_state.c -- snapshots and the header of serialised states (fmu_state.h). */
#include "fmu_state.h"

#include <stdio.h>
#include <string.h>

static const uint32_t BYTE_ORDER_MARK = 0x01020304u;

fmu_snapshot *fmu_snapshot_slot(const fmu_base *b, const char *fn, fmi2FMUstate given,
                                size_t size) {
    fmu_snapshot *s = (fmu_snapshot *)given;
    if (s != NULL && s->size != size) {
        fmu_log_status(b, fmi2Error, fn, "FMUstate of the wrong size");
        return NULL;
    }
    if (s == NULL) {
        s = (fmu_snapshot *)fmu_alloc(&b->cb, 1, sizeof(fmu_snapshot) + size);
        if (s == NULL) fmu_log_status(b, fmi2Error, fn, "out of memory");
        else s->size = size;
    }
    return s;
}

fmu_state_header fmu_state_header_make(const char magic[4], uint32_t version, size_t size,
                                       uint32_t count) {
    fmu_state_header h;
    memcpy(h.magic, magic, 4);
    h.version = version;
    h.byte_order = BYTE_ORDER_MARK;
    h.size = (uint32_t)size;
    h.count = count;
    return h;
}

void fmu_state_io(fmu_buf *b, void *x, size_t n, int reading) {
    if (reading) fmu_buf_get(b, x, n);
    else fmu_buf_put(b, x, n);
}

void fmu_state_header_io(fmu_buf *b, fmu_state_header *h, int reading) {
    fmu_state_io(b, h->magic, 4, reading);
    fmu_state_io(b, &h->version, sizeof h->version, reading);
    fmu_state_io(b, &h->byte_order, sizeof h->byte_order, reading);
    fmu_state_io(b, &h->size, sizeof h->size, reading);
    fmu_state_io(b, &h->count, sizeof h->count, reading);
}

int fmu_state_header_check(const fmu_state_header *h, const fmu_state_header *expected,
                           const char *model, char *msg, size_t msg_size) {
    if (memcmp(h->magic, expected->magic, 4) != 0) {
        snprintf(msg, msg_size, "not a %s state (bad magic)", model);
        return -1;
    }
    if (h->byte_order != BYTE_ORDER_MARK) {
        snprintf(msg, msg_size, "state written with another byte order");
        return -1;
    }
    if (h->version != expected->version || h->size != expected->size ||
        h->count != expected->count) {
        snprintf(msg, msg_size,
                 "state layout version %u (size %u, %u variables) does not match version %u "
                 "(size %u, %u variables)", (unsigned)h->version, (unsigned)h->size,
                 (unsigned)h->count, (unsigned)expected->version, (unsigned)expected->size,
                 (unsigned)expected->count);
        return -1;
    }
    return 0;
}
