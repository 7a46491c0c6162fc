/* solve/assemble_impl.h: mount kinematics shared by the analyses (internal). */
#ifndef VO_ASSEMBLE_IMPL_H
#define VO_ASSEMBLE_IMPL_H

#include "model/problem_impl.h"
#include "vibopt/assemble.h"

/* The mounts' kinematics of the design a system was last assembled from: each analysis of
 * that design reads them instead of rebuilding them (vibopt_system_run fills them). */
struct vibopt_system_maps {
    size_t nmounts;
    double *G; /* 36 per mount: Gb then Gt, as vo_mount_map */
    double *T; /* 9 per mount: the local axes, as vo_mount_map */
    double *orient; /* 3 per mount: the orientation T was computed from (NaN: none yet);
                     * T is recomputed only when the orientation changes */
    int damping;    /* 1: C and Kh are of the last run's design; 0: NaN (a stiffness run) */
};

/* vo_system_run_stiffness: vibopt_system_run for M, K and the maps only, C and Kh set to
 * NaN: for the objective's loops that need no damping (modes and statics). Allocates
 * nothing. */
vibopt_status vo_system_run_stiffness(vibopt_system *s, const vibopt_problem *p);

/* Local deflection [u v w] of mount i of p for the DOF vector q, through s's maps when s
 * was assembled from p (same mount count; otherwise built here as vo_mount_local does). */
void vo_system_mount_local(const vibopt_system *s, const vibopt_problem *p, size_t i,
                           const double *q, double out[3]);

/* Mount m's local-deflection map: d_local = Gb q_body + Gt q_to, with Gb, Gt 3x6
 * row-major (Gt already carries the minus sign; zero when m goes to ground).
 * Also returns T (row-major, columns u v w) when T != NULL. */
void vo_mount_map(const vibopt_problem *p, const vo_mount *m, double Gb[18], double Gt[18],
                  double T[9]);

/* Mount m's rotational map (contract 10.4): the rotation difference of its ends about its
 * local axes, theta = Hb q_body + Ht q_to, Hb = T^T E_r (zero translation columns), Ht =
 * -Hb (zero when m goes to ground); T row-major, columns u v w. */
void vo_mount_rot_map(const vo_mount *m, const double T[9], double Hb[18], double Ht[18]);

/* That rotation difference [a b c] (rad) of mount m for the DOF vector q. */
void vo_mount_rot_local(const vibopt_problem *p, const vo_mount *m, const double *q,
                        double out[3]);

/* Local deflection [u v w] of mount m for the DOF vector q (length 6 n). */
void vo_mount_local(const vibopt_problem *p, const vo_mount *m, const double *q,
                    double out[3]);

/* Generalised load of a force f at global point P on body b, and a moment mo, added
 * into F (length 6 n): [f; (P - cog) x f + mo]. */
void vo_point_load(const vibopt_problem *p, size_t b, const double P[3], const double f[3],
                   const double mo[3], double *F);

/* Mount m's global 3x3 stiffness T diag(k) T^T (row-major). */
void vo_mount_global_k(const vo_mount *m, double Kp[9]);

/* The 9x3 least-squares system D c = rhs (row-major) of body's centre of stiffness. */
void vo_cos_system(const vibopt_problem *p, size_t body, double D[27], double rhs[9]);

/* vo_cos_system through the mount axes of s when s (may be NULL) was assembled from p. */
void vo_cos_system_maps(const vibopt_problem *p, const vibopt_system *s, size_t body,
                        double D[27], double rhs[9]);

#endif
