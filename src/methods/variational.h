/* Private: the properties of the variational family, shared by its descriptors and by the
 * compositions built on them (registry.h). */
#ifndef CH_VARIATIONAL_H
#define CH_VARIATIONAL_H

#include "chetayev/method.h"

#define CH_LGVI_FLAGS                                                                          \
    (CH_METHOD_SYMMETRIC | CH_METHOD_SYMPLECTIC | CH_METHOD_GROUP | CH_METHOD_MOMENTUM)
/* The discrete Euler-Poincare equations use ad from c_rs^m and move x by the exp action
 * (Bou-Rabee & Marsden 2009): both checked when a stepper is created. */
#define CH_LGVI_NEEDS                                                                          \
    (CH_NEED_EXP_ACTION | CH_NEED_CONSTANT_STRUCTURE | CH_NEED_MECHANICAL |                    \
     CH_NEED_LIE_ALGEBRA | CH_NEED_EXP_FLOW)
#define CH_GAUSS_FLAGS (CH_METHOD_SYMMETRIC | CH_METHOD_QUADRATIC)
#define CH_GAUSS_NEEDS 0u

#endif
