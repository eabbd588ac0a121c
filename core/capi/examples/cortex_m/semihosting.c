/* conformance_io.h on a Cortex-M under QEMU (-semihosting-config enable=on): Arm semihosting
 * calls through `bkpt 0xab`, as the Rust firmware's cortex-m-semihosting makes them. Output
 * goes to the host's stdout through the ":tt" stream (SYS_OPEN with mode 4, "w", then
 * SYS_WRITE); SYS_EXIT ends QEMU with status 0 for ADP_Stopped_ApplicationExit and 1 for any
 * other reason (on AArch32 the reason is passed in r1 itself, not through a parameter block). */
#include <stdint.h>

#include "../conformance_io.h"

enum {
    SYS_OPEN = 0x01,
    SYS_WRITE = 0x05,
    SYS_EXIT = 0x18,
    OPEN_MODE_W = 4,
    ADP_STOPPED_APPLICATION_EXIT = 0x20026,
    ADP_STOPPED_RUN_TIME_ERROR = 0x20023,
};

static int32_t semihost(uint32_t op, const void *arg) {
    register uint32_t r0 __asm__("r0") = op;
    register const void *r1 __asm__("r1") = arg;
    __asm__ volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
    return (int32_t)r0;
}

/* The handle of ":tt" opened for writing, or -1 before the first write. */
static int32_t console = -1;

void io_write(const char *s) {
    if (console < 0) {
        static const char tt[] = ":tt";
        const uint32_t open_args[3] = {(uint32_t)(uintptr_t)tt, OPEN_MODE_W, sizeof tt - 1};
        console = semihost(SYS_OPEN, open_args);
        if (console < 0) return;
    }
    uint32_t len = 0;
    while (s[len]) ++len;
    const uint32_t write_args[3] = {(uint32_t)console, (uint32_t)(uintptr_t)s, len};
    semihost(SYS_WRITE, write_args);
}

void io_exit(int ok) {
    semihost(SYS_EXIT, (const void *)(uintptr_t)(ok ? ADP_STOPPED_APPLICATION_EXIT
                                                    : ADP_STOPPED_RUN_TIME_ERROR));
    for (;;) {
    }
}
