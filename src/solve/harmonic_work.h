/* solve/harmonic_work.h: the harmonic sweep's workspace and what the sweep's translation units
 * share (solve/harmonic.c, the lanes solve/harmonic_lanes2.c and solve/harmonic_lanes4.c, the
 * phases solve/harmonic_phases.c); internal. */
#ifndef VO_HARMONIC_WORK_H
#define VO_HARMONIC_WORK_H

#include <complex.h>
#include <math.h>
#include <string.h>
#include <lapacke.h>
#include "vibopt/harmonic.h"
#include "solve/assemble_impl.h"
#include "solve/harmonic_ampl.h"
#include "solve/harmonic_modal.h"
#include "solve/small_lu.h"

/* Systems up to this size use the in-line LU and condition estimate below: LAPACK's call
 * overhead (zgesv on a 6 x 6 costs ~0.5 us, zgecon several times the in-line LU, more than the
 * arithmetic) dominates the 300-point sweep. */
#define SMALL_N 12

/* Before a loop of a few fixed iterations on the per-point path: GCC at -O2 keeps such loops
 * rolled, and their counting costs as much as their arithmetic. */
#if defined(__GNUC__)
#define VO_UNROLL_SMALL _Pragma("GCC unroll 6")
#else
#define VO_UNROLL_SMALL
#endif


/* Two doubles in one SSE register (GCC's and Clang's vector extension): each lane the same
 * IEEE operation as the scalar code's, so the same numbers bit for bit, in half the
 * instructions where the per-point loops treat (re, im) or neighbouring entries alike. */
#if defined(__GNUC__) && !defined(VO_NO_PAIRS)   /* -DVO_NO_PAIRS: the scalar code */
#define VO_PAIRS 1
typedef double vo_pair __attribute__((vector_size(16)));
static inline vo_pair pair_load(const double *x)
{
    vo_pair v;
    memcpy(&v, x, sizeof v);
    return v;
}
static inline void pair_store(double *x, vo_pair v)
{
    memcpy(x, &v, sizeof v);
}
#else
#define VO_PAIRS 0
#endif
/* Four points side by side on AVX2 (solve/harmonic_lanes4.c) where GCC builds for x86-64 and
 * the processor has it at run time; -DVO_NO_QUAD builds without. */
#if VO_PAIRS && defined(__x86_64__) && !defined(__clang__) && !defined(VO_NO_QUAD)
#define VO_QUAD 1
#else
#define VO_QUAD 0
#endif
#define VO_LMAX (VO_QUAD ? 4 : VO_PAIRS ? 2 : 1)   /* the most points side by side */
#define VO_DUP VO_LMAX   /* copies of each planned entry (w->basep, w->Gd) */
#define VO_GD (36 * VO_DUP)   /* doubles of w->Gd per mount */

struct vibopt_harmonic {
    size_t n, nb, nmt, nh;
    double *G;              /* nmt x 36: Gb, Gt */
    double *Gd;             /* nmt x VO_GD: G for deflect, each entry VO_DUP times over */
    double *T;              /* nmt x 9 */
    double *Kc, *Mc, *ev, *work;   /* dsygv: natural frequencies */
    size_t lwork;
    double complex *Z, *X;  /* n x n dynamic stiffness, n solution */
    lapack_int *ipiv;       /* n: LU pivots */
    double complex *cwork;  /* 2n: condition estimate (zgecon, or the in-line one) */
    double *rwork;          /* 2n: zgecon, the small systems' bound; M phi of a resonant mode */
    double rcond;           /* reciprocal condition number of the last point's Z */
    double linv;            /* (1 + sqrt 2)^(n-1) >= ||L^-1||_1 of any small LU (factor_point) */
    double *F0;             /* n: the load vector of the current grid point */
    double *P, *Pc;         /* n: the load pattern (force, moment or unbalance direction) and
                             * the generalised force of a unit crank torque */
    double *grid, *gridn;   /* scratch grid (Hz, engine speed rev/s) for the fast paths */
    size_t gridcap;
    double *nat;            /* n natural frequencies, Hz */
    int dynamic;            /* 1: some mount axis has a dynamic rate (k*(f) per point) */
    double *Kd, *Khd;       /* dynamic: K and Kh with the frequency-independent dynamic axes
                             * at k ratio (1 + i eta) (NULL otherwise) */
    double complex *Zb;     /* up to SMALL_N: n x n scratch, Z rebuilt for its exact 1-norm */
    double complex *rate;   /* 3 nmounts: each mount axis' complex rate at the current point,
                             * k g(f) or k (1 + i eta) (axis_rate) */
    size_t *fdep, nfdep;    /* the axes 3 m + a whose rate depends on frequency */
    double *csum;           /* 4: ||K||_1, ||M||_1, ||Kh||_1, ||C||_1 (Kd, Khd with dynamic
                             * rates), for the bound on ||Z||_1 */
    double *fw;             /* per fdep axis: ||v v^T||_1 of its deflection row (bound) */
    vo_hmodal *hm;          /* above SMALL_N: modal superposition (solve/harmonic_modal.c) */
    vo_hampl *ampl;         /* amplitude-dependent axes (solve/harmonic_ampl.c; NULL: none):
                             * every point by its fixed point, alone, never by the lanes */
    double complex *ad;     /* with ampl: each amplitude axis' local deflection at the last
                             * solve, then n scratch (the fixed point's Jacobian) */
    double complex *ab;     /* with ampl, the point's last factorised solve and its exact
                             * updates (harmonic.c): rates na, d na, X n, Y n na, P na na,
                             * M na na, e na, T na na */
    size_t *aS, ans;        /* the amplitude axes of Y's columns, their count */
    int abase;              /* 1: ab holds the current point's factorised solve */
    double *al;             /* na: the log amplitude of each axis' rate in w->rate (NaN: none
                             * yet at this point), then na: |k_b* / (k_m* + k_b*)| at that
                             * rate, the mount's share of its pair's deflection (1 without an
                             * attachment: the amplitude the rate follows is the mount's own) */
    const char *hname;      /* the current case's name, for the fixed point's message */
    double pt_scale;        /* the current grid point's factor on P (no crank torque) */
    /* points side by side (solve/harmonic_lanes_source.c), small systems only; L = VO_LMAX: */
    double *Zp, *Xp, *dinvp;   /* 2L n n, 2L n, 2L n: the lanes' matrix, load, 1 / U_kk */
    double *basep;          /* 4 VO_DUP n n: the sweep's K, M, Kh, C entries (lanes_plan) */
    double complex *Xs;     /* (L - 1) n: the other lanes' solutions, waiting for their turn */
    double complex *rates[VO_LMAX];   /* the other lanes' rates ([0] unused: w->rate) */
    double *F0s;            /* (L - 1) n: the other lanes' loads */
    size_t grp_first, grp_next, grp_end;   /* points grp_first.. grp_end solved together;
                                            * grp_next the next one point_solution serves */
    size_t lanes_max;       /* 1, 2 or 4: the most points to solve side by side */
    size_t lanes;           /* phases taken this many at a time (vo_phases) */
    size_t counts[3];       /* points solved alone, in pairs, in fours, since create */
    vibopt_harmonic_result *res;
    char errmsg[VO_ERRMSG_MAX];
};

/* Smallest reciprocal condition number of the dynamic stiffness for which a grid point's
 * response is meaningful: below it (an undamped resonance on the grid) the solution is
 * rounding error amplified by 1 / rcond (README, "Harmonics"). As the static solve's. */
#define VO_HARMONIC_RCOND_MIN 1e-12

/* |z| without hypot's overflow care (physical responses are far from overflow; hypot
 * costs as much as the rest of a point's outputs). */
static inline double mag(double complex z)
{
    return sqrt(creal(z) * creal(z) + cimag(z) * cimag(z));
}

/* fmax(a, b) for an a that is never NaN (fmax is a library call; a NaN b leaves a, as
 * fmax does). */
static inline double maxd(double a, double b)
{
    return b > a ? b : a;
}

/* An upper bound on ||Z||_1 at om by the triangle inequality over the matrices:
 * ||K||_1 + w^2 ||M||_1 + ||Kh||_1 + w ||C||_1, and (|re z| + |im z|) ||v v^T||_1 for each
 * frequency-dependent axis' z v v^T: a few operations per point against the n^2 of the
 * entries. It only decides whether the condition estimate is needed (factor_point), never
 * what is decided: the estimate's reciprocal condition number is never below the one this
 * bound certifies (its ||Z^-1||_1 is a lower bound, this ||Z||_1 an upper one), so where the
 * bound is loose (K - w^2 M cancelling near a resonance) it costs an estimate more. */
static inline double norm1_bound(const vibopt_harmonic *w, const vibopt_problem *p, double om,
                                 const double complex *rate)
{
    const double *cs = w->csum;
    double up = cs[0] + om * om * cs[1] + cs[2] + om * cs[3];
    for (size_t q = 0; q < w->nfdep; q++) {
        size_t m = w->fdep[q] / 3, a = w->fdep[q] % 3;
        const vo_mount *mt = &p->mounts[m];
        if (!mt->dynamic && !mt->att.present)
            continue;
        double complex z = rate[w->fdep[q]] - mt->k[a];
        up += (fabs(creal(z)) + fabs(cimag(z))) * w->fw[q];
    }
    return up;
}

#if VO_PAIRS
/* solve/harmonic_phases.c: how many phases vo_phases takes at once on this processor (4 with
 * glibc's AVX2 atan2, 2 with its SSE one, else 1), and out[i] = arg(x[i] + i y[i]) for cnt
 * values, `lanes` at a time (a short last group padded with its first value). */
size_t vo_phase_lanes(void);
void vo_phases(const double *y, const double *x, size_t cnt, size_t lanes, double *out);

/* solve/harmonic_lanes2.c: planned once per sweep, entry e of K, M, Kh and C (Kd, Khd with
 * dynamic rates), each VO_DUP times over, at w->basep + 4 VO_DUP e (the lanes load the
 * first VO_L copies). */
void vo_lanes_plan(vibopt_harmonic *w, const vibopt_system *s);

/* The lanes' entry points (solve/harmonic_lanes_source.c), two points side by side
 * (solve/harmonic_lanes2.c) and, with VO_QUAD, four (solve/harmonic_lanes4.c): the points
 * f[0..L) (Hz) with loads F[l] and rates rate[l] solved into the lanes of w->Xp (solve6 at
 * n = 6, solven at any small n; 0 where they cannot go side by side), the lanes of w->Xp
 * into X[l], and what vo_harmonic_run_nat records of points i.. of r. */
int vo_lanes2_solve6(vibopt_harmonic *w, const vibopt_problem *p, const double f[2],
                     const double *const F[2], double complex *const rate[2]);
int vo_lanes2_solven(vibopt_harmonic *w, const vibopt_problem *p, const double f[2],
                     const double *const F[2], double complex *const rate[2]);
void vo_lanes2_unpack(const vibopt_harmonic *w, double complex *const X[2]);
void vo_lanes2_outputs_of(const vibopt_harmonic *w, const vibopt_problem *p, const double f[2],
                          double complex *const rate[2], vibopt_harmonic_result *r, size_t i,
                          const double applied[2]);
#if VO_QUAD
int vo_lanes4_solve6(vibopt_harmonic *w, const vibopt_problem *p, const double f[4],
                     const double *const F[4], double complex *const rate[4]);
int vo_lanes4_solven(vibopt_harmonic *w, const vibopt_problem *p, const double f[4],
                     const double *const F[4], double complex *const rate[4]);
void vo_lanes4_unpack(const vibopt_harmonic *w, double complex *const X[4]);
void vo_lanes4_outputs_of(const vibopt_harmonic *w, const vibopt_problem *p, const double f[4],
                          double complex *const rate[4], vibopt_harmonic_result *r, size_t i,
                          const double applied[4]);
#endif
#else
#define vo_phase_lanes() 1
#endif

#endif
