/* Shared helpers for the cmocka suites. */
#ifndef SHOCKOPT_TEST_UTIL_H
#define SHOCKOPT_TEST_UTIL_H

#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include <cmocka.h>

/* |a - b| <= rtol |b| + atol, with both values in the failure message. */
#define assert_close(a, b, rtol, atol)                                                             \
    do {                                                                                           \
        double a_ = (a), b_ = (b);                                                                 \
        if (!(fabs(a_ - b_) <= (rtol)*fabs(b_) + (atol)))                                          \
            fail_msg("%s = %.12g, expected %s = %.12g (rtol %g, atol %g)", #a, a_, #b, b_,         \
                     (double)(rtol), (double)(atol));                                              \
    } while (0)

#endif
