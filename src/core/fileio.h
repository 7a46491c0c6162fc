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

/* This host's name as it goes into temporary names: letters, digits, '-' and '.' only (at
 * most 64 characters). */
void vo_host_tag(char *buf, size_t len);

/* Open DIR/NAME for writing through a temporary DIR/.NAME.tmp.PID.HOST. On failure returns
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

/* ---- the results directory (core/outdir.c) ---- */

/* The manifest a staged results directory holds: the names vibopt wrote at its top level. */
#define VO_MANIFEST ".vibopt-files"

/* The results directory's path ends in a name (not "", "/", "." or ".."): it is replaced as
 * a whole. VIBOPT_EARG with a message in errbuf. */
vibopt_status vo_output_name_check(const char *dir, char *errbuf);

/* Before any computing: may final_dir become a staged results directory? Its name (as
 * vo_output_name_check), its nearest existing ancestor a directory, and when it exists: a
 * directory, not a link, empty or holding results.json and nothing vibopt did not write (the
 * manifest's names, or for an older directory the names vibopt writes; the refusal lists the
 * others), not holding input (the problem file; NULL: none); with carry_study no link or
 * special file below final_dir/study. VIBOPT_OK, VIBOPT_EARG (refused) or VIBOPT_EIO. */
vibopt_status vo_output_check(const char *final_dir, const char *input, int carry_study,
                              char *errbuf);

/* A fresh staging directory beside final_dir, named .NAME.new.PID.HOST, after removing the
 * stages of final_dir that processes of this host no longer running left behind (a kill -9
 * while writing). Refused (VIBOPT_EARG) when final_dir's name or contents forbid replacing
 * it, as in vo_output_check; VIBOPT_EIO when the stage cannot be made. */
vibopt_status vo_stage_create(const char *final_dir, char *stage, size_t len, char *errbuf);

/* Write stage/.vibopt-files: the sorted names at the stage's top level. */
vibopt_status vo_manifest_write(const char *stage, char *errbuf);

/* The results directory path: base itself when name is NULL, else base/name (name must be
 * a plain file-name component, not starting with '.'). Creates nothing. VIBOPT_EARG with a
 * message in errbuf when base is empty, name is refused or the path does not fit in len. */
vibopt_status vo_output_dir(const char *base, const char *name, char *dir, size_t len,
                            char *errbuf);

/* Put the staged results in place of final_dir atomically (rename, or an exchange with
 * renameat2 when final_dir exists), then delete the previous results. */
vibopt_status vo_stage_commit(const char *stage, const char *final_dir, char *errbuf);

/* Remove the temporaries DIR/.NAME.tmp.PID.HOST (or the older .NAME.tmp.PID) that processes
 * of this host no longer running left behind (killed while writing into DIR directly, as a
 * study does). */
void vo_clean_stale_temporaries(const char *dir);

/* No symbolic link, special file or unreadable entry at or below dir (absent: fine);
 * VIBOPT_EARG naming the first one met. */
vibopt_status vo_tree_plain(const char *dir, char *errbuf);

/* mkdir DIR (one level), or DIR exists as a directory that is not a symbolic link; else
 * VIBOPT_EARG (a link or a file) or VIBOPT_EIO. */
vibopt_status vo_mkdir_plain(const char *dir, char *errbuf);

/* Open a regular file for reading without following a link at its name (NULL otherwise). */
FILE *vo_fopen_nofollow(const char *path);

#endif
