/* MLPV_API marks what libmlpv.so exports: everything else in the library is hidden
 * (built with -fvisibility=hidden), so internal functions are no part of the ABI. */
#ifndef MLPV_API_H
#define MLPV_API_H

#if defined(__GNUC__) || defined(__clang__)
#define MLPV_API __attribute__((visibility("default")))
#else
#define MLPV_API
#endif

#endif
