/* Private: matio, loaded when a .mat file is first read or written, not when mlpv starts.
 * matio pulls in HDF5, curl, gnutls and Kerberos (30 of the command's 55 libraries): linked
 * directly they cost every mlpv process about 16 ms of start-up on this machine, 45 % of
 * `mlpv --version` (bench/README.md). A file that uses matio includes this header instead
 * of <matio.h>: the types and constants are matio's own, and each Mat_* function below is
 * mlpv's wrapper, which loads the library on its first call (dlopen of MLPV_MATIO_SONAME,
 * found at configure time) and fails as matio would (NULL, or -1) when it cannot be loaded;
 * mlpv__matio_error() then says why. Thread-safe. */
#ifndef MLPV_MATIO_LAZY_H
#define MLPV_MATIO_LAZY_H

#include <matio.h>

/* NULL when matio is loaded (or could be), else why it cannot be: for messages. */
const char *mlpv__matio_error(void);

mat_t *mlpv__Mat_Open(const char *matname, int mode);
mat_t *mlpv__Mat_CreateVer(const char *matname, const char *hdr_str, enum mat_ft ver);
int mlpv__Mat_Close(mat_t *mat);
matvar_t *mlpv__Mat_VarCreate(const char *name, enum matio_classes class_type,
                              enum matio_types data_type, int rank, size_t *dims, void *data, int opt);
void mlpv__Mat_VarFree(matvar_t *matvar);
matvar_t *mlpv__Mat_VarGetCell(matvar_t *matvar, int index);
matvar_t *mlpv__Mat_VarRead(mat_t *mat, const char *name);
matvar_t *mlpv__Mat_VarReadInfo(mat_t *mat, const char *name);
matvar_t *mlpv__Mat_VarReadNextInfo(mat_t *mat);
matvar_t *mlpv__Mat_VarSetCell(matvar_t *matvar, int index, matvar_t *cell);
int mlpv__Mat_VarWrite(mat_t *mat, matvar_t *matvar, enum matio_compression compress);

#define Mat_Open mlpv__Mat_Open
#define Mat_CreateVer mlpv__Mat_CreateVer
#define Mat_Close mlpv__Mat_Close
#define Mat_VarCreate mlpv__Mat_VarCreate
#define Mat_VarFree mlpv__Mat_VarFree
#define Mat_VarGetCell mlpv__Mat_VarGetCell
#define Mat_VarRead mlpv__Mat_VarRead
#define Mat_VarReadInfo mlpv__Mat_VarReadInfo
#define Mat_VarReadNextInfo mlpv__Mat_VarReadNextInfo
#define Mat_VarSetCell mlpv__Mat_VarSetCell
#define Mat_VarWrite mlpv__Mat_VarWrite

#endif
