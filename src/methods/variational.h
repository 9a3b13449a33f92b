/* Private: the properties of the variational family, shared by its descriptors and by the
 * compositions built on them (registry.h). */
#ifndef CH_VARIATIONAL_H
#define CH_VARIATIONAL_H

#include "chetayev/method.h"

#define CH_LGVI_FLAGS                                                                          \
    (CH_METHOD_SYMMETRIC | CH_METHOD_SYMPLECTIC | CH_METHOD_GROUP | CH_METHOD_MOMENTUM)
#define CH_LGVI_NEEDS (CH_NEED_EXP_ACTION | CH_NEED_CONSTANT_STRUCTURE | CH_NEED_MECHANICAL)
#define CH_GAUSS_FLAGS (CH_METHOD_SYMMETRIC | CH_METHOD_QUADRATIC)
#define CH_GAUSS_NEEDS 0u

#endif
