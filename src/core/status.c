/* Status descriptions and error-record helpers. */
#include <stdarg.h>
#include <stdio.h>

#include "internal.h"

const char *ch_status_string(int status)
{
    switch (status) {
    case CH_OK: return "ok";
    case CH_ENULL: return "a required pointer or callback is NULL";
    case CH_EDIM: return "dimension out of range";
    case CH_ESTEP: return "step size is zero, negative or non-finite";
    case CH_ENONFINITE: return "non-finite value (NaN or Inf)";
    case CH_EINERTIA: return "non-physical inertia";
    case CH_EZEROQUAT: return "zero quaternion";
    case CH_ENOTUNIT: return "quaternion is not unit";
    case CH_ENOMETHOD: return "no such method";
    case CH_EPARSE: return "scene file parse error";
    case CH_ECALLBACK: return "a callback failed";
    case CH_ENOMEM: return "out of memory";
    case CH_ENOCONV: return "implicit solve did not converge";
    case CH_EUNSUPPORTED: return "method not supported for this system";
    case CH_EIO: return "file could not be read or written";
    case CH_EINVAL: return "invalid argument";
    case CH_ECHECK: return "the system failed its self-check";
    case CH_ESINGULAR: return "singular linear system in the equations of motion";
    default: return "unknown status";
    }
}

ch_status ch_error_set(ch_error *err, ch_status status, const char *fmt, ...)
{
    if (err) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(err->message, sizeof err->message, fmt, ap);
        va_end(ap);
        err->status = status;
        err->field[0] = '\0';
    }
    return status;
}

ch_status ch_error_set_at(ch_error *err, ch_status status, const char *field, const char *fmt,
                          ...)
{
    if (err) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(err->message, sizeof err->message, fmt, ap);
        va_end(ap);
        err->status = status;
        snprintf(err->field, sizeof err->field, "%s", field ? field : "");
    }
    return status;
}
