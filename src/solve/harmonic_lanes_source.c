/* solve/harmonic_lanes_source.c: VO_L grid points of a small sweep side by side, each double
 * of the scalar per-point path (solve/harmonic.c: assembly, the in-line LU with its load, the
 * certified condition bound, the back substitution, the outputs) one lane of a vector of VO_L
 * doubles (lane l: point i + l). Written once and included once per lane count, as
 * solve/small_lu_source.c is: VO_L 2 (SSE2's pairs, solve/harmonic_lanes2.c) and, where the
 * build has it, VO_L 4 under GCC's avx2 target (AVX2's four doubles; no FMA, so the same IEEE
 * operations; solve/harmonic_lanes4.c). The includer defines VO_L and VO_LN(name) (the names
 * of this instance); this file undefines them. Not a translation unit of its own (the
 * Makefile leaves *_source.c out).
 *
 * Why: a 6 x 6 complex LU is a chain of dependent steps (pivot search, two divisions,
 * scaling, update) that leaves most of the core idle, and its arithmetic is scalar;
 * independent points fill both the chain's gaps and the vectors' other lanes.
 *
 * Storage: complex entry e of a lane matrix or vector is VO_S = 2 VO_L doubles from VO_S e:
 * the lanes' real parts, then their imaginary parts. Each lane runs exactly the scalar
 * code's operations on its own numbers, so the outputs are the one-by-one path's bit for
 * bit; where the scalar code would branch differently for two lanes (another pivot row, an
 * exact zero multiplier in some lanes only, a zero pivot, a bound that does not clear the
 * threshold so the condition estimate or the resonance error is needed) the instance gives
 * up (returns 0 or 1 as said) and the caller tries fewer points, down to one alone. */

#define VO_S (2 * VO_L)
#define VO_V VO_LN(vec)
#define VO_IV VO_LN(ivec)

typedef double VO_V __attribute__((vector_size(8 * VO_L)));
typedef long long VO_IV __attribute__((vector_size(8 * VO_L)));

static inline VO_V VO_LN(load)(const double *x)
{
    VO_V v;
    memcpy(&v, x, sizeof v);
    return v;
}

static inline void VO_LN(store)(double *x, VO_V v)
{
    memcpy(x, &v, sizeof v);
}

static inline VO_V VO_LN(dup)(double x)
{
#if VO_L == 2
    return (VO_V){x, x};
#else
    return (VO_V){x, x, x, x};
#endif
}

/* x[l * stride] = lane l of v */
static inline void VO_LN(put)(double *x, size_t stride, VO_V v)
{
    for (size_t l = 0; l < VO_L; l++)
        x[l * stride] = v[l];
}

/* fabs of each lane (clears the sign bits, as fabs does) */
static inline VO_V VO_LN(abs)(VO_V v)
{
    VO_IV mask;
    for (size_t l = 0; l < VO_L; l++)
        mask[l] = 0x7fffffffffffffffLL;
    return (VO_V)((VO_IV)v & mask);
}

/* sqrt of each lane (correctly rounded either way: the same numbers as sqrt) */
static inline VO_V VO_LN(sqrt)(VO_V v)
{
#if VO_L == 2 && defined(__SSE2__)
    return (VO_V)_mm_sqrt_pd((__m128d)v);
#elif VO_L == 4 && defined(VO_QUAD_INTRINSICS)
    return (VO_V)_mm256_sqrt_pd((__m256d)v);
#else
    for (size_t l = 0; l < VO_L; l++)
        v[l] = sqrt(v[l]);
    return v;
#endif
}

/* pivot_row in each lane, from row `from` on: best[l] gets lane l's largest |re| + |im|;
 * returns 1 when the lanes would pivot on different rows */
static VO_HOT_INLINE int VO_LN(pivot)(const double *c, size_t from, size_t n, size_t *p,
                                      double best[VO_L])
{
    size_t pl[VO_L];
    for (size_t l = 0; l < VO_L; l++) {
        pl[l] = from;
        best[l] = 0;
    }
    VO_UNROLL_SMALL
    for (size_t i = from; i < n; i++) {
        VO_V a = VO_LN(abs)(VO_LN(load)(c + VO_S * i)) + VO_LN(abs)(VO_LN(load)(c + VO_S * i + VO_L));
        for (size_t l = 0; l < VO_L; l++)
            if (a[l] > best[l]) {
                best[l] = a[l];
                pl[l] = i;
            }
    }
    *p = pl[0];
    for (size_t l = 1; l < VO_L; l++)
        if (pl[l] != pl[0])
            return 1;
    return 0;
}

static VO_HOT_INLINE void VO_LN(swap_rows)(double *A, size_t ncol, size_t n, size_t k, size_t p)
{
    VO_UNROLL_SMALL
    for (size_t j = 0; j < ncol; j++) {
        double *cj = A + VO_S * j * n;
        VO_V tr = VO_LN(load)(cj + VO_S * k), ti = VO_LN(load)(cj + VO_S * k + VO_L);
        VO_LN(store)(cj + VO_S * k, VO_LN(load)(cj + VO_S * p));
        VO_LN(store)(cj + VO_S * k + VO_L, VO_LN(load)(cj + VO_S * p + VO_L));
        VO_LN(store)(cj + VO_S * p, tr);
        VO_LN(store)(cj + VO_S * p + VO_L, ti);
    }
}

/* update_column: cj[i] -= ck[i] (br + i bi) for rows k < i < n */
static VO_HOT_INLINE void VO_LN(update_column)(const double *ck, double *cj, size_t k, size_t n,
                                               VO_V br, VO_V bi)
{
    VO_UNROLL_SMALL
    for (size_t i = k + 1; i < n; i++) {
        VO_V ar = VO_LN(load)(ck + VO_S * i), ai = VO_LN(load)(ck + VO_S * i + VO_L);
        VO_LN(store)(cj + VO_S * i, VO_LN(load)(cj + VO_S * i) - (ar * br - ai * bi));
        VO_LN(store)(cj + VO_S * i + VO_L, VO_LN(load)(cj + VO_S * i + VO_L) - (ar * bi + ai * br));
    }
}

/* One elimination step's column work after the pivot: dinv[k], the bound's y[k] (lanes),
 * the multipliers, and b's update. */
static VO_HOT_INLINE void VO_LN(pivot_step)(double *ck, size_t k, size_t n, double *dinv,
                                            VO_V *y, double u[VO_L], double *b)
{
    VO_V IR, II, sy = VO_LN(dup)(1);
    for (size_t l = 0; l < VO_L; l++) {
        double ir, ii;
        vo_recip(ck[VO_S * k + l], ck[VO_S * k + VO_L + l], &ir, &ii);
        IR[l] = ir;
        II[l] = ii;
    }
    VO_LN(store)(dinv + VO_S * k, IR);
    VO_LN(store)(dinv + VO_S * k + VO_L, II);
    VO_UNROLL_SMALL
    for (size_t i = 0; i < k; i++)
        sy += (VO_LN(abs)(VO_LN(load)(ck + VO_S * i)) + VO_LN(abs)(VO_LN(load)(ck + VO_S * i + VO_L))) *
              y[i];
    y[k] = sy * (VO_LN(abs)(IR) + VO_LN(abs)(II));
    for (size_t l = 0; l < VO_L; l++)
        u[l] = maxd(u[l], y[k][l]);
    VO_UNROLL_SMALL
    for (size_t i = k + 1; i < n; i++) {
        VO_V ar = VO_LN(load)(ck + VO_S * i), ai = VO_LN(load)(ck + VO_S * i + VO_L);
        VO_LN(store)(ck + VO_S * i, ar * IR - ai * II);
        VO_LN(store)(ck + VO_S * i + VO_L, ar * II + ai * IR);
    }
    VO_LN(update_column)(ck, b, k, n, VO_LN(load)(b + VO_S * k), VO_LN(load)(b + VO_S * k + VO_L));
}

/* 1 where some lanes' multiplier (br + i bi) is exactly zero (both parts) and others' not:
 * the scalar code skips the update in the first only */
static inline int VO_LN(zero_apart)(VO_V br, VO_V bi, int *zero)
{
    int z0 = br[0] == 0 && bi[0] == 0;
    for (size_t l = 1; l < VO_L; l++)
        if ((br[l] == 0 && bi[l] == 0) != z0)
            return 1;
    *zero = z0;
    return 0;
}

/* small_lu_factor in every lane (b carried along, uinv[l] each lane's bound on ||U^-1||_1).
 * Returns 1, A and b then garbage, where the lanes part or a pivot is zero. */
static VO_HOT_INLINE int VO_LN(lu)(double *A, size_t n, lapack_int *piv, double *dinv, double *b,
                                   double uinv[VO_L])
{
    double u[VO_L], best[VO_L];
    VO_V y[SMALL_N];
    size_t p;
    for (size_t l = 0; l < VO_L; l++)
        u[l] = 0;
    if (VO_LN(pivot)(A, 0, n, &p, best))
        return 1;
    VO_UNROLL_SMALL
    for (size_t k = 0; k < n; k++) {
        double *ck = A + VO_S * k * n;
        piv[k] = (lapack_int)p;
        for (size_t l = 0; l < VO_L; l++)
            if (best[l] == 0)
                return 1;
        if (p != k) {
            VO_LN(swap_rows)(A, n, n, k, p);
            VO_LN(swap_rows)(b, 1, n, k, p);
        }
        VO_LN(pivot_step)(ck, k, n, dinv, y, u, b);
        VO_UNROLL_SMALL
        for (size_t j = k + 1; j < n; j++) {
            double *cj = A + VO_S * j * n;
            VO_V br = VO_LN(load)(cj + VO_S * k), bi = VO_LN(load)(cj + VO_S * k + VO_L);
            int zero;
            if (VO_LN(zero_apart)(br, bi, &zero))
                return 1;
            if (!zero)
                VO_LN(update_column)(ck, cj, k, n, br, bi);
            if (j == k + 1 && VO_LN(pivot)(cj, j, n, &p, best))
                return 1;
        }
    }
    for (size_t l = 0; l < VO_L; l++)
        uinv[l] = u[l];
    return 0;
}

/* small_back_solve in every lane */
static VO_HOT_INLINE void VO_LN(back_solve)(const double *A, size_t n, const double *dinv,
                                            double *b)
{
    VO_UNROLL_SMALL
    for (size_t k = n; k-- > 0;) {
        VO_V sr = VO_LN(load)(b + VO_S * k), si = VO_LN(load)(b + VO_S * k + VO_L);
        VO_UNROLL_SMALL
        for (size_t j = k + 1; j < n; j++) {
            VO_V ar = VO_LN(load)(A + VO_S * (j * n + k)), ai = VO_LN(load)(A + VO_S * (j * n + k) + VO_L);
            VO_V xr = VO_LN(load)(b + VO_S * j), xi = VO_LN(load)(b + VO_S * j + VO_L);
            sr -= ar * xr - ai * xi;
            si -= ar * xi + ai * xr;
        }
        VO_V dr = VO_LN(load)(dinv + VO_S * k), di = VO_LN(load)(dinv + VO_S * k + VO_L);
        VO_LN(store)(b + VO_S * k, sr * dr - si * di);
        VO_LN(store)(b + VO_S * k + VO_L, sr * di + si * dr);
    }
}

/* The lanes' values of complex rate entry q, real parts in *re and imaginary in *im, less
 * k (0 for none) */
static inline void VO_LN(rate_lanes)(double complex *const rate[VO_L], size_t q, double k,
                                     VO_V *re, VO_V *im)
{
    for (size_t l = 0; l < VO_L; l++) {
        double complex z = rate[l][q] - k;
        (*re)[l] = creal(z);
        (*im)[l] = cimag(z);
    }
}

/* assemble_point in every lane: the base entry by entry (w->basep), then each
 * frequency-dependent axis' z v v^T at its lane's rate, as add_axis_point (add_axis_one_body
 * is the same operations on one body) */
static VO_HOT_INLINE void VO_LN(assemble)(const vibopt_harmonic *w, const vibopt_problem *p,
                                          const double om[VO_L], double complex *const rate[VO_L],
                                          double *Z, size_t n)
{
    const double *B = w->basep;
    VO_V o = VO_LN(load)(om), o2 = o * o, zero = VO_LN(dup)(0.0);
    VO_UNROLL_SMALL
    for (size_t e = 0; e < n * n; e++) {
        const double *be = B + 4 * VO_DUP * e;
        VO_V re = VO_LN(load)(be) - o2 * VO_LN(load)(be + VO_DUP);
        VO_V im = VO_LN(load)(be + 2 * VO_DUP) + o * VO_LN(load)(be + 3 * VO_DUP);
        VO_LN(store)(Z + VO_S * e, re + zero * im);
        VO_LN(store)(Z + VO_S * e + VO_L, im);
    }
    for (size_t q = 0; w->dynamic && q < w->nfdep; q++) {
        size_t m = w->fdep[q] / 3, a = w->fdep[q] % 3;
        const vo_mount *mt = &p->mounts[m];
        if (!mt->dynamic)
            continue;
        VO_V zre, zim;
        VO_LN(rate_lanes)(rate, w->fdep[q], mt->k[a], &zre, &zim);
        size_t ends[2] = {mt->body, mt->to};
        const double *rows[2] = {w->G + 36 * m + 6 * a, w->G + 36 * m + 18 + 6 * a};
        size_t ne = mt->to == VO_GROUND ? 1 : 2;
        for (size_t e1 = 0; e1 < ne; e1++) {
            VO_V v[6];
            VO_UNROLL_SMALL
            for (size_t r = 0; r < 6; r++)
                v[r] = VO_LN(dup)(rows[e1][r]);
            for (size_t e2 = 0; e2 < ne; e2++)
                VO_UNROLL_SMALL
                for (size_t c = 0; c < 6; c++) {
                    double *col = Z + VO_S * ((6 * ends[e2] + c) * n + 6 * ends[e1]);
                    VO_V zi = zim * VO_LN(dup)(rows[e2][c]);
                    VO_V zr = zre * VO_LN(dup)(rows[e2][c]) + zero * zi;
                    VO_UNROLL_SMALL
                    for (size_t r = 0; r < 6; r++) {
                        VO_LN(store)(col + VO_S * r, VO_LN(load)(col + VO_S * r) + zr * v[r]);
                        VO_LN(store)(col + VO_S * r + VO_L,
                                     VO_LN(load)(col + VO_S * r + VO_L) + zi * v[r]);
                    }
                }
        }
    }
}

/* Points f[0..VO_L) (Hz) with loads F[l] and rates rate[l]: their solutions into the lanes
 * of w->Xp, or 0 where they cannot go side by side (the caller then tries fewer). Every
 * lane's bound must clear the threshold, as factor_point's first test. */
static VO_HOT_INLINE int VO_LN(solve)(vibopt_harmonic *w, const vibopt_problem *p,
                                      const double f[VO_L], const double *const F[VO_L],
                                      double complex *const rate[VO_L], size_t n)
{
    double om[VO_L], uinv[VO_L];
    double *Z = w->Zp, *b = w->Xp;
    for (size_t l = 0; l < VO_L; l++)
        om[l] = 2 * VO_PI * f[l];
    VO_LN(assemble)(w, p, om, rate, Z, n);
    VO_UNROLL_SMALL
    for (size_t i = 0; i < n; i++) {
        for (size_t l = 0; l < VO_L; l++)
            b[VO_S * i + l] = 1.0 * F[l][i];
        VO_LN(store)(b + VO_S * i + VO_L, VO_LN(dup)(0));
    }
    if (VO_LN(lu)(Z, n, w->ipiv, w->dinvp, b, uinv))
        return 0;
    for (size_t l = 0; l < VO_L; l++)
        if (!(1 / (norm1_bound(w, p, om[l], rate[l]) * uinv[l] * w->linv) >=
              VO_HARMONIC_RCOND_MIN))
            return 0;
    VO_LN(back_solve)(Z, n, w->dinvp, b);
    return 1;
}

/* The lanes of w->Xp into X[l] (n complex each). */
void VO_LN(unpack)(const vibopt_harmonic *w, double complex *const X[VO_L])
{
    for (size_t l = 0; l < VO_L; l++) {
        double *x = (double *)X[l];
        for (size_t i = 0; i < w->n; i++) {
            x[2 * i] = w->Xp[VO_S * i + l];
            x[2 * i + 1] = w->Xp[VO_S * i + VO_L + l];
        }
    }
}

/* ---- the points' outputs (vo_harmonic_run_nat's, from w->Xp and the lanes' rates) ------- */

/* deflect in every lane: d[2 a], d[2 a + 1] += the real and imaginary part of row a of G
 * (its entries VO_DUP times over, w->Gd) times the six DOFs x (lane storage) */
static VO_HOT_INLINE void VO_LN(deflect)(const double *G, const double *x, VO_V d[6])
{
    VO_UNROLL_SMALL
    for (size_t j = 0; j < 6; j++) {
        VO_V xr = VO_LN(load)(x + VO_S * j), xi = VO_LN(load)(x + VO_S * j + VO_L);
        VO_UNROLL_SMALL
        for (size_t a = 0; a < 3; a++) {
            VO_V g = VO_LN(load)(G + VO_DUP * (6 * a + j));
            d[2 * a] += g * xr;
            d[2 * a + 1] += g * xi;
        }
    }
}

/* mount_response in every lane (lane l at om[l] with its rates rate[l]) */
static VO_HOT_INLINE void VO_LN(mount_response)(const vibopt_harmonic *w, const vibopt_problem *p,
                                                size_t m, const double om[VO_L],
                                                double complex *const rate[VO_L], VO_V d[6],
                                                VO_V fl[6])
{
    const vo_mount *mt = &p->mounts[m];
    VO_UNROLL_SMALL
    for (size_t a = 0; a < 6; a++)
        d[a] = VO_LN(dup)(0);
    VO_LN(deflect)(w->Gd + VO_GD * m, w->Xp + 6 * VO_S * mt->body, d);
    if (mt->to != VO_GROUND)
        VO_LN(deflect)(w->Gd + VO_GD * m + VO_GD / 2, w->Xp + 6 * VO_S * mt->to, d);
    VO_UNROLL_SMALL
    for (size_t a = 0; a < 3; a++) {
        VO_V zr, zi;
        for (size_t l = 0; l < VO_L; l++) {
            double complex z = rate[l][3 * m + a] + I * om[l] * mt->c[a];
            zr[l] = creal(z);
            zi[l] = cimag(z);
        }
        fl[2 * a] = zr * d[2 * a] - zi * d[2 * a + 1];
        fl[2 * a + 1] = zr * d[2 * a + 1] + zi * d[2 * a];
    }
}

/* One mount's deflections, forces and transmissibility at rows i.. of r; its force added
 * to tot (three axes' re and im) when it goes to ground, as rotate_add. */
static VO_HOT_INLINE void VO_LN(mount_outputs)(const vibopt_harmonic *w, const vibopt_problem *p,
                                               size_t m, const double om[VO_L],
                                               double complex *const rate[VO_L],
                                               vibopt_harmonic_result *r, size_t i,
                                               const double applied[VO_L], VO_V tot[6])
{
    size_t nm = w->nmt;
    VO_V d[6], fl[6], f2[3];
    VO_LN(mount_response)(w, p, m, om, rate, d, fl);
    if (p->mounts[m].to == VO_GROUND) {
        const double *T = w->T + 9 * m;
        VO_UNROLL_SMALL
        for (size_t a = 0; a < 3; a++)
            for (size_t c = 0; c < 2; c++)
                tot[2 * a + c] += VO_LN(dup)(T[3 * a]) * fl[c] +
                                  VO_LN(dup)(T[3 * a + 1]) * fl[2 + c] +
                                  VO_LN(dup)(T[3 * a + 2]) * fl[4 + c];
    }
    double *def = r->deflection + (i * nm + m) * 3, *frc = r->force + (i * nm + m) * 3;
    VO_UNROLL_SMALL
    for (size_t a = 0; a < 3; a++) {
        f2[a] = fl[2 * a] * fl[2 * a] + fl[2 * a + 1] * fl[2 * a + 1];
        VO_LN(put)(def + a, 3 * nm, VO_LN(sqrt)(d[2 * a] * d[2 * a] + d[2 * a + 1] * d[2 * a + 1]));
        VO_LN(put)(frc + a, 3 * nm, VO_LN(sqrt)(f2[a]));
    }
    VO_V t = VO_LN(sqrt)(f2[0] + f2[1] + f2[2]);
    for (size_t l = 0; l < VO_L; l++)
        r->transmissibility[(i + l) * nm + m] = applied[l] > 0 ? t[l] / applied[l] : NAN;
}

/* What vo_harmonic_run_nat records of points i..i + VO_L (frequencies f[l] in Hz, rates
 * rate[l]) after the instance's solve: amplitudes and phases, the mounts' outputs, the
 * totals; the scalar path's numbers bit for bit (ground_force, mag, amplitudes_phases). */
static VO_HOT_INLINE void VO_LN(outputs)(const vibopt_harmonic *w, const vibopt_problem *p,
                                         const double f[VO_L], double complex *const rate[VO_L],
                                         vibopt_harmonic_result *r, size_t i,
                                         const double applied[VO_L])
{
    size_t n = w->n;
    double om[VO_L];
    for (size_t l = 0; l < VO_L; l++)
        om[l] = 2 * VO_PI * f[l];
    const double *x = w->Xp;
    double xr[VO_L * SMALL_N], xi[VO_L * SMALL_N];   /* the rows' parts, for vo_phases */
    VO_UNROLL_SMALL
    for (size_t k = 0; k < n; k++) {
        VO_V re = VO_LN(load)(x + VO_S * k), im = VO_LN(load)(x + VO_S * k + VO_L);
        VO_LN(put)(r->amplitude + i * n + k, n, VO_LN(sqrt)(re * re + im * im));
        VO_LN(put)(xr + k, n, re);
        VO_LN(put)(xi + k, n, im);
    }
    vo_phases(xi, xr, VO_L * n, w->lanes, r->phase + i * n);   /* the rows in a row */
    VO_V tot[6];
    VO_UNROLL_SMALL
    for (size_t a = 0; a < 6; a++)
        tot[a] = VO_LN(dup)(0);
    for (size_t m = 0; m < w->nmt; m++)
        VO_LN(mount_outputs)(w, p, m, om, rate, r, i, applied, tot);
    VO_V g = VO_LN(sqrt)(tot[0] * tot[0] + tot[1] * tot[1] + (tot[2] * tot[2] + tot[3] * tot[3]) +
                         (tot[4] * tot[4] + tot[5] * tot[5]));
    for (size_t l = 0; l < VO_L; l++) {
        r->applied[i + l] = applied[l];
        r->total_transmissibility[i + l] = applied[l] > 0 ? g[l] / applied[l] : NAN;
    }
}

/* The instance's entry points (declared in solve/harmonic_work.h, called by solve/harmonic.c,
 * of another translation unit and, for four lanes, another target): the solve at n = 6
 * (every loop at its constant length) and at any small n, the outputs. */
int VO_LN(solve6)(vibopt_harmonic *w, const vibopt_problem *p, const double f[VO_L],
                  const double *const F[VO_L], double complex *const rate[VO_L])
{
    return VO_LN(solve)(w, p, f, F, rate, 6);
}

int VO_LN(solven)(vibopt_harmonic *w, const vibopt_problem *p, const double f[VO_L],
                  const double *const F[VO_L], double complex *const rate[VO_L])
{
    return VO_LN(solve)(w, p, f, F, rate, w->n);
}

void VO_LN(outputs_of)(const vibopt_harmonic *w, const vibopt_problem *p,
                       const double f[VO_L], double complex *const rate[VO_L],
                       vibopt_harmonic_result *r, size_t i, const double applied[VO_L])
{
    VO_LN(outputs)(w, p, f, rate, r, i, applied);
}

#undef VO_S
#undef VO_V
#undef VO_IV
#undef VO_L
#undef VO_LN
