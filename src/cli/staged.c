/* staged.c — the images of one `scanlit render`, written all or none.
 *
 * sl_image_write already keeps one file whole: it writes a temporary and
 * renames it.  A run that writes several (the image and its --terms) must
 * also not leave some of them new when a later one fails.  So each image
 * is first written under a pending name beside its own,
 * "<path>.part.<pid><ext>", and only when all are written are they renamed
 * to their names; a failure removes the pending ones.  So does SIGINT,
 * SIGTERM or SIGHUP meanwhile: the handler unlinks the pending names and
 * sl_image_write's temporary of each (sl_image_temp_name, first attempt),
 * then dies of the signal as it would have.  SIGKILL cannot be caught.
 * SIGXFSZ is ignored, so that a file-size limit is an error like any other
 * write's.
 */
#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>
#include "cli.h"

#define MAX_STAGED 8
#define NAME_MAX_LEN 1280

static char final_name[MAX_STAGED][NAME_MAX_LEN];
static char pending[MAX_STAGED][NAME_MAX_LEN];
static char temp[MAX_STAGED][NAME_MAX_LEN + 32];
static volatile sig_atomic_t nstaged; /* entries the handler may remove */
static int handlers;

static void unlink_pending(void)
{
    int i;
    for (i = 0; i < nstaged; i++) {
        unlink(temp[i]);
        unlink(pending[i]);
    }
}

static void on_signal(int sig)
{
    unlink_pending(); /* unlink is async-signal-safe */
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
    /* past a file-size limit (ulimit -f) a write then fails with EFBIG,
     * which sl_image_write reports and cleans up, instead of killing us */
    signal(SIGXFSZ, SIG_IGN);
    handlers = 1;
}

int cli_stage_image(const char *path, int width, int height, const uint8_t *rgb)
{
    const char *ext = strrchr(path, '.');
    long pid = (long)getpid();
    sl_error err;
    int k = nstaged;
    if (k == MAX_STAGED || !ext ||
        (size_t)snprintf(final_name[k], NAME_MAX_LEN, "%s", path) >= NAME_MAX_LEN ||
        (size_t)snprintf(pending[k], NAME_MAX_LEN, "%s.part.%ld%s", path, pid, ext) >= NAME_MAX_LEN) {
        fprintf(stderr, "%s: the output name is too long\n", path);
        cli_stage_abort();
        return EXIT_USAGE;
    }
    sl_image_temp_name(pending[k], 0, temp[k], sizeof temp[k]);
    install_handlers();
    nstaged = k + 1; /* before the write: a signal during it removes its files */
    if (sl_image_write(pending[k], width, height, rgb, &err) != SL_OK) {
        snprintf(err.file, sizeof err.file, "%s", path); /* the output, not its pending name */
        cli_print_error(&err);
        cli_stage_abort();
        return EXIT_BAD_INPUT;
    }
    return 0;
}

int cli_stage_commit(void)
{
    int i, rc = 0;
    for (i = 0; i < nstaged && !rc; i++)
        if (rename(pending[i], final_name[i]) != 0) {
            fprintf(stderr, "%s: cannot rename %s over it\n", final_name[i], pending[i]);
            rc = EXIT_BAD_INPUT;
        }
    if (rc) {
        /* those renamed stay: they are whole; the rest go */
        int k;
        for (k = i; k < nstaged; k++)
            unlink(pending[k]);
    }
    nstaged = 0;
    return rc;
}

void cli_stage_abort(void)
{
    unlink_pending();
    nstaged = 0;
}
