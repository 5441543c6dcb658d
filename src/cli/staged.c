/* staged.c — the images of one `scanlit render`, written all or none.
 *
 * sl_image_write already keeps one file whole: it writes a temporary and
 * renames it.  A run that writes several (the image and its --terms) must
 * also not leave some of them new when a later one fails.  So each image
 * is first written under a pending name beside its own,
 * "<path>.part.<pid><ext>", and only when all are written are they renamed
 * to their names.  Before the first rename every destination is checked (a
 * folder there is an error) and each file already there is kept aside, as
 * a hard link "<path>.keep.<pid><ext>" (or, where the file system has no
 * hard links, by renaming it there); when a rename fails, those done are
 * undone and the old files put back, so every destination is as it was.
 * A failure removes the pending files and what was kept aside, and so does
 * SIGINT, SIGTERM or SIGHUP meanwhile: the handler undoes the renames done,
 * unlinks the pending names and sl_image_write's temporary of each
 * (sl_image_temp_name, first attempt), then dies of the signal as it would
 * have.  SIGKILL cannot be caught.  A name whose side names would pass
 * 255 bytes, a file name's usual limit, has its side names made from a
 * shorter prefix and its place in the run.
 */
#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include "cli.h"

#define MAX_STAGED 8
#define NAME_MAX_LEN 1280
/* a side name's last component, with room for sl_image_write's ".tmp.<pid>" */
#define SIDE_BASE_MAX 232

static char final_name[MAX_STAGED][NAME_MAX_LEN];
static char pending[MAX_STAGED][NAME_MAX_LEN];
static char kept_name[MAX_STAGED][NAME_MAX_LEN];
static char temp[MAX_STAGED][NAME_MAX_LEN + 32];
static volatile sig_atomic_t nstaged; /* entries the handler may remove */
/* the old file is at kept_name: 1 linked there, 2 moved there */
static volatile sig_atomic_t kept[MAX_STAGED];
static volatile sig_atomic_t renamed; /* entries renamed (or being renamed) to their names */
static int handlers;

/* Puts back what the commit has done (renamed, kept) and removes every
 * side file; only rename and unlink, so that the handler may call it. */
static void undo(void)
{
    int i;
    for (i = 0; i < nstaged; i++) {
        if (i < renamed && !kept[i])
            unlink(final_name[i]); /* there was none before */
        /* the old file back (when it is still there as well, the same
         * file's rename does nothing and the unlink drops the extra link);
         * if it cannot be put back, it stays aside, not lost */
        if (kept[i] && rename(kept_name[i], final_name[i]) == 0) {
            unlink(kept_name[i]);
            kept[i] = 0;
        }
        unlink(temp[i]);
        unlink(pending[i]);
    }
    renamed = 0;
}

static void on_signal(int sig)
{
    undo(); /* rename and unlink are async-signal-safe */
    signal(sig, SIG_DFL);
    raise(sig);
}

static void install_handlers(void)
{
    static const int sigs[] = {SIGINT, SIGTERM, SIGHUP};
    struct sigaction sa;
    int i;
    if (handlers)
        return;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    for (i = 0; i < 3; i++)
        sigaction(sigs[i], &sa, NULL);
    handlers = 1;
}

/* "<path>.<tag>.<pid><ext>", or, when its last component would be too long,
 * "<dir>/<prefix>.<tag>.<pid>.<k><ext>"; 0 when it does not fit in out. */
static int side_name(const char *path, const char *tag, int k, char *out)
{
    const char *ext = strrchr(path, '.'), *slash = strrchr(path, '/');
    const char *base = slash ? slash + 1 : path;
    long pid = (long)getpid();
    char suffix[64];
    size_t dir = (size_t)(base - path), blen = (size_t)(ext - base), n;
    n = (size_t)snprintf(suffix, sizeof suffix, ".%s.%ld%s", tag, pid, ext);
    if (strlen(base) + n <= SIDE_BASE_MAX)
        return (size_t)snprintf(out, NAME_MAX_LEN, "%s%s", path, suffix) < NAME_MAX_LEN;
    n = (size_t)snprintf(suffix, sizeof suffix, ".%s.%ld.%d%s", tag, pid, k, ext);
    if (blen > SIDE_BASE_MAX - n)
        blen = SIDE_BASE_MAX - n;
    return (size_t)snprintf(out, NAME_MAX_LEN, "%.*s%.*s%s", (int)dir, path, (int)blen, base,
                            suffix) < NAME_MAX_LEN;
}

int cli_stage_image(const char *path, int width, int height, const uint8_t *rgb)
{
    const char *ext = strrchr(path, '.');
    sl_error err;
    int k = nstaged;
    if (k == MAX_STAGED || !ext || strchr(ext, '/') ||
        (size_t)snprintf(final_name[k], NAME_MAX_LEN, "%s", path) >= NAME_MAX_LEN ||
        !side_name(path, "part", k, pending[k]) || !side_name(path, "keep", k, kept_name[k])) {
        fprintf(stderr, "%s: the output name is too long\n", path);
        cli_stage_abort();
        return EXIT_USAGE;
    }
    sl_image_temp_name(pending[k], 0, temp[k], sizeof temp[k]);
    install_handlers();
    kept[k] = 0;
    nstaged = k + 1; /* before the write: a signal during it removes its files */
    if (sl_image_write(pending[k], width, height, rgb, &err) != SL_OK) {
        snprintf(err.file, sizeof err.file, "%s", path); /* the output, not its pending name */
        cli_print_error(&err);
        cli_stage_abort();
        return EXIT_BAD_INPUT;
    }
    return 0;
}

/* Keeps the file at final_name[i], if any, aside at kept_name[i]. */
static int keep_aside(int i)
{
    struct stat st;
    if (lstat(final_name[i], &st) != 0) {
        if (errno == ENOENT)
            return 0;
        fprintf(stderr, "%s: cannot replace it: %s\n", final_name[i], strerror(errno));
        return EXIT_BAD_INPUT;
    }
    if (S_ISDIR(st.st_mode)) {
        fprintf(stderr, "%s: cannot replace it: %s\n", final_name[i], strerror(EISDIR));
        return EXIT_BAD_INPUT;
    }
    unlink(kept_name[i]);
    if (link(final_name[i], kept_name[i]) == 0) {
        kept[i] = 1;
    } else if (rename(final_name[i], kept_name[i]) == 0) {
        kept[i] = 2;
    } else {
        fprintf(stderr, "%s: cannot keep the old file aside as %s: %s\n", final_name[i],
                kept_name[i], strerror(errno));
        return EXIT_BAD_INPUT;
    }
    return 0;
}

int cli_stage_commit(void)
{
    int i, rc = 0, n = nstaged;
    renamed = 0;
    for (i = 0; i < nstaged && !rc; i++)
        rc = keep_aside(i);
    for (i = 0; i < nstaged && !rc; i++) {
        renamed = i + 1; /* before: a signal now undoes it whether or not it is done */
        if (rename(pending[i], final_name[i]) != 0) {
            fprintf(stderr, "%s: cannot rename %s over it: %s\n", final_name[i], pending[i],
                    strerror(errno));
            rc = EXIT_BAD_INPUT;
        }
    }
    if (rc)
        undo(); /* every destination as it was */
    nstaged = 0; /* from here on, a signal leaves things be */
    renamed = 0;
    for (i = 0; i < n; i++) {
        if (kept[i])
            unlink(kept_name[i]);
        kept[i] = 0;
    }
    return rc;
}

void cli_stage_abort(void)
{
    undo();
    nstaged = 0;
}
