/* The LPV form: the frozen generalized plant (A, B, C, D)(zeta, zetadot) for a choice of
 * input and output channels (SPEC "Channels for analyze"), and its split into an LTI outer
 * plant closed by the memoryless blocks Gamma(zeta), Gamma'(zeta) of the paper's Figure 2.
 *
 * State x = [s (continuum, 2N); vehicle states in vehicle order], the SPEC realization.
 * Inputs (one column per contact j = 1..m unless said otherwise):
 *   d      force on the structure at contact j (N, downward): x' += bw(zeta_j) d_j; the
 *          vehicles do not feel it (the paper's d_i of Eq. 14, where gravity enters)
 *   dK     the same at contact K only (1-based)
 *   road   road elevation rate dh/dt under contact j (m/s, upward): u'_j -= hdot_j
 * Outputs:
 *   w@X, v@X   bridge deflection / velocity at X: cw(X).s, cv(X).s
 *   a@X        bridge acceleration cv(X).s' (C = cv(X)' A_s, D = cv(X)' B_s: a force input
 *              accelerates the bridge at once)
 *   W          dynamic contact force of every contact, y_j = C_v x_v + D_v u' (without the
 *              static share d_j); u'_j = g_j.s - hdot_j, g_j = cv(zeta_j) + zetadot_j cx(zeta_j)
 *   susp       suspension stroke of every vehicle that has one (sprung_mass: e, quarter_car:
 *              e_s; a vehicle with neither is skipped), one row each
 * See docs/lpv_form.md. */
#ifndef MLPV_LPV_H
#define MLPV_LPV_H

/* The lpv layer's header: the library's lower layers must not include it (the build
 * defines MLPV_LAYER for each layer; docs/architecture.md). */
#if defined(MLPV_LAYER) && MLPV_LAYER < MLPV_LAYER_LPV
#error "mlpv/lpv.h belongs to a higher layer than the file that includes it"
#endif

#include "mlpv/api.h"
#include "mlpv/plant.h"
#include "mlpv/ss.h"

#ifdef __cplusplus
extern "C" {
#endif

enum { MLPV_IN_FORCE = 0, MLPV_IN_ROAD = 1 };
enum { MLPV_OUT_W = 0, MLPV_OUT_V = 1, MLPV_OUT_A = 2, MLPV_OUT_FORCE = 3, MLPV_OUT_SUSP = 4 };

/* Channel names expanded to one entry per column (inputs) and row (outputs). */
typedef struct {
    int nu, ny;
    int *in_kind;                 /* nu: MLPV_IN_* */
    int *in_contact;              /* nu: contact, 0-based */
    int *out_kind;                /* ny: MLPV_OUT_* */
    int *out_index;               /* ny: contact (W), state of x (susp), -1 for bridge outputs */
    double *out_x;                /* ny: bridge point (w, v, a), NAN otherwise */
    char (*uname)[MLPV_NAME_LEN]; /* "d1".."dm", "road1".. */
    char (*yname)[MLPV_NAME_LEN]; /* "w@10", "W3", "susp2" */
} mlpv_lpv_channels;

/* Expand channel names for plant p. Errors (MLPV_EINVAL, the message names the channel):
 * unknown name, no channel, dK with K outside 1..m, X not a number or outside [0, L],
 * "susp" when no vehicle has a suspension, more than 4096 columns or rows. */
MLPV_API mlpv_status mlpv_lpv_channels_parse(const mlpv_plant *p, const char *const *inputs, int ninputs,
                                    const char *const *outputs, int noutputs, mlpv_lpv_channels *ch,
                                    mlpv_error *err);
MLPV_API void mlpv_lpv_channels_clear(mlpv_lpv_channels *ch); /* NULL and a zeroed struct accepted */
/* One channel name for plant p (input = 1: an input), checked as mlpv_lpv_channels_parse
 * checks it, with the same messages: the one parser of channel names (the scenario's
 * analyze and tune sections use it too). */
MLPV_API mlpv_status mlpv_lpv_channel_check(const mlpv_plant *p, const char *name, int input,
                                            mlpv_error *err);

/* The frozen generalized plant at contact positions zeta and speeds zetadot (m each):
 * A from mlpv_plant_frozen, B, C, D for the channels; sys is allocated here, with the
 * channel names and state names (q1.., dq1.. for real modes, then the vehicle states as
 * "e.1", "vz.1": state name, dot, vehicle number). */
MLPV_API mlpv_status mlpv_lpv_frozen(const mlpv_plant *p, const mlpv_lpv_channels *ch, const double *zeta,
                            const double *zetadot, mlpv_ss *sys, mlpv_error *err);

/* ---- the LFT split: frozen plant = F_l(outer, Delta(zeta, zetadot)) ---------------------
 * The outer plant is LTI (independent of zeta and zetadot): the continuum driven by a
 * modal force F (s' = A_c s + F), the vehicles driven by their contact velocities u', and
 * the chosen outputs. Its inputs are [chosen inputs; F (2N); u' (m)], its outputs
 * [chosen outputs; Wt (m total contact forces d + y); s (2N)], its state x. The loop is
 * closed by the memoryless block p = Delta qo, qo = [Wt; s], p = [F; u']:
 *     F  = Gb Wt                            Gb = [bw(zeta_1) .. bw(zeta_m)]
 *     u' = (Gv' + diag(zetadot) Gx') s      Gv = [cv(zeta_j)], Gx = [cx(zeta_j)]
 * For a real-mode continuum (s = [q; q']) Gb = [0; Gamma], Gv = [0; Gamma], Gx = [Gamma'; 0]
 * with Gamma_nj = phi_n(zeta_j), Gamma'_nj = phi_n'(zeta_j): F = [0; Gamma Wt] and
 * u' = Gamma' qdot + diag(zetadot) Gamma'' q, Eqs. (16)-(20). */
typedef struct {
    int ns, m;
    mlpv_mat Gb, Gv, Gx; /* ns x m */
    mlpv_mat Delta;      /* (ns + m) x (m + ns) */
    int real_modes;      /* 1: s = [q; q'] and Gamma, Gammap are filled (N x m), else 0 x 0 */
    mlpv_mat Gamma, Gammap;
} mlpv_lpv_gamma;

MLPV_API mlpv_status mlpv_lpv_outer(const mlpv_plant *p, const mlpv_lpv_channels *ch, mlpv_ss *outer,
                           mlpv_error *err);
MLPV_API mlpv_status mlpv_lpv_gamma_eval(const mlpv_plant *p, const double *zeta, const double *zetadot,
                                mlpv_lpv_gamma *g, mlpv_error *err);
MLPV_API void mlpv_lpv_gamma_clear(mlpv_lpv_gamma *g);

/* Lower LFT: P has inputs [w (nu - np); p (np)] and outputs [z (ny - nq); qo (nq)], Delta is
 * np x nq and closes p = Delta qo. The result (allocated in cl) has P's states, w's inputs and
 * z's outputs and names. MLPV_ENUMERIC if I - Delta D_qp is singular (ill-posed loop). */
MLPV_API mlpv_status mlpv_ss_lft(const mlpv_ss *P, const mlpv_mat *Delta, mlpv_ss *cl, mlpv_error *err);

#ifdef __cplusplus
}
#endif
#endif
