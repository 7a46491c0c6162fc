/* solve/small_lu_source.c: the small systems' complex LU with partial pivoting (the load's
 * forward substitution carried along) and its back substitution, written once and included
 * by solve/small_lu.c twice, as GSL includes its templates_on.h sources once per type:
 * plainly for any n, and with VO_LU_UNROLL before every loop for the one-body call at the
 * constant n = 6, where every bound is then a constant and the loops unroll completely. The
 * same operations in the same order either way: the same numbers, bit for bit. Not a
 * translation unit of its own (the Makefile leaves *_source.c out); no include guard, on
 * purpose; the includer defines VO_LU(name), VO_LU_STATIC and VO_LU_UNROLL, and this file
 * undefines them. */

/* The pivot of column c (2n doubles) from row k on: zgetf2's first largest |re| + |im|. */
VO_LU_STATIC size_t VO_LU(pivot_row)(const double *c, size_t k, size_t n, double *best)
{
    size_t p = k;
    *best = 0;
    VO_LU_UNROLL
    for (size_t i = k; i < n; i++) {
        double a = fabs(c[2 * i]) + fabs(c[2 * i + 1]);
        if (a > *best) {
            *best = a;
            p = i;
        }
    }
    return p;
}

VO_LU_STATIC void VO_LU(swap_rows)(double *A, size_t ncol, size_t n, size_t k, size_t p)
{
    VO_LU_UNROLL
    for (size_t j = 0; j < ncol; j++) {
        double *cj = A + 2 * j * n, tr = cj[2 * k], ti = cj[2 * k + 1];
        cj[2 * k] = cj[2 * p];
        cj[2 * k + 1] = cj[2 * p + 1];
        cj[2 * p] = tr;
        cj[2 * p + 1] = ti;
    }
}

/* c -= (ar + i ai)(br + i bi) on the pair c[0], c[1] */
VO_LU_STATIC void VO_LU(sub_product)(double *c, double ar, double ai, double br, double bi)
{
    c[0] -= ar * br - ai * bi;
    c[1] -= ar * bi + ai * br;
}

/* cj[i] -= ck[i] (br + i bi) for rows k < i < n */
VO_LU_STATIC void VO_LU(update_column)(const double *ck, double *cj, size_t k, size_t n, double br,
                                 double bi)
{
    VO_LU_UNROLL
    for (size_t i = k + 1; i < n; i++)
        VO_LU(sub_product)(cj + 2 * i, ck[2 * i], ck[2 * i + 1], br, bi);
}

/* update_column with pivot_row's search of the updated column from row k + 1 on the way */
VO_LU_STATIC size_t VO_LU(update_column_pivot)(const double *ck, double *cj, size_t k, size_t n,
                                         double br, double bi, double *best)
{
    size_t p = k + 1;
    *best = 0;
    VO_LU_UNROLL
    for (size_t i = k + 1; i < n; i++) {
        VO_LU(sub_product)(cj + 2 * i, ck[2 * i], ck[2 * i + 1], br, bi);
        double a = fabs(cj[2 * i]) + fabs(cj[2 * i + 1]);
        if (a > *best) {
            *best = a;
            p = i;
        }
    }
    return p;
}

/* Factor A (n x n column-major, overwritten) as P A = L U by Gaussian elimination with
 * partial pivoting, LAPACK's zgetf2 in LAPACK's storage (piv[k]: row swapped with k), and
 * dinv[k] = 1 / U_kk (vo_recip: the solves multiply instead of dividing). With b != NULL
 * (n complex) the elimination carries b along, leaving L^-1 P b in it for small_back_solve:
 * the same operations on every element, in the same order, as vo_small_solve's swaps and
 * forward substitution afterwards (each row takes its swaps and updates with it).
 * On the way, *uinv gets an upper bound on ||U^-1||_1: |T^-1| <= M(T)^-1 elementwise for
 * the comparison matrix M(T) of a triangular T (|t_kk| on the diagonal, -|t_ij| off it;
 * Higham, Accuracy and Stability of Numerical Algorithms, 2nd ed., Thm 8.12), so
 * ||U^-1||_1 <= max_k y_k with M(U)^T y = e, a forward substitution on U's columns as they
 * become final; |re| + |im| >= |z| keeps it a bound without square roots. y: n scratch.
 * Returns 1 on an exact zero pivot (singular), else 0. Hand-written for speed at small n. */
VO_LU_STATIC int VO_LU(small_lu_factor)(double complex *Ac, size_t n, lapack_int *piv,
                           double complex *dinvc, double *y, double *uinv, double complex *bc)
{
    double *A = (double *)Ac, *dinv = (double *)dinvc, *b = (double *)bc, u = 0, best;
    size_t p = VO_LU(pivot_row)(A, 0, n, &best);
    *uinv = 0;
    VO_LU_UNROLL
    for (size_t k = 0; k < n; k++) {
        double *ck = A + 2 * k * n;   /* column k */
        piv[k] = (lapack_int)p;
        if (best == 0)
            return 1;
        if (p != k) {
            VO_LU(swap_rows)(A, n, n, k, p);
            if (b)
                VO_LU(swap_rows)(b, 1, n, k, p);
        }
        double ir, ii, sy = 1;
        vo_recip(ck[2 * k], ck[2 * k + 1], &ir, &ii);
        dinv[2 * k] = ir;
        dinv[2 * k + 1] = ii;
        VO_LU_UNROLL
        for (size_t i = 0; i < k; i++)
            sy += (fabs(ck[2 * i]) + fabs(ck[2 * i + 1])) * y[i];
        y[k] = sy * (fabs(ir) + fabs(ii));
        u = maxd(u, y[k]);
        VO_LU_UNROLL
        for (size_t i = k + 1; i < n; i++) {
            double ar = ck[2 * i], ai = ck[2 * i + 1];
            ck[2 * i] = ar * ir - ai * ii;
            ck[2 * i + 1] = ar * ii + ai * ir;
        }
        if (b)   /* b's multiplier is never skipped when zero: vo_small_solve's is not */
            VO_LU(update_column)(ck, b, k, n, b[2 * k], b[2 * k + 1]);
        VO_LU_UNROLL
        for (size_t j = k + 1; j < n; j++) {
            double *cj = A + 2 * j * n, br = cj[2 * k], bi = cj[2 * k + 1];
            if (br == 0 && bi == 0) {   /* both parts zero (a NaN goes on) */
                if (j == k + 1)
                    p = VO_LU(pivot_row)(cj, j, n, &best);
            } else if (j == k + 1)
                p = VO_LU(update_column_pivot)(ck, cj, k, n, br, bi, &best);
            else
                VO_LU(update_column)(ck, cj, k, n, br, bi);
        }
    }
    *uinv = u;
    return 0;
}

/* b = U^-1 b with the factors of small_lu_factor. */
VO_LU_STATIC void VO_LU(small_back_solve)(const double *A, size_t n, const double *dinv, double *b)
{
    VO_LU_UNROLL
    for (size_t k = n; k-- > 0;) {
        double sr = b[2 * k], si = b[2 * k + 1];
        VO_LU_UNROLL
        for (size_t j = k + 1; j < n; j++) {
            double ar = A[2 * (j * n + k)], ai = A[2 * (j * n + k) + 1];
            double xr = b[2 * j], xi = b[2 * j + 1];
            sr -= ar * xr - ai * xi;
            si -= ar * xi + ai * xr;
        }
        double dr = dinv[2 * k], di = dinv[2 * k + 1];
        b[2 * k] = sr * dr - si * di;
        b[2 * k + 1] = sr * di + si * dr;
    }
}

#undef VO_LU
#undef VO_LU_STATIC
#undef VO_LU_UNROLL
