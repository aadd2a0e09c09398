/* engine/fx.c — the error buffer. */
#include "fx.h"

#include <stdarg.h>
#include <stdio.h>

int fx_errf(fx_err *e, int code, const char *fmt, ...)
{
    if (e) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(e->msg, sizeof e->msg, fmt, ap);
        va_end(ap);
    }
    return code;
}

int fx_exit_status(int code)
{
    if (code == FX_OK) return 0;
    if (code == FX_EINPUT) return 2;
    return 1;
}
