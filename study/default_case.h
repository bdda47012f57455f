/* The built-in case: share/cases/paper.cfg, embedded at build time. */
#ifndef SHOCKOPT_DEFAULT_CASE_H
#define SHOCKOPT_DEFAULT_CASE_H
extern const char shockopt_default_case[];
#endif
