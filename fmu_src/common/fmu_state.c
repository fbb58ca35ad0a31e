/* fmu_state.c -- snapshots and the header of serialised states (fmu_state.h). */
#include "fmu_state.h"

#include <stdio.h>
#include <string.h>

static const uint32_t BYTE_ORDER_MARK = 0x01020304u;

typedef struct {
    char magic[4];
    uint32_t version, byte_order, size, count;
} header;

fmu_snapshot *fmu_snapshot_slot(const fmu_base *b, const char *fn, fmi2FMUstate given, size_t size)
{
    fmu_snapshot *s = (fmu_snapshot *)given;
    if (s != NULL && s->size != size) {
        fmu_log_status(b, fmi2Error, fn, "FMUstate of the wrong size");
        return NULL;
    }
    if (s == NULL) {
        s = (fmu_snapshot *)fmu_alloc(&b->cb, 1, sizeof(fmu_snapshot) + size);
        if (s == NULL)
            fmu_log_status(b, fmi2Error, fn, "out of memory");
        else
            s->size = size;
    }
    return s;
}

fmi2Status fmu_state_check_lines(const fmu_base *b, const char *fn, int check_result,
                                 const char *msg)
{
    if (check_result == 0) return fmi2OK;
    fmu_log_lines(b, fn, "", msg); /* one log line per line of msg */
    return fmi2Error;
}

fmi2Status fmu_snapshot_from_bytes(const fmu_base *b, const char *fn, const fmi2Byte data[],
                                   size_t size, fmu_state_check_fn check, fmi2FMUstate *FMUstate)
{
    fmu_snapshot *s;
    if (data == NULL || FMUstate == NULL) {
        fmu_log_status(b, fmi2Error, fn, "NULL argument");
        return fmi2Error;
    }
    if (check(b, fn, (const unsigned char *)data, size) != fmi2OK) return fmi2Error;
    s = fmu_snapshot_slot(b, fn, *FMUstate, size);
    if (s == NULL) return fmi2Error;
    memcpy(s->data, data, size);
    *FMUstate = s;
    return fmi2OK;
}

void fmu_state_io(fmu_buf *b, void *x, size_t n, int reading)
{
    if (reading)
        fmu_buf_get(b, x, n);
    else
        fmu_buf_put(b, x, n);
}

static header expected_header(const fmu_state_layout *layout, size_t size)
{
    header h;
    memcpy(h.magic, layout->magic, 4);
    h.version = layout->version;
    h.byte_order = BYTE_ORDER_MARK;
    h.size = (uint32_t)size;
    h.count = layout->count;
    return h;
}

static void header_io(fmu_buf *b, header *h, int reading)
{
    fmu_state_io(b, h->magic, 4, reading);
    fmu_state_io(b, &h->version, sizeof h->version, reading);
    fmu_state_io(b, &h->byte_order, sizeof h->byte_order, reading);
    fmu_state_io(b, &h->size, sizeof h->size, reading);
    fmu_state_io(b, &h->count, sizeof h->count, reading);
}

static void open_buf(fmu_buf *b, unsigned char *data, size_t size)
{
    b->data = data;
    b->size = size;
    b->pos = 0;
    b->ok = 1;
}

size_t fmu_state_size(const fmu_state_layout *layout, void *payload)
{
    fmu_buf b;
    header h = expected_header(layout, 0);
    open_buf(&b, NULL, 0);
    header_io(&b, &h, 0);
    layout->transfer(&b, payload, 0);
    return b.pos;
}

int fmu_state_write(const fmu_state_layout *layout, void *payload, unsigned char *buf, size_t size)
{
    fmu_buf b;
    header h = expected_header(layout, size);
    if (size != fmu_state_size(layout, payload)) return -1;
    open_buf(&b, buf, size);
    header_io(&b, &h, 0);
    layout->transfer(&b, payload, 0);
    return b.ok && b.pos == size ? 0 : -1;
}

/* Reads and checks the header. 0, or -1 with msg. */
static int read_header(fmu_buf *b, const fmu_state_layout *layout, char *msg, size_t msg_size)
{
    const header want = expected_header(layout, b->size);
    header h;
    header_io(b, &h, 1);
    if (memcmp(h.magic, want.magic, 4) != 0) {
        snprintf(msg, msg_size, "not a %s state (bad magic)", layout->model);
        return -1;
    }
    if (h.byte_order != BYTE_ORDER_MARK) {
        snprintf(msg, msg_size, "state written with another byte order");
        return -1;
    }
    if (h.version != want.version || h.size != want.size || h.count != want.count) {
        snprintf(msg, msg_size,
                 "state layout version %u (size %u, %u variables) does not match version %u "
                 "(size %u, %u variables)",
                 (unsigned)h.version, (unsigned)h.size, (unsigned)h.count, (unsigned)want.version,
                 (unsigned)want.size, (unsigned)want.count);
        return -1;
    }
    return 0;
}

int fmu_state_read(const fmu_state_layout *layout, void *payload, const unsigned char *buf,
                   size_t size, char *msg, size_t msg_size)
{
    fmu_buf b;
    size_t expected;
    memset(payload, 0, layout->payload_size);
    expected = fmu_state_size(layout, payload);
    if (buf == NULL || size != expected) {
        snprintf(msg, msg_size, "serialised state of %lu bytes: expected %lu", (unsigned long)size,
                 (unsigned long)expected);
        return -1;
    }
    open_buf(&b, (unsigned char *)(uintptr_t)buf, size); /* only read */
    if (read_header(&b, layout, msg, msg_size) != 0) return -1;
    layout->transfer(&b, payload, 1);
    if (b.ok && b.pos == b.size) return 0;
    snprintf(msg, msg_size, "truncated state");
    return -1;
}

fmi2Status fmu_snapshot_take(const fmu_base *b, const char *fn, const fmu_state_layout *layout,
                             void *payload, fmi2FMUstate *FMUstate)
{
    const size_t size = fmu_state_size(layout, payload);
    fmu_snapshot *s;
    if (FMUstate == NULL) {
        fmu_log_status(b, fmi2Error, fn, "NULL FMUstate");
        return fmi2Error;
    }
    s = fmu_snapshot_slot(b, fn, *FMUstate, size);
    if (s == NULL) return fmi2Error;
    if (fmu_state_write(layout, payload, s->data, size) != 0) {
        if (*FMUstate == NULL) fmu_free(&b->cb, s);
        fmu_log_status(b, fmi2Error, fn, "state layout overflow");
        return fmi2Error;
    }
    *FMUstate = s;
    return fmi2OK;
}

int fmu_state_check_fmi_state(uint32_t s, char *msg, size_t msg_size)
{
    if ((s & FMU_ST_ANY_NONFATAL) != 0 && (s & (s - 1)) == 0) return 0;
    snprintf(msg, msg_size, "invalid FMI state %u in the saved state", (unsigned)s);
    return -1;
}
