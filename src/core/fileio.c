/* core/fileio.c: atomic output files, directory creation and removal (the results directory
 * itself: core/outdir.c). */
#define _GNU_SOURCE /* nftw */
#include <errno.h>
#include <ftw.h>
#include <stdlib.h>
#include <fcntl.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>
#include "core/fileio.h"

void vo_host_tag(char *buf, size_t len)
{
    char h[256] = "";
    if (gethostname(h, sizeof h - 1) != 0 || !h[0])
        snprintf(h, sizeof h, "localhost");
    size_t j = 0;
    for (size_t i = 0; h[i] && j + 1 < len && j < 64; i++)
        buf[j++] = (h[i] >= 'a' && h[i] <= 'z') || (h[i] >= 'A' && h[i] <= 'Z') ||
                           (h[i] >= '0' && h[i] <= '9') || h[i] == '-' || h[i] == '.'
                       ? h[i] : '_';
    buf[j] = '\0';
}

vibopt_status vo_outfile_open(vo_outfile *o, const char *dir, const char *name, char *errbuf)
{
    o->f = NULL;
    /* names come from the problem file (shock and harmonic names): never let one climb
     * out of the output directory */
    if (!name[0] || strchr(name, '/') || !strcmp(name, ".") || !strcmp(name, ".."))
        return vo_set_error(errbuf, VIBOPT_EIO, "%s: refusing output name '%s'", dir, name);
    int n1 = snprintf(o->path, sizeof o->path, "%s/%s", dir, name);
    char host[72];
    vo_host_tag(host, sizeof host);
    int n2 = snprintf(o->tmp, sizeof o->tmp, "%s/.%s.tmp.%ld.%s", dir, name, (long)getpid(),
                      host);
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
