/* fileio.c: atomic output files and directory creation. */
#include <errno.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>
#include "fileio_impl.h"

vibopt_status vo_outfile_open(vo_outfile *o, const char *dir, const char *name, char *errbuf)
{
    o->f = NULL;
    int n1 = snprintf(o->path, sizeof o->path, "%s/%s", dir, name);
    int n2 = snprintf(o->tmp, sizeof o->tmp, "%s/.%s.tmp.%ld", dir, name, (long)getpid());
    if (n1 < 0 || n2 < 0 || (size_t)n2 >= sizeof o->tmp)
        return vo_set_error(errbuf, VIBOPT_EIO, "%s/%s: path too long", dir, name);
    o->f = fopen(o->tmp, "w");
    if (!o->f)
        return vo_set_error(errbuf, VIBOPT_EIO, "%s: cannot write: %s", o->tmp, strerror(errno));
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
