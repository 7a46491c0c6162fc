/* core/fileio.h: atomic output files (write to a temporary, then rename) and staged result
 * directories (internal). */
#ifndef VO_FILEIO_IMPL_H
#define VO_FILEIO_IMPL_H

#include <stdio.h>
#include "core/error.h"

#define VO_PATH_MAX 4096

typedef struct vo_outfile {
    FILE *f;
    char path[VO_PATH_MAX];
    char tmp[VO_PATH_MAX];
} vo_outfile;

/* Open DIR/NAME for writing through a temporary DIR/.NAME.tmp.PID. On failure returns
 * VIBOPT_EIO with a message in errbuf (VO_ERRMSG_MAX bytes). */
vibopt_status vo_outfile_open(vo_outfile *o, const char *dir, const char *name, char *errbuf);

/* Flush, fsync, close and rename into place; on any failure the temporary is removed and
 * the previous file (if any) is left untouched. */
vibopt_status vo_outfile_commit(vo_outfile *o, char *errbuf);

/* Close and remove the temporary (after an error while writing). */
void vo_outfile_abort(vo_outfile *o);

/* mkdir -p DIR (mode 0777 & umask). */
vibopt_status vo_mkdirs(const char *dir, char *errbuf);

/* Remove a directory tree (no links followed). */
void vo_rmtree(const char *dir);

/* A fresh staging directory beside final_dir (refused when final_dir exists but is not
 * a vibopt results directory or an empty one). */
vibopt_status vo_stage_create(const char *final_dir, char *stage, size_t len, char *errbuf);

/* The results directory path: base itself when name is NULL, else base/name (name must be
 * a plain file-name component, not starting with '.'). Creates nothing. VIBOPT_EIO with a
 * message in errbuf when name is refused or the path does not fit in len bytes. */
vibopt_status vo_output_dir(const char *base, const char *name, char *dir, size_t len,
                            char *errbuf);

/* Put the staged results in place of final_dir atomically (rename, or an exchange with
 * renameat2 when final_dir exists), then delete the previous results. */
vibopt_status vo_stage_commit(const char *stage, const char *final_dir, char *errbuf);

#endif
