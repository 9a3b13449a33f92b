/* Status codes shared by every part of the library. */
#ifndef CHETAYEV_STATUS_H
#define CHETAYEV_STATUS_H

#ifdef __cplusplus
extern "C" {
#endif
#include "chetayev/api_begin.h"

/* Every library call that can fail returns one of these. CH_OK is zero; failures are negative
 * and each rejected-input class has its own code, so a caller can branch without parsing text. */
typedef enum ch_status {
    CH_OK = 0,
    CH_ENULL = -1,         /* a required pointer or callback is NULL */
    CH_EDIM = -2,          /* a dimension (n, k, table size) is out of range */
    CH_ESTEP = -3,         /* step h zero or non-finite (negative where h > 0 is required) */
    CH_ENONFINITE = -4,    /* NaN or Inf in a state, parameter or result */
    CH_EINERTIA = -5,      /* non-positive inertia or one violating the triangle inequality */
    CH_EZEROQUAT = -6,     /* the quaternion is zero (no attitude) */
    CH_ENOTUNIT = -7,      /* the quaternion is not unit beyond 1e-12 */
    CH_ENOMETHOD = -8,     /* no method of that name */
    CH_EPARSE = -9,        /* a scene file line could not be read */
    CH_ECALLBACK = -10,    /* a user callback returned non-zero */
    CH_ENOMEM = -11,       /* allocation failed */
    CH_ENOCONV = -12,      /* an implicit solve did not converge */
    CH_EUNSUPPORTED = -13, /* the method needs a capability the system does not declare */
    CH_EIO = -14,          /* a file could not be opened, read or written */
    CH_EINVAL = -15,       /* any other invalid argument (message says which) */
    CH_ECHECK = -16,       /* a system failed its self-check (message names check and figure) */
    CH_ESINGULAR = -17     /* a linear system of the equations of motion is singular there */
} ch_status;

/* A short constant English description of a status, never NULL. */
const char *ch_status_string(int status);

#include "chetayev/api_end.h"
#ifdef __cplusplus
}
#endif
#endif
