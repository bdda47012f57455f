/* rng — small, platform-independent random streams (splitmix64 seeding a
 * xoshiro256** generator).  Streams are derived from (seed, a, b) so that,
 * e.g., each offspring of each generation has its own stream and a run does
 * not depend on the order in which anything else drew numbers. */
#ifndef OPT_RNG_H
#define OPT_RNG_H

#include <stdint.h>

typedef struct {
    uint64_t s[4];
} opt_rng_t;

static inline uint64_t opt_splitmix64(uint64_t *x)
{
    uint64_t z = (*x += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
}

static inline void opt_rng_seed(opt_rng_t *r, uint64_t seed, uint64_t a, uint64_t b)
{
    uint64_t x = seed ^ (a * 0xD1B54A32D192ED03ULL) ^ (b * 0xABC98388FB8FAC03ULL);
    for (int i = 0; i < 4; i++)
        r->s[i] = opt_splitmix64(&x);
}

static inline uint64_t opt_rng_next(opt_rng_t *r)
{
    uint64_t *s = r->s;
    uint64_t x = s[1] * 5, result = ((x << 7) | (x >> 57)) * 9; /* xoshiro256** */
    uint64_t t = s[1] << 17;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = (s[3] << 45) | (s[3] >> 19);
    return result;
}

/* uniform in [0, 1) */
static inline double opt_rng_uniform(opt_rng_t *r)
{
    return (double)(opt_rng_next(r) >> 11) * (1.0 / 9007199254740992.0);
}

/* uniform integer in [0, n) */
static inline int opt_rng_int(opt_rng_t *r, int n)
{
    return (int)(opt_rng_uniform(r) * n);
}

#endif
