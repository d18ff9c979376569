/* Private layout of an LMI problem, shared by the builder (lmi.c) and the CSDP adapter. */
#ifndef MLPV_LMI_IMPL_H
#define MLPV_LMI_IMPL_H

#include "mlpv/lmi.h"

/* One constraint block: F0 and the coefficient matrix of each variable that appears in it,
 * all dense size x size column-major with both triangles stored. */
typedef struct {
    int size;
    mlpv_lmi_sense sense;
    double *F0;
    int nterms, cap;
    int *var;      /* variable of term t, ascending order is not assumed */
    double **coef; /* coefficient matrix of term t */
    int last;      /* last term looked up: terms tend to be added in variable order */
} mlpv_lmi_blk;

struct mlpv_lmi {
    int nvars, cap_vars;
    double *c; /* objective */
    int nblocks, cap_blocks;
    mlpv_lmi_blk *blk;
};

/* Index of the term of `var` in block b, created (zero) when absent; -1 on ENOMEM. */
int mlpv__lmi_term(mlpv_lmi_blk *b, int var);

#endif
