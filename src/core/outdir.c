/* core/outdir.c: the results directory: which directory may be replaced, the manifest of what
 * vibopt wrote in it, staged writing and its atomic swap, stale stages, no links followed. */
#define _GNU_SOURCE /* renameat2 (Linux, glibc >= 2.28) swaps two directories atomically */
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <fnmatch.h>
#include <limits.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>
#include "core/fileio.h"

#define FOREIGN_SHOWN 8 /* foreign files named in a refusal (then "and N more") */

/* ---- names ------------------------------------------------------------------------------ */

/* path without its trailing slashes ("/" stays "/") into buf. */
static void strip_slashes(const char *path, char *buf, size_t len)
{
    snprintf(buf, len, "%s", path);
    size_t n = strlen(buf);
    while (n > 1 && buf[n - 1] == '/')
        buf[--n] = '\0';
}

/* The last component of a stripped path. */
static const char *last_name(const char *stripped)
{
    const char *slash = strrchr(stripped, '/');
    return slash ? slash + 1 : stripped;
}

vibopt_status vo_output_name_check(const char *dir, char *errbuf)
{
    char buf[VO_PATH_MAX];
    if (!dir[0])
        return vo_set_error(errbuf, VIBOPT_EARG, "--out '': an empty directory name");
    strip_slashes(dir, buf, sizeof buf);
    const char *name = last_name(buf);
    if (!name[0] || !strcmp(name, ".") || !strcmp(name, ".."))
        return vo_set_error(errbuf, VIBOPT_EARG,
                            "%s: the results directory must end in a name (not '/', '.' or "
                            "'..'): it is replaced as a whole", dir);
    return VIBOPT_OK;
}

/* ---- what is in a results directory ------------------------------------------------------ */

typedef struct names {
    char **v;
    size_t n, cap;
} names;

static int names_add(names *s, const char *name)
{
    if (s->n == s->cap) {
        size_t cap = s->cap ? 2 * s->cap : 16;
        char **v = realloc(s->v, cap * sizeof *v);
        if (!v)
            return -1;
        s->v = v;
        s->cap = cap;
    }
    if (!(s->v[s->n] = strdup(name)))
        return -1;
    s->n++;
    return 0;
}

static void names_free(names *s)
{
    for (size_t i = 0; i < s->n; i++)
        free(s->v[i]);
    free(s->v);
    memset(s, 0, sizeof *s);
}

static int cmp_name(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

/* The entries of dir but . and .., sorted. -1 when dir cannot be read (errno set). */
static int list_dir(const char *dir, names *out)
{
    DIR *d = opendir(dir);
    if (!d)
        return -1;
    struct dirent *e;
    int rc = 0;
    while (rc == 0 && (e = readdir(d)) != NULL)
        if (strcmp(e->d_name, ".") && strcmp(e->d_name, ".."))
            rc = names_add(out, e->d_name);
    closedir(d);
    if (rc == 0 && out->n)
        qsort(out->v, out->n, sizeof *out->v, cmp_name);
    if (rc != 0)
        errno = ENOMEM;
    return rc;
}

/* The names the previous run's manifest lists (0 when there is none). */
static int read_manifest(const char *dir, names *out)
{
    char path[VO_PATH_MAX], line[VO_PATH_MAX];
    snprintf(path, sizeof path, "%s/%s", dir, VO_MANIFEST);
    FILE *f = vo_fopen_nofollow(path);
    if (!f)
        return 0;
    while (fgets(line, sizeof line, f)) {
        line[strcspn(line, "\n")] = '\0';
        if (line[0] && line[0] != '#' && names_add(out, line) != 0)
            break;
    }
    fclose(f);
    return 1;
}

/* What vibopt writes at a results directory's top level, for a directory written before the
 * manifest existed. */
static int legacy_output(const char *name)
{
    static const char *const patterns[] = {"results.json", "report.html", "report.md",
                                           "mounts.csv", "study", "plot-*.svg", "shock-*.csv",
                                           "harmonic-*.csv"};
    for (size_t i = 0; i < sizeof patterns / sizeof patterns[0]; i++)
        if (fnmatch(patterns[i], name, FNM_PERIOD) == 0)
            return 1;
    return 0;
}

static int listed(const names *s, const char *name)
{
    for (size_t i = 0; i < s->n; i++)
        if (!strcmp(s->v[i], name))
            return 1;
    return 0;
}

/* The entries of dir (listed in have) that vibopt did not write, into buf as "a, b and 3
 * more"; the number of them. */
static size_t foreign_files(const char *dir, const names *have, char *buf, size_t len)
{
    names man = {0};
    int manifest = read_manifest(dir, &man);
    size_t n = 0, used = 0;
    buf[0] = '\0';
    for (size_t i = 0; i < have->n; i++) {
        const char *e = have->v[i];
        int ours = !strcmp(e, VO_MANIFEST) || !strcmp(e, "study") ||
                   (manifest ? listed(&man, e) : legacy_output(e));
        if (ours)
            continue;
        if (n < FOREIGN_SHOWN && used < len)
            used += (size_t)snprintf(buf + used, len - used, "%s%s", n ? ", " : "", e);
        n++;
    }
    if (n > FOREIGN_SHOWN && used < len)
        snprintf(buf + used, len - used, " and %zu more", n - FOREIGN_SHOWN);
    names_free(&man);
    return n;
}

/* Only a directory vibopt wrote (it holds results.json and nothing vibopt did not write) or
 * an empty one may be replaced wholesale: --out /tmp must never swap /tmp away, nor a
 * replacement delete the user's files. VIBOPT_EARG (a refusal) or VIBOPT_EIO. */
static vibopt_status replaceable(const char *dir, int *exists, char *errbuf)
{
    struct stat st;
    *exists = 0;
    if (lstat(dir, &st) != 0)
        return errno == ENOENT ? VIBOPT_OK
                               : vo_set_error(errbuf, VIBOPT_EIO, "%s: %s", dir, strerror(errno));
    if (S_ISLNK(st.st_mode) || !S_ISDIR(st.st_mode))
        return vo_set_error(errbuf, VIBOPT_EARG,
                            "%s: exists and is a link or not a directory; refusing to replace it",
                            dir);
    *exists = 1;
    names have = {0};
    if (list_dir(dir, &have) != 0) {
        names_free(&have);
        return vo_set_error(errbuf, VIBOPT_EIO, "%s: cannot read: %s", dir, strerror(errno));
    }
    char foreign[512];
    int results = listed(&have, "results.json"), empty = have.n == 0;
    size_t nf = results ? foreign_files(dir, &have, foreign, sizeof foreign) : 0;
    names_free(&have);
    if (!empty && !results)
        return vo_set_error(errbuf, VIBOPT_EARG,
                            "%s: exists, is not empty and holds no results.json; refusing to "
                            "replace it (choose another --out)", dir);
    if (nf == 0)
        return VIBOPT_OK;
    return vo_set_error(errbuf, VIBOPT_EARG,
                        "%s: holds %zu file%s vibopt did not write (%s); replacing the results "
                        "would remove %s: move %s or choose another --out", dir, nf,
                        nf == 1 ? "" : "s", foreign, nf == 1 ? "it" : "them",
                        nf == 1 ? "it" : "them");
}

/* Refused when input (a problem file) lies inside dir (when both exist): a replacement of
 * dir would delete it. */
static vibopt_status input_outside(const char *dir, const char *input, char *errbuf)
{
    char rd[PATH_MAX], ri[PATH_MAX];
    if (!input || !realpath(dir, rd) || !realpath(input, ri))
        return VIBOPT_OK;
    size_t n = strlen(rd);
    if (strncmp(ri, rd, n) != 0 || (ri[n] != '/' && strcmp(rd, "/") != 0))
        return VIBOPT_OK;
    return vo_set_error(errbuf, VIBOPT_EARG,
                        "%s: holds the input file %s; replacing the results would delete it "
                        "(choose another --out or move the file)", dir, input);
}

/* The nearest existing ancestor of dir is a directory (else mkdir would fail late). */
static vibopt_status parent_usable(const char *dir, char *errbuf)
{
    char buf[VO_PATH_MAX];
    strip_slashes(dir, buf, sizeof buf);
    for (;;) {
        char *slash = strrchr(buf, '/');
        if (!slash)
            return VIBOPT_OK; /* relative to the working directory */
        if (slash == buf)
            slash[1] = '\0';
        else
            *slash = '\0';
        struct stat st;
        if (stat(buf, &st) == 0)
            return S_ISDIR(st.st_mode)
                       ? VIBOPT_OK
                       : vo_set_error(errbuf, VIBOPT_EARG, "%s: %s is not a directory", dir, buf);
        if (slash == buf)
            return VIBOPT_OK;
    }
}

/* ---- no links below the results directory ------------------------------------------------ */

/* The first entry at or below path (an lstat'ed st) that is a link, neither a directory nor
 * a regular file, or unreadable, into bad; 1 when found, 0 when none, -1 on a read error. */
static int find_unplain(const char *path, const struct stat *st, char *bad, size_t len)
{
    if (!S_ISDIR(st->st_mode)) {
        if (S_ISREG(st->st_mode))
            return 0;
        snprintf(bad, len, "%s", path);
        return 1;
    }
    names have = {0};
    if (list_dir(path, &have) != 0) {
        names_free(&have);
        return -1;
    }
    int rc = 0;
    char sub[VO_PATH_MAX];
    for (size_t i = 0; rc == 0 && i < have.n; i++) {
        struct stat cs;
        if ((size_t)snprintf(sub, sizeof sub, "%s/%s", path, have.v[i]) >= sizeof sub ||
            lstat(sub, &cs) != 0)
            rc = -1;
        else
            rc = find_unplain(sub, &cs, bad, len);
    }
    names_free(&have);
    return rc;
}

vibopt_status vo_tree_plain(const char *dir, char *errbuf)
{
    char bad[VO_PATH_MAX] = "";
    struct stat st;
    if (lstat(dir, &st) != 0)
        return errno == ENOENT ? VIBOPT_OK
                               : vo_set_error(errbuf, VIBOPT_EIO, "%s: %s", dir, strerror(errno));
    if (!S_ISDIR(st.st_mode)) /* a link, or a file where vibopt keeps a directory */
        return vo_set_error(errbuf, VIBOPT_EARG,
                            "%s: a symbolic link or not a directory inside the results; vibopt "
                            "writes through no link: remove it (or run without --resume)", dir);
    int rc = find_unplain(dir, &st, bad, sizeof bad);
    if (rc == 0)
        return VIBOPT_OK;
    if (rc < 0)
        return vo_set_error(errbuf, VIBOPT_EIO, "%s: cannot read: %s", dir, strerror(errno));
    return vo_set_error(errbuf, VIBOPT_EARG,
                        "%s: a symbolic link or special file inside the results; vibopt writes "
                        "through no link: remove it (or run without --resume)", bad);
}

vibopt_status vo_mkdir_plain(const char *dir, char *errbuf)
{
    struct stat st;
    if (mkdir(dir, 0777) != 0 && errno != EEXIST)
        return vo_set_error(errbuf, VIBOPT_EIO, "%s: cannot create: %s", dir, strerror(errno));
    if (lstat(dir, &st) != 0)
        return vo_set_error(errbuf, VIBOPT_EIO, "%s: %s", dir, strerror(errno));
    if (S_ISLNK(st.st_mode) || !S_ISDIR(st.st_mode))
        return vo_set_error(errbuf, VIBOPT_EARG,
                            "%s: a symbolic link or not a directory inside the results; vibopt "
                            "writes through no link: remove it", dir);
    return VIBOPT_OK;
}

FILE *vo_fopen_nofollow(const char *path)
{
    int fd = open(path, O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC);
    struct stat st;
    if (fd < 0)
        return NULL;
    if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
        close(fd);
        return NULL;
    }
    FILE *f = fdopen(fd, "r");
    if (!f)
        close(fd);
    return f;
}

/* ---- the checks before any computing ----------------------------------------------------- */

vibopt_status vo_output_check(const char *final_dir, const char *input, int carry_study,
                              char *errbuf)
{
    int exists;
    vibopt_status st = vo_output_name_check(final_dir, errbuf);
    if (st == VIBOPT_OK)
        st = parent_usable(final_dir, errbuf);
    if (st == VIBOPT_OK) /* first: the most precise refusal */
        st = input_outside(final_dir, input, errbuf);
    if (st == VIBOPT_OK)
        st = replaceable(final_dir, &exists, errbuf);
    if (st == VIBOPT_OK && exists && carry_study) {
        char study[VO_PATH_MAX + 8];
        snprintf(study, sizeof study, "%s/study", final_dir);
        st = vo_tree_plain(study, errbuf);
    }
    return st;
}

/* ---- stages ------------------------------------------------------------------------------ */

/* Split a stripped final_dir into the directory that holds it ("" for the working
 * directory) and its name. */
static void split_final(const char *final_dir, char *parent, size_t plen, char *base,
                        size_t blen)
{
    char buf[VO_PATH_MAX];
    strip_slashes(final_dir, buf, sizeof buf);
    char *slash = strrchr(buf, '/');
    snprintf(base, blen, "%s", slash ? slash + 1 : buf);
    if (!slash)
        snprintf(parent, plen, "%s", "");
    else if (slash == buf)
        snprintf(parent, plen, "%s", "/");
    else {
        *slash = '\0';
        snprintf(parent, plen, "%s", buf);
    }
}

/* The stage name's tail after ".BASE.new.": PID, then ".HOST" (none: a stage named before
 * the host was part of the name, taken as this host's). 1 when it is a stage of a process of
 * this host that no longer exists. */
static int stale_stage(const char *tail, const char *host)
{
    char *end;
    if (*tail < '0' || *tail > '9')
        return 0;
    errno = 0;
    long pid = strtol(tail, &end, 10);
    if (errno || pid <= 0 || pid > INT_MAX || (*end && (*end != '.' || strcmp(end + 1, host))))
        return 0;
    return pid != (long)getpid() && kill((pid_t)pid, 0) != 0 && errno == ESRCH;
}

void vo_clean_stale_temporaries(const char *dir)
{
    char host[72], path[2 * VO_PATH_MAX];
    names have = {0};
    vo_host_tag(host, sizeof host);
    if (list_dir(dir, &have) == 0)
        for (size_t i = 0; i < have.n; i++) {
            const char *e = have.v[i], *at = e;
            int stale = 0;
            while (e[0] == '.' && !stale && (at = strstr(at + 1, ".tmp.")) != NULL)
                stale = stale_stage(at + 5, host);
            struct stat st;
            snprintf(path, sizeof path, "%s/%s", dir, e);
            if (stale && lstat(path, &st) == 0 && S_ISREG(st.st_mode))
                unlink(path);
        }
    names_free(&have);
}

/* Remove the stages of final_dir that processes killed while writing left behind. */
static void clean_stale_stages(const char *parent, const char *base)
{
    char prefix[VO_PATH_MAX + 8], host[72], path[2 * VO_PATH_MAX];
    names have = {0};
    vo_host_tag(host, sizeof host);
    snprintf(prefix, sizeof prefix, ".%s.new.", base);
    size_t n = strlen(prefix);
    if (list_dir(parent[0] ? parent : ".", &have) == 0)
        for (size_t i = 0; i < have.n; i++)
            if (!strncmp(have.v[i], prefix, n) && stale_stage(have.v[i] + n, host)) {
                snprintf(path, sizeof path, "%s%s%s", parent, parent[0] && strcmp(parent, "/")
                         ? "/" : "", have.v[i]);
                vo_rmtree(path);
            }
    names_free(&have);
}

vibopt_status vo_stage_create(const char *final_dir, char *stage, size_t len, char *errbuf)
{
    int exists;
    char parent[VO_PATH_MAX], base[VO_PATH_MAX], host[72];
    vibopt_status st = vo_output_name_check(final_dir, errbuf);
    if (st == VIBOPT_OK)
        st = replaceable(final_dir, &exists, errbuf);
    if (st != VIBOPT_OK)
        return st;
    /* the stage sits beside the final directory so that rename stays on one file system */
    split_final(final_dir, parent, sizeof parent, base, sizeof base);
    vo_host_tag(host, sizeof host);
    int w = snprintf(stage, len, "%s%s.%s.new.%ld.%s", parent,
                     parent[0] && strcmp(parent, "/") ? "/" : "", base, (long)getpid(), host);
    if (w < 0 || (size_t)w >= len)
        return vo_set_error(errbuf, VIBOPT_EIO, "%s: path too long", final_dir);
    if (parent[0] && (st = vo_mkdirs(parent, errbuf)) != VIBOPT_OK)
        return st;
    clean_stale_stages(parent, base);
    vo_rmtree(stage);
    if (mkdir(stage, 0777) != 0)
        return vo_set_error(errbuf, VIBOPT_EIO, "%s: cannot create: %s", stage, strerror(errno));
    return VIBOPT_OK;
}

vibopt_status vo_manifest_write(const char *stage, char *errbuf)
{
    names have = {0};
    if (list_dir(stage, &have) != 0) {
        names_free(&have);
        return vo_set_error(errbuf, VIBOPT_EIO, "%s: cannot read: %s", stage, strerror(errno));
    }
    vo_outfile o;
    vibopt_status st = vo_outfile_open(&o, stage, VO_MANIFEST, errbuf);
    if (st == VIBOPT_OK) {
        fprintf(o.f, "# what vibopt wrote here; a later run replaces this directory only "
                "while it holds nothing else\n");
        for (size_t i = 0; i < have.n; i++)
            if (have.v[i][0] != '.')
                fprintf(o.f, "%s\n", have.v[i]);
        st = vo_outfile_commit(&o, errbuf);
    }
    names_free(&have);
    return st;
}

vibopt_status vo_stage_commit(const char *stage, const char *final_dir, char *errbuf)
{
    int exists;
    vibopt_status st = replaceable(final_dir, &exists, errbuf);
    if (st != VIBOPT_OK)
        return st;
    if (!exists) {
        if (rename(stage, final_dir) != 0)
            return vo_set_error(errbuf, VIBOPT_EIO, "%s: cannot rename into place: %s%s",
                                final_dir, strerror(errno),
                                errno == ENOTEMPTY || errno == EEXIST
                                    ? " (another run wrote it meanwhile; its results stay)" : "");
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
    if (!base[0])
        return vo_set_error(errbuf, VIBOPT_EARG, "--out '': an empty directory name");
    if (name && (!name[0] || strchr(name, '/') || name[0] == '.'))
        return vo_set_error(errbuf, VIBOPT_EARG, "refusing results name '%s'", name);
    if ((size_t)snprintf(dir, len, "%s%s%s", base, name ? "/" : "", name ? name : "") >= len)
        return vo_set_error(errbuf, VIBOPT_EARG, "%s: path too long", base);
    return VIBOPT_OK;
}
