/* core/fileio.c: atomic output files, staged result directories and directory creation. */
#define _GNU_SOURCE /* renameat2 (Linux, glibc >= 2.28) swaps two directories atomically */
#include <dirent.h>
#include <errno.h>
#include <ftw.h>
#include <stdlib.h>
#include <fcntl.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>
#include "core/fileio.h"

vibopt_status vo_outfile_open(vo_outfile *o, const char *dir, const char *name, char *errbuf)
{
    o->f = NULL;
    /* names come from the problem file (shock and harmonic names): never let one climb
     * out of the output directory */
    if (!name[0] || strchr(name, '/') || !strcmp(name, ".") || !strcmp(name, ".."))
        return vo_set_error(errbuf, VIBOPT_EIO, "%s: refusing output name '%s'", dir, name);
    int n1 = snprintf(o->path, sizeof o->path, "%s/%s", dir, name);
    int n2 = snprintf(o->tmp, sizeof o->tmp, "%s/.%s.tmp.%ld", dir, name, (long)getpid());
    if (n1 < 0 || n2 < 0 || (size_t)n2 >= sizeof o->tmp)
        return vo_set_error(errbuf, VIBOPT_EIO, "%s/%s: path too long", dir, name);
    /* O_EXCL | O_NOFOLLOW: a link planted under the temporary's name is not followed */
    remove(o->tmp);
    int fd = open(o->tmp, O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW, 0666);
    if (fd < 0)
        return vo_set_error(errbuf, VIBOPT_EIO, "%s: cannot write: %s", o->tmp, strerror(errno));
    o->f = fdopen(fd, "w");
    if (!o->f) {
        close(fd);
        remove(o->tmp);
        return vo_set_error(errbuf, VIBOPT_EIO, "%s: cannot write: %s", o->tmp, strerror(errno));
    }
    return VIBOPT_OK;
}

vibopt_status vo_outfile_commit(vo_outfile *o, char *errbuf)
{
    int bad = ferror(o->f) || fflush(o->f) != 0 || fsync(fileno(o->f)) != 0;
    int err = errno;
    if (fclose(o->f) != 0 && !bad) {
        bad = 1;
        err = errno;
    }
    o->f = NULL;
    if (bad) {
        remove(o->tmp);
        return vo_set_error(errbuf, VIBOPT_EIO, "%s: write failed: %s", o->path, strerror(err));
    }
    if (rename(o->tmp, o->path) != 0) {
        err = errno;
        remove(o->tmp);
        return vo_set_error(errbuf, VIBOPT_EIO, "%s: cannot rename into place: %s", o->path,
                            strerror(err));
    }
    return VIBOPT_OK;
}

void vo_outfile_abort(vo_outfile *o)
{
    if (o->f)
        fclose(o->f);
    o->f = NULL;
    remove(o->tmp);
}

vibopt_status vo_mkdirs(const char *dir, char *errbuf)
{
    char buf[VO_PATH_MAX];
    size_t len = strlen(dir);
    if (len == 0 || len >= sizeof buf)
        return vo_set_error(errbuf, VIBOPT_EIO, "%s: bad output directory", dir);
    memcpy(buf, dir, len + 1);
    for (size_t i = 1; i <= len; i++) {
        if (buf[i] != '/' && buf[i] != '\0')
            continue;
        char c = buf[i];
        buf[i] = '\0';
        if (mkdir(buf, 0777) != 0 && errno != EEXIST)
            return vo_set_error(errbuf, VIBOPT_EIO, "%s: cannot create: %s", buf, strerror(errno));
        buf[i] = c;
    }
    struct stat st;
    if (stat(dir, &st) != 0 || !S_ISDIR(st.st_mode))
        return vo_set_error(errbuf, VIBOPT_EIO, "%s: not a directory", dir);
    return VIBOPT_OK;
}

static int rm_entry(const char *path, const struct stat *sb, int flag, struct FTW *ftw)
{
    (void)sb;
    (void)flag;
    (void)ftw;
    return remove(path);
}

void vo_rmtree(const char *dir)
{
    nftw(dir, rm_entry, 16, FTW_DEPTH | FTW_PHYS);
}

static int dir_is_empty(const char *dir)
{
    DIR *d = opendir(dir);
    if (!d)
        return 0;
    struct dirent *e;
    int empty = 1;
    while (empty && (e = readdir(d)) != NULL)
        if (strcmp(e->d_name, ".") && strcmp(e->d_name, ".."))
            empty = 0;
    closedir(d);
    return empty;
}

/* Only a directory vibopt wrote (it holds results.json) or an empty one may be replaced
 * wholesale: --out /tmp must never swap /tmp away. */
static vibopt_status replaceable(const char *dir, int *exists, char *errbuf)
{
    struct stat st;
    *exists = 0;
    if (lstat(dir, &st) != 0)
        return errno == ENOENT ? VIBOPT_OK
                               : vo_set_error(errbuf, VIBOPT_EIO, "%s: %s", dir, strerror(errno));
    if (S_ISLNK(st.st_mode) || !S_ISDIR(st.st_mode))
        return vo_set_error(errbuf, VIBOPT_EIO,
                            "%s: exists and is a link or not a directory; refusing to replace it",
                            dir);
    *exists = 1;
    char probe[VO_PATH_MAX];
    snprintf(probe, sizeof probe, "%s/results.json", dir);
    if (access(probe, F_OK) == 0 || dir_is_empty(dir))
        return VIBOPT_OK;
    return vo_set_error(errbuf, VIBOPT_EIO,
                        "%s: exists, is not empty and holds no results.json; refusing to "
                        "replace it (choose another --out)", dir);
}

vibopt_status vo_stage_create(const char *final_dir, char *stage, size_t len, char *errbuf)
{
    int exists;
    vibopt_status st = replaceable(final_dir, &exists, errbuf);
    if (st != VIBOPT_OK)
        return st;
    /* the stage sits beside the final directory so that rename stays on one file system */
    char parent[VO_PATH_MAX];
    snprintf(parent, sizeof parent, "%s", final_dir);
    size_t n = strlen(parent);
    while (n > 1 && parent[n - 1] == '/')
        parent[--n] = '\0';
    char *slash = strrchr(parent, '/');
    const char *base = slash ? slash + 1 : parent;
    if (slash == parent)
        parent[1] = '\0';
    else if (slash)
        *slash = '\0';
    int w = slash ? snprintf(stage, len, "%s/.%s.new.%ld", slash == parent ? "" : parent, base,
                             (long)getpid())
                  : snprintf(stage, len, ".%s.new.%ld", base, (long)getpid());
    if (w < 0 || (size_t)w >= len)
        return vo_set_error(errbuf, VIBOPT_EIO, "%s: path too long", final_dir);
    if (slash && (st = vo_mkdirs(slash == parent ? "/" : parent, errbuf)) != VIBOPT_OK)
        return st;
    vo_rmtree(stage);
    if (mkdir(stage, 0777) != 0)
        return vo_set_error(errbuf, VIBOPT_EIO, "%s: cannot create: %s", stage, strerror(errno));
    return VIBOPT_OK;
}

vibopt_status vo_stage_commit(const char *stage, const char *final_dir, char *errbuf)
{
    int exists;
    vibopt_status st = replaceable(final_dir, &exists, errbuf);
    if (st != VIBOPT_OK)
        return st;
    if (!exists) {
        if (rename(stage, final_dir) != 0)
            return vo_set_error(errbuf, VIBOPT_EIO, "%s: cannot rename into place: %s",
                                final_dir, strerror(errno));
        return VIBOPT_OK;
    }
    /* one atomic swap: a reader (or a kill) sees the old set or the new set, never a mix */
    if (renameat2(AT_FDCWD, stage, AT_FDCWD, final_dir, RENAME_EXCHANGE) != 0)
        return vo_set_error(errbuf, VIBOPT_EIO, "%s: cannot swap in the new results: %s",
                            final_dir, strerror(errno));
    vo_rmtree(stage); /* now holds the previous results */
    return VIBOPT_OK;
}

vibopt_status vo_output_dir(const char *base, const char *name, char *dir, size_t len,
                            char *errbuf)
{
    if (name && (!name[0] || strchr(name, '/') || name[0] == '.'))
        return vo_set_error(errbuf, VIBOPT_EIO, "refusing results name '%s'", name);
    if ((size_t)snprintf(dir, len, "%s%s%s", base, name ? "/" : "", name ? name : "") >= len)
        return vo_set_error(errbuf, VIBOPT_EIO, "%s: path too long", base);
    return VIBOPT_OK;
}
