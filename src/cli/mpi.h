/* cli/mpi.h: vibopt-mpi's MPI layer: the library's distributor (vibopt/parallel.h) on
 * MPI_COMM_WORLD. Compiled only into vibopt-mpi (make mpi). */
#ifndef VO_CLI_MPI_H
#define VO_CLI_MPI_H

#include "vibopt/parallel.h"
#include "vibopt/study.h"

/* cli_mpi_start: MPI_Init (argc, argv as main got them) and fill d; *local is the number
 * of ranks on this node (for the default thread count). 0 when done, else MPI failed (its
 * text in msg, cap bytes). */
int cli_mpi_start(int *argc, char ***argv, vibopt_distributor *d, int *local, char *msg,
                  size_t cap);

/* cli_mpi_guard: from now on, a SIGTERM (mpirun's when another rank ended, or a batch
 * system's) makes this rank print which of study s's variants a --resume run keeps (s
 * writing into dir) and exit 143; s NULL: a plain "stopped" line. cli_mpi_start set up
 * the plain case. s and dir borrowed until the next call. */
void cli_mpi_guard(const vibopt_study *s, const char *dir);

/* cli_mpi_end: MPI_Finalize. */
void cli_mpi_end(void);

#endif
