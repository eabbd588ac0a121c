/* The two things the conformance program needs from its platform: writing text and ending.
 * host_io.c implements them with stdio, cortex_m/semihosting.c with Arm semihosting. */
#ifndef CONFORMANCE_IO_H
#define CONFORMANCE_IO_H

/* Writes the NUL-terminated string `s` to the program's output. */
void io_write(const char *s);

/* Ends the program: exit status 0 when `ok` is non-zero, 1 otherwise. */
void io_exit(int ok);

#endif
