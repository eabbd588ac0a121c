/* conformance_io.h on a host: stdout and exit(). */
#include <stdio.h>
#include <stdlib.h>

#include "conformance_io.h"

void io_write(const char *s) { fputs(s, stdout); }

void io_exit(int ok) {
    fflush(stdout);
    exit(ok ? 0 : 1);
}
