/* cli/mpi.c: the distributor of vibopt-mpi on MPI_COMM_WORLD (see cli/mpi.h). The library
 * knows nothing of MPI: it calls these two collectives at the same points on every rank. */
#include <pthread.h>
#include <semaphore.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <mpi.h>
#include "cli/mpi.h"

/* Item i belongs to rank i % size: rank r's items are packed (in order), all-gathered as
 * one block per rank, and unpacked into their places. Raw doubles travel bit for bit. */
static int mpi_allgather(void *ctx, double *rows, size_t n, size_t width)
{
    (void)ctx;
    int rank, size;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    size_t R = (size_t)size, per = (n + R - 1) / R; /* items of the busiest rank */
    if (per * width > (size_t)INT32_MAX / 2)
        return 1;
    size_t total = per * width * (R + 1);
    double *buf = malloc((total ? total : 1) * sizeof *buf);
    if (!buf)
        return 1;
    double *mine = buf + per * width * R;
    size_t k = 0;
    for (size_t i = (size_t)rank; i < n; i += R, k++)
        memcpy(mine + k * width, rows + i * width, width * sizeof *rows);
    int rc = MPI_Allgather(mine, (int)(per * width), MPI_DOUBLE, buf, (int)(per * width),
                           MPI_DOUBLE, MPI_COMM_WORLD);
    for (size_t r = 0; rc == MPI_SUCCESS && r < R; r++) {
        k = 0;
        for (size_t i = r; i < n; i += R, k++)
            memcpy(rows + i * width, buf + (r * per + k) * width, width * sizeof *rows);
    }
    free(buf);
    return rc != MPI_SUCCESS;
}

/* The lowest key wins (ties: the lowest rank); its owner broadcasts status and message. */
static int mpi_agree(void *ctx, size_t *key, int *status, char *msg, size_t cap)
{
    (void)ctx;
    int rank, size;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    unsigned long long *keys = malloc((size_t)size * sizeof *keys);
    if (!keys || cap > INT32_MAX) {
        free(keys);
        return 1;
    }
    unsigned long long mine = (unsigned long long)*key;
    int rc = MPI_Allgather(&mine, 1, MPI_UNSIGNED_LONG_LONG, keys, 1, MPI_UNSIGNED_LONG_LONG,
                           MPI_COMM_WORLD);
    int root = 0;
    for (int r = 1; r < size; r++)
        if (keys[r] < keys[root])
            root = r;
    unsigned long long best = keys[root];
    free(keys);
    if (rc != MPI_SUCCESS)
        return 1;
    *key = best == (unsigned long long)SIZE_MAX ? SIZE_MAX : (size_t)best;
    if (*key == SIZE_MAX)
        return 0; /* nobody reports anything */
    if (MPI_Bcast(status, 1, MPI_INT, root, MPI_COMM_WORLD) != MPI_SUCCESS ||
        MPI_Bcast(msg, (int)cap, MPI_CHAR, root, MPI_COMM_WORLD) != MPI_SUCCESS)
        return 1;
    msg[cap - 1] = '\0';
    return 0;
}

/* ---- a rank stopped from outside ------------------------------------------------------
 * When a rank dies, mpirun ends the others with SIGTERM (then SIGKILL); a batch system
 * cancelling the job does the same. The handler only wakes a thread that waits for it (the
 * main thread may be deep in an optimisation or an MPI call), which says what a --resume
 * run keeps and exits. */
typedef struct guard {
    const vibopt_study *study;
    const char *dir;
} guard;

static sem_t term_sem;
static _Atomic(const guard *) guarded;
static guard guard_slot;
static int term_rank;

static void on_sigterm(int sig)
{
    (void)sig;
    sem_post(&term_sem); /* async-signal-safe */
}

static void say_stopped(void)
{
    const guard *g = atomic_load(&guarded);
    const char *why = "stopped by SIGTERM (another rank ended, or the job was cancelled)";
    if (!g) {
        fprintf(stderr, "vibopt: rank %d: %s\n", term_rank, why);
        return;
    }
    char names[2048];
    size_t count = 0, kept = vibopt_study_kept(g->study, &count, names, sizeof names);
    if (kept == 0)
        fprintf(stderr, "vibopt: rank %d: %s: none of the %zu variants had finished in %s; "
                "the same command runs them all\n", term_rank, why, count, g->dir);
    else
        fprintf(stderr, "vibopt: rank %d: %s: %zu of %zu variants finished and are kept in "
                "%s/variants (%s); the same command with --resume continues from them%s\n",
                term_rank, why, kept, count, g->dir, names,
                kept == count ? " and completes the study" : "");
}

static void *term_watch(void *arg)
{
    (void)arg;
    while (sem_wait(&term_sem) != 0)
        ;
    say_stopped();
    fflush(stderr);
    _exit(128 + SIGTERM);
}

/* The watcher and the handler; 1 when they cannot be set up (the rank then just dies). */
static int watch_sigterm(int rank)
{
    pthread_t t;
    term_rank = rank;
    if (sem_init(&term_sem, 0, 0) != 0 || pthread_create(&t, NULL, term_watch, NULL) != 0)
        return 1;
    pthread_detach(t);
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_sigterm;
    sigemptyset(&sa.sa_mask);
    return sigaction(SIGTERM, &sa, NULL) != 0;
}

void cli_mpi_guard(const vibopt_study *s, const char *dir)
{
    if (!s) {
        atomic_store(&guarded, NULL);
        return;
    }
    atomic_store(&guarded, NULL); /* the slot is not read while it changes */
    guard_slot.study = s;
    guard_slot.dir = dir;
    atomic_store(&guarded, &guard_slot);
}

int cli_mpi_start(int *argc, char ***argv, vibopt_distributor *d, int *local, char *msg,
                  size_t cap)
{
    int provided = 0, len = 0;
    /* the library's threads never call MPI: the callbacks run on the main thread */
    int rc = MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);
    if (rc == MPI_SUCCESS) {
        MPI_Comm node;
        memset(d, 0, sizeof *d);
        MPI_Comm_rank(MPI_COMM_WORLD, &d->rank);
        MPI_Comm_size(MPI_COMM_WORLD, &d->size);
        d->allgather = mpi_allgather;
        d->agree = mpi_agree;
        *local = 1;
        (void)watch_sigterm(d->rank);
        if (MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &node) ==
            MPI_SUCCESS) {
            MPI_Comm_size(node, local);
            MPI_Comm_free(&node);
        }
        return 0;
    }
    char text[MPI_MAX_ERROR_STRING] = "";
    MPI_Error_string(rc, text, &len);
    snprintf(msg, cap, "MPI could not start: %s", text);
    return 1;
}

void cli_mpi_end(void) { MPI_Finalize(); }
