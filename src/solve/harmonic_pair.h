/* solve/harmonic_pair.h: two grid points of a small sweep solved side by side, each double of
 * the scalar per-point path (assembly, the in-line LU with its load, the certified condition
 * bound, the back substitution) one lane of a pair: lane 0 the point, lane 1 the next one.
 * Included once by solve/harmonic.c after the scalar path, whose names it uses (as
 * solve/harmonic_lu.h, kept apart for length's sake).
 *
 * Why: a 6 x 6 complex LU is a chain of dependent steps (pivot search, two divisions,
 * scaling, update) that leaves most of the core idle, and its arithmetic is scalar; two
 * independent points fill both the chain's gaps and the pairs' second lane. The lanes run
 * exactly the scalar code's IEEE operations on their own numbers, so every output is the
 * scalar path's bit for bit. Where the scalar path would branch differently for the two
 * points (another pivot row, an exact zero multiplier in one lane only, a zero pivot, a bound
 * that does not clear the threshold so the condition estimate or the resonance error is
 * needed) pair_solve gives up and the caller solves the point alone, as before.
 *
 * Storage: entry e of a pair matrix or vector is 4 doubles from 4 e: the real parts of
 * lane 0 and 1, then the imaginary parts. No include guard: included once, on purpose. */

#if VO_PAIRS

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

typedef long long vo_ipair __attribute__((vector_size(16)));

static inline vo_pair pair_dup(double x)
{
    return (vo_pair){x, x};
}

/* sqrt of each lane (correctly rounded either way: the same numbers as sqrt) */
static inline vo_pair pair_sqrt(vo_pair v)
{
#if defined(__SSE2__)
    return (vo_pair)_mm_sqrt_pd((__m128d)v);
#else
    return (vo_pair){sqrt(v[0]), sqrt(v[1])};
#endif
}

/* Phases by glibc's vector math library where the build found it (VO_HAVE_MVEC, the
 * Makefile's probe): the x86-64 vector ABI's four-lane AVX2 variant of atan2 where the
 * processor has AVX2, else its two-lane SSE one; within 2 ulp of atan2 at a fraction of its
 * time (the polynomial's chain of dependent steps serves four values at once). Every phase
 * of a small sweep goes through vo_phases with the workspace's lane count, so a value's
 * phase is the same number whichever path solved its point. */
#if defined(VO_HAVE_MVEC) && defined(__SSE2__)
#include <immintrin.h>
__m128d _ZGVbN2vv_atan2(__m128d y, __m128d x);
__attribute__((target("avx2"))) __m256d _ZGVdN4vv_atan2(__m256d y, __m256d x);

__attribute__((target("avx2"))) static void atan2_by4(const double *y, const double *x,
                                                      double *out)
{
    _mm256_storeu_pd(out, _ZGVdN4vv_atan2(_mm256_loadu_pd(y), _mm256_loadu_pd(x)));
}

static void atan2_by2(const double *y, const double *x, double *out)
{
    _mm_storeu_pd(out, _ZGVbN2vv_atan2(_mm_loadu_pd(y), _mm_loadu_pd(x)));
}

static size_t phase_lanes(void)
{
    return __builtin_cpu_supports("avx2") ? 4 : 2;
}
#else
static void atan2_by4(const double *y, const double *x, double *out)
{
    for (size_t j = 0; j < 4; j++)
        out[j] = atan2(y[j], x[j]);
}

static void atan2_by2(const double *y, const double *x, double *out)
{
    atan2_by4(y, x, out);   /* unused: phase_lanes says 1 */
}

static size_t phase_lanes(void)
{
    return 1;
}
#endif

/* out[i] = arg(x[i] + i y[i]) for cnt values, `lanes` (phase_lanes) at a time; a short last
 * group is padded with its first value. */
static void vo_phases(const double *y, const double *x, size_t cnt, size_t lanes, double *out)
{
    size_t i = 0;
    for (; lanes == 4 && i + 4 <= cnt; i += 4)   /* whole groups in place */
        atan2_by4(y + i, x + i, out + i);
    for (; lanes == 2 && i + 2 <= cnt; i += 2)
        atan2_by2(y + i, x + i, out + i);
    for (; i < cnt; i += lanes) {
        size_t m = cnt - i < lanes ? cnt - i : lanes;
        double yy[4], xx[4], oo[4];
        for (size_t j = 0; j < lanes; j++) {
            yy[j] = y[i + (j < m ? j : 0)];
            xx[j] = x[i + (j < m ? j : 0)];
        }
        if (lanes == 4)
            atan2_by4(yy, xx, oo);
        else if (lanes == 2)
            atan2_by2(yy, xx, oo);
        else
            oo[0] = atan2(yy[0], xx[0]);
        memcpy(out + i, oo, m * sizeof *out);
    }
}

/* fabs of each lane (clears the sign bits, as fabs does) */
static inline vo_pair pair_abs(vo_pair v)
{
    const vo_ipair mask = {0x7fffffffffffffffLL, 0x7fffffffffffffffLL};
    return (vo_pair)((vo_ipair)v & mask);
}

/* pivot_row in each lane, from row `from` on: best[l] gets lane l's largest |re| + |im|;
 * returns 1 when the lanes would pivot on different rows */
static VO_HOT_INLINE int pair_pivot(const double *c, size_t from, size_t n, size_t *p,
                                    double best[2])
{
    size_t pl[2] = {from, from};
    best[0] = best[1] = 0;
    VO_UNROLL_SMALL
    for (size_t i = from; i < n; i++) {
        vo_pair a = pair_abs(pair_load(c + 4 * i)) + pair_abs(pair_load(c + 4 * i + 2));
        for (int l = 0; l < 2; l++)
            if (a[l] > best[l]) {
                best[l] = a[l];
                pl[l] = i;
            }
    }
    *p = pl[0];
    return pl[0] != pl[1];
}

static VO_HOT_INLINE void pair_swap_rows(double *A, size_t ncol, size_t n, size_t k, size_t p)
{
    VO_UNROLL_SMALL
    for (size_t j = 0; j < ncol; j++) {
        double *cj = A + 4 * j * n;
        vo_pair tr = pair_load(cj + 4 * k), ti = pair_load(cj + 4 * k + 2);
        pair_store(cj + 4 * k, pair_load(cj + 4 * p));
        pair_store(cj + 4 * k + 2, pair_load(cj + 4 * p + 2));
        pair_store(cj + 4 * p, tr);
        pair_store(cj + 4 * p + 2, ti);
    }
}

/* update_column: cj[i] -= ck[i] (br + i bi) for rows k < i < n */
static VO_HOT_INLINE void pair_update_column(const double *ck, double *cj, size_t k, size_t n,
                                             vo_pair br, vo_pair bi)
{
    VO_UNROLL_SMALL
    for (size_t i = k + 1; i < n; i++) {
        vo_pair ar = pair_load(ck + 4 * i), ai = pair_load(ck + 4 * i + 2);
        pair_store(cj + 4 * i, pair_load(cj + 4 * i) - (ar * br - ai * bi));
        pair_store(cj + 4 * i + 2, pair_load(cj + 4 * i + 2) - (ar * bi + ai * br));
    }
}

/* One elimination step's column work after the pivot: dinv[k], the bound's y[k] (pairs of
 * lanes), the multipliers, and b's update. */
static VO_HOT_INLINE void pair_pivot_step(double *ck, size_t k, size_t n, double *dinv,
                                          vo_pair *y, double u[2], double *b)
{
    double ir[2], ii[2];
    for (size_t l = 0; l < 2; l++)
        recip(ck[4 * k + l], ck[4 * k + 2 + l], &ir[l], &ii[l]);
    vo_pair IR = {ir[0], ir[1]}, II = {ii[0], ii[1]}, sy = pair_dup(1);
    pair_store(dinv + 4 * k, IR);
    pair_store(dinv + 4 * k + 2, II);
    VO_UNROLL_SMALL
    for (size_t i = 0; i < k; i++)
        sy += (pair_abs(pair_load(ck + 4 * i)) + pair_abs(pair_load(ck + 4 * i + 2))) * y[i];
    y[k] = sy * (pair_abs(IR) + pair_abs(II));
    u[0] = maxd(u[0], y[k][0]);
    u[1] = maxd(u[1], y[k][1]);
    VO_UNROLL_SMALL
    for (size_t i = k + 1; i < n; i++) {
        vo_pair ar = pair_load(ck + 4 * i), ai = pair_load(ck + 4 * i + 2);
        pair_store(ck + 4 * i, ar * IR - ai * II);
        pair_store(ck + 4 * i + 2, ar * II + ai * IR);
    }
    pair_update_column(ck, b, k, n, pair_load(b + 4 * k), pair_load(b + 4 * k + 2));
}

/* small_lu_factor in both lanes (b carried along, uinv[l] each lane's bound on ||U^-1||_1).
 * Returns 1, A and b then garbage, where the lanes part or a pivot is zero. */
static VO_HOT_INLINE int pair_lu(double *A, size_t n, lapack_int *piv, double *dinv, double *b,
                                 double uinv[2])
{
    double u[2] = {0, 0}, best[2];
    vo_pair y[SMALL_N];
    size_t p;
    if (pair_pivot(A, 0, n, &p, best))
        return 1;
    VO_UNROLL_SMALL
    for (size_t k = 0; k < n; k++) {
        double *ck = A + 4 * k * n;
        piv[k] = (lapack_int)p;
        if (best[0] == 0 || best[1] == 0)
            return 1;
        if (p != k) {
            pair_swap_rows(A, n, n, k, p);
            pair_swap_rows(b, 1, n, k, p);
        }
        pair_pivot_step(ck, k, n, dinv, y, u, b);
        VO_UNROLL_SMALL
        for (size_t j = k + 1; j < n; j++) {
            double *cj = A + 4 * j * n;
            vo_pair br = pair_load(cj + 4 * k), bi = pair_load(cj + 4 * k + 2);
            int z0 = br[0] == 0 && bi[0] == 0, z1 = br[1] == 0 && bi[1] == 0;
            if (z0 != z1)
                return 1;
            if (!z0)
                pair_update_column(ck, cj, k, n, br, bi);
            if (j == k + 1 && pair_pivot(cj, j, n, &p, best))
                return 1;
        }
    }
    uinv[0] = u[0];
    uinv[1] = u[1];
    return 0;
}

/* small_back_solve in both lanes */
static VO_HOT_INLINE void pair_back_solve(const double *A, size_t n, const double *dinv, double *b)
{
    VO_UNROLL_SMALL
    for (size_t k = n; k-- > 0;) {
        vo_pair sr = pair_load(b + 4 * k), si = pair_load(b + 4 * k + 2);
        VO_UNROLL_SMALL
        for (size_t j = k + 1; j < n; j++) {
            vo_pair ar = pair_load(A + 4 * (j * n + k)), ai = pair_load(A + 4 * (j * n + k) + 2);
            vo_pair xr = pair_load(b + 4 * j), xi = pair_load(b + 4 * j + 2);
            sr -= ar * xr - ai * xi;
            si -= ar * xi + ai * xr;
        }
        vo_pair dr = pair_load(dinv + 4 * k), di = pair_load(dinv + 4 * k + 2);
        pair_store(b + 4 * k, sr * dr - si * di);
        pair_store(b + 4 * k + 2, sr * di + si * dr);
    }
}

/* Planned once per sweep: entry e of K, M, Kh and C (Kd, Khd with dynamic rates), each
 * doubled into a pair, at w->basep + 8 e. */
static void pair_plan(vibopt_harmonic *w, const vibopt_system *s)
{
    const double *K = w->dynamic ? w->Kd : s->K, *Kh = w->dynamic ? w->Khd : s->Kh;
    for (size_t e = 0; e < w->n * w->n; e++) {
        pair_store(w->basep + 8 * e, pair_dup(K[e]));
        pair_store(w->basep + 8 * e + 2, pair_dup(s->M[e]));
        pair_store(w->basep + 8 * e + 4, pair_dup(Kh[e]));
        pair_store(w->basep + 8 * e + 6, pair_dup(s->C[e]));
    }
}

/* assemble_point in both lanes: the base entry by entry, then each frequency-dependent axis'
 * z v v^T at its lane's rate (rate[l]), as add_axis_point (add_axis_one_body is the same
 * operations on one body) */
static VO_HOT_INLINE void pair_assemble(const vibopt_harmonic *w, const vibopt_problem *p,
                                        const double om[2], double complex *const rate[2],
                                        double *Z, size_t n)
{
    const double *B = w->basep;
    vo_pair o = {om[0], om[1]}, o2 = o * o, zero = pair_dup(0.0);
    VO_UNROLL_SMALL
    for (size_t e = 0; e < n * n; e++) {
        vo_pair re = pair_load(B + 8 * e) - o2 * pair_load(B + 8 * e + 2);
        vo_pair im = pair_load(B + 8 * e + 4) + o * pair_load(B + 8 * e + 6);
        pair_store(Z + 4 * e, re + zero * im);
        pair_store(Z + 4 * e + 2, im);
    }
    for (size_t q = 0; w->dynamic && q < w->nfdep; q++) {
        size_t m = w->fdep[q] / 3, a = w->fdep[q] % 3;
        const vo_mount *mt = &p->mounts[m];
        if (!mt->dynamic)
            continue;
        double complex z0 = rate[0][w->fdep[q]] - mt->k[a], z1 = rate[1][w->fdep[q]] - mt->k[a];
        vo_pair zre = {creal(z0), creal(z1)}, zim = {cimag(z0), cimag(z1)};
        size_t ends[2] = {mt->body, mt->to};
        const double *rows[2] = {w->G + 36 * m + 6 * a, w->G + 36 * m + 18 + 6 * a};
        size_t ne = mt->to == VO_GROUND ? 1 : 2;
        for (size_t e1 = 0; e1 < ne; e1++) {
            vo_pair v[6];
            VO_UNROLL_SMALL
            for (size_t r = 0; r < 6; r++)
                v[r] = pair_dup(rows[e1][r]);
            for (size_t e2 = 0; e2 < ne; e2++)
                VO_UNROLL_SMALL
                for (size_t c = 0; c < 6; c++) {
                    double *col = Z + 4 * ((6 * ends[e2] + c) * n + 6 * ends[e1]);
                    vo_pair zi = zim * pair_dup(rows[e2][c]);
                    vo_pair zr = zre * pair_dup(rows[e2][c]) + zero * zi;
                    VO_UNROLL_SMALL
                    for (size_t r = 0; r < 6; r++) {
                        pair_store(col + 4 * r, pair_load(col + 4 * r) + zr * v[r]);
                        pair_store(col + 4 * r + 2, pair_load(col + 4 * r + 2) + zi * v[r]);
                    }
                }
        }
    }
}

/* Points f[0] and f[1] (Hz) with loads F[0], F[1] and rates rate[0], rate[1]: their
 * solutions into the lanes of w->Xp, or 0 where the two cannot go side by side (the caller
 * then solves f[0] alone). Both factorisations' bounds must clear the threshold, as
 * factor_point's first test. */
static VO_HOT_INLINE int pair_solve(vibopt_harmonic *w, const vibopt_problem *p,
                                    const vibopt_system *s, const double f[2],
                                    const double *const F[2], double complex *const rate[2],
                                    size_t n)
{
    double om[2] = {2 * VO_PI * f[0], 2 * VO_PI * f[1]}, uinv[2];
    double *Z = w->Zp, *b = w->Xp;
    (void)s;
    pair_assemble(w, p, om, rate, Z, n);
    VO_UNROLL_SMALL
    for (size_t i = 0; i < n; i++) {
        pair_store(b + 4 * i, (vo_pair){1.0 * F[0][i], 1.0 * F[1][i]});
        pair_store(b + 4 * i + 2, pair_dup(0));
    }
    if (pair_lu(Z, n, w->ipiv, w->dinvp, b, uinv))
        return 0;
    for (size_t l = 0; l < 2; l++)
        if (!(1 / (norm1_bound(w, p, om[l], rate[l]) * uinv[l] * w->linv) >=
              VO_HARMONIC_RCOND_MIN))
            return 0;
    pair_back_solve(Z, n, w->dinvp, b);
    return 1;
}

/* The lanes of w->Xp into X0 and X1 (n complex each). */
static void pair_unpack(const vibopt_harmonic *w, double complex *X0, double complex *X1)
{
    double *x[2] = {(double *)X0, (double *)X1};
    for (size_t l = 0; l < 2; l++)
        for (size_t i = 0; i < w->n; i++) {
            x[l][2 * i] = w->Xp[4 * i + l];
            x[l][2 * i + 1] = w->Xp[4 * i + 2 + l];
        }
}

/* ---- the two points' outputs (vo_harmonic_run_nat's, from w->Xp and the lanes' rates) --- */

/* deflect in both lanes: d[2 a], d[2 a + 1] += the real and imaginary part of row a of G
 * (doubled, w->Gd) times the six DOFs x (pair storage) */
static VO_HOT_INLINE void pair_deflect(const double *G, const double *x, vo_pair d[6])
{
    VO_UNROLL_SMALL
    for (size_t j = 0; j < 6; j++) {
        vo_pair xr = pair_load(x + 4 * j), xi = pair_load(x + 4 * j + 2);
        VO_UNROLL_SMALL
        for (size_t a = 0; a < 3; a++) {
            vo_pair g = pair_load(G + 12 * a + 2 * j);
            d[2 * a] += g * xr;
            d[2 * a + 1] += g * xi;
        }
    }
}

/* mount_response in both lanes (lane l at om[l] with its rates rate[l]) */
static VO_HOT_INLINE void pair_mount_response(const vibopt_harmonic *w, const vibopt_problem *p,
                                              size_t m, const double om[2],
                                              double complex *const rate[2], vo_pair d[6],
                                              vo_pair fl[6])
{
    const vo_mount *mt = &p->mounts[m];
    VO_UNROLL_SMALL
    for (size_t a = 0; a < 6; a++)
        d[a] = pair_dup(0);
    pair_deflect(w->Gd + VO_GD * m, w->Xp + 24 * mt->body, d);
    if (mt->to != VO_GROUND)
        pair_deflect(w->Gd + VO_GD * m + VO_GD / 2, w->Xp + 24 * mt->to, d);
    VO_UNROLL_SMALL
    for (size_t a = 0; a < 3; a++) {
        double complex z0 = rate[0][3 * m + a] + I * om[0] * mt->c[a];
        double complex z1 = rate[1][3 * m + a] + I * om[1] * mt->c[a];
        vo_pair zr = {creal(z0), creal(z1)}, zi = {cimag(z0), cimag(z1)};
        fl[2 * a] = zr * d[2 * a] - zi * d[2 * a + 1];
        fl[2 * a + 1] = zr * d[2 * a + 1] + zi * d[2 * a];
    }
}

static inline void pair_put(double *x0, double *x1, vo_pair v)
{
    *x0 = v[0];
    *x1 = v[1];
}

/* One mount's deflections, forces and transmissibility at rows i and i + 1 of r; its force
 * added to tot (three axes' (re, im) pairs) when it goes to ground, as rotate_add. */
static VO_HOT_INLINE void pair_mount_outputs(const vibopt_harmonic *w, const vibopt_problem *p,
                                             size_t m, const double om[2],
                                             double complex *const rate[2],
                                             vibopt_harmonic_result *r, size_t i,
                                             const double applied[2], vo_pair tot[6])
{
    size_t nm = w->nmt;
    vo_pair d[6], fl[6], f2[3];
    pair_mount_response(w, p, m, om, rate, d, fl);
    if (p->mounts[m].to == VO_GROUND) {
        const double *T = w->T + 9 * m;
        VO_UNROLL_SMALL
        for (size_t a = 0; a < 3; a++)
            for (size_t c = 0; c < 2; c++)
                tot[2 * a + c] += pair_dup(T[3 * a]) * fl[c] + pair_dup(T[3 * a + 1]) * fl[2 + c] +
                                  pair_dup(T[3 * a + 2]) * fl[4 + c];
    }
    double *def0 = r->deflection + (i * nm + m) * 3, *def1 = def0 + 3 * nm;
    double *frc0 = r->force + (i * nm + m) * 3, *frc1 = frc0 + 3 * nm;
    VO_UNROLL_SMALL
    for (size_t a = 0; a < 3; a++) {
        f2[a] = fl[2 * a] * fl[2 * a] + fl[2 * a + 1] * fl[2 * a + 1];
        pair_put(def0 + a, def1 + a, pair_sqrt(d[2 * a] * d[2 * a] + d[2 * a + 1] * d[2 * a + 1]));
        pair_put(frc0 + a, frc1 + a, pair_sqrt(f2[a]));
    }
    vo_pair t = pair_sqrt(f2[0] + f2[1] + f2[2]);
    for (size_t l = 0; l < 2; l++)
        r->transmissibility[(i + l) * nm + m] = applied[l] > 0 ? t[l] / applied[l] : NAN;
}

/* What vo_harmonic_run_nat records of points i and i + 1 (frequencies f[0], f[1] in Hz)
 * after pair_solve: amplitudes and phases, the mounts' outputs, the totals; the scalar
 * path's numbers bit for bit (ground_force, mag, amplitudes_phases). */
static VO_HOT_INLINE void pair_outputs(const vibopt_harmonic *w, const vibopt_problem *p,
                                       const double f[2], vibopt_harmonic_result *r, size_t i,
                                       const double applied[2])
{
    size_t n = w->n;
    double om[2] = {2 * VO_PI * f[0], 2 * VO_PI * f[1]};
    double complex *rate[2] = {w->rate, w->rate1};
    const double *x = w->Xp;
    double xr[2 * SMALL_N], xi[2 * SMALL_N];   /* the two rows' parts, for vo_phases */
    VO_UNROLL_SMALL
    for (size_t k = 0; k < n; k++) {
        vo_pair re = pair_load(x + 4 * k), im = pair_load(x + 4 * k + 2);
        pair_put(r->amplitude + i * n + k, r->amplitude + (i + 1) * n + k,
                 pair_sqrt(re * re + im * im));
        pair_put(xr + k, xr + n + k, re);
        pair_put(xi + k, xi + n + k, im);
    }
    vo_phases(xi, xr, 2 * n, w->lanes, r->phase + i * n);   /* rows i and i + 1 in a row */
    vo_pair tot[6];
    VO_UNROLL_SMALL
    for (size_t a = 0; a < 6; a++)
        tot[a] = pair_dup(0);
    for (size_t m = 0; m < w->nmt; m++)
        pair_mount_outputs(w, p, m, om, rate, r, i, applied, tot);
    vo_pair g = pair_sqrt(tot[0] * tot[0] + tot[1] * tot[1] + (tot[2] * tot[2] + tot[3] * tot[3]) +
                          (tot[4] * tot[4] + tot[5] * tot[5]));
    for (size_t l = 0; l < 2; l++) {
        r->applied[i + l] = applied[l];
        r->total_transmissibility[i + l] = applied[l] > 0 ? g[l] / applied[l] : NAN;
    }
}

#endif
