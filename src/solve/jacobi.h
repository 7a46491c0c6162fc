/* solve/jacobi.h: symmetric eigen-solve of small matrices by cyclic Jacobi (internal). */
#ifndef VO_JACOBI_H
#define VO_JACOBI_H

#include <stddef.h>

/* Largest order the Jacobi path takes; LAPACK (dsyevd) solves larger matrices. */
#define VO_JACOBI_MAX 12

/* vo_jacobi_eigen: eigenvalues and eigenvectors of the symmetric n x n matrix A
 * (column-major, leading dimension n, the upper triangle read; n <= VO_JACOBI_MAX), as
 * LAPACK's dsyevd('V') returns them: w ascending, A overwritten by orthonormal eigenvectors
 * in the same order. Each eigenvector's largest component (the first of equal ones) is made
 * positive, so the result does not depend on rotation order signs. Returns 0, or -1 when n
 * is too large, an entry of the upper triangle is not finite, or the sweeps did not converge (the caller then
 * solves with LAPACK; A and w are then undefined). Allocates nothing. */
int vo_jacobi_eigen(size_t n, double *A, double *w);

#endif
