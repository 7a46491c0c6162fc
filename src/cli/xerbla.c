/* cli/xerbla.c: LAPACK's error hooks for the vibopt command, silent (issue 21, item 13).
 *
 * The library checks what it hands to LAPACK (finite matrices, sizes it planned), so an
 * argument error cannot happen; should one still, LAPACK returns info < 0 and the library
 * reports the failure (exit 4), so the command's output keeps that one message instead of
 * OpenBLAS's and LAPACKE's own lines. These are defined in the command, not in the library:
 * a program using libvibopt keeps its LAPACK's error handling. The command is linked with
 * -fvisibility=hidden, so the two are exported explicitly: the shared OpenBLAS and LAPACKE
 * then call them instead of theirs. */
#include <stddef.h>

#if defined(__GNUC__)
#define VO_LAPACK_HOOK __attribute__((visibility("default")))
#else
#define VO_LAPACK_HOOK
#endif

VO_LAPACK_HOOK void xerbla_(const char *name, const int *info, size_t len);
VO_LAPACK_HOOK void LAPACKE_xerbla(const char *name, int info);

void xerbla_(const char *name, const int *info, size_t len)
{
    (void)name;
    (void)info;
    (void)len;
}

void LAPACKE_xerbla(const char *name, int info)
{
    (void)name;
    (void)info;
}
