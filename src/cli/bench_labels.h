/* bench_labels.h — labels on the bench chart that never overlap.
 *
 * The chart asks for a label beside each point it wants named; the placer
 * takes the requests in order of priority (lower first; equal priorities
 * in the order asked), tries eight places around the point and keeps the
 * first whose box lies inside the plot and overlaps no label placed
 * before and no marker; a label with no such place is dropped.  A box is
 * estimated from the text: LABEL_CHAR_W pixels a character (wider than a
 * digit of 10-pixel DejaVu Sans or Helvetica) and LABEL_H high.  Each
 * label is written as <text class="label" data-box="x0 y0 x1 y1">.
 */
#ifndef SCANLIT_CLI_BENCH_LABELS_H
#define SCANLIT_CLI_BENCH_LABELS_H

#include <stdio.h>

#define LABEL_CHAR_W 6.5
#define LABEL_H 11.0
#define LABEL_MAX 1024   /* requests a panel; more are dropped */
#define LABEL_MARKERS 1024

typedef struct label_box {
    double x0, y0, x1, y1;
} label_box;

typedef struct label_req {
    double x, y;        /* the point */
    char text[24];
    const char *colour;
    int priority, order;
} label_req;

typedef struct bench_labels {
    label_box plot;
    label_req req[LABEL_MAX];
    int nreq;
    label_box marker[LABEL_MARKERS];
    int nmarkers;
    int placed, dropped; /* after bench_labels_write */
} bench_labels;

void bench_labels_init(bench_labels *l, double x0, double y0, double x1, double y1);
/* A marker of radius r at (x, y) that no label may cover. */
void bench_labels_marker(bench_labels *l, double x, double y, double r);
/* Asks for text beside (x, y). */
void bench_labels_want(bench_labels *l, double x, double y, const char *text,
                       const char *colour, int priority);
/* Places the labels asked for and writes the ones placed. */
void bench_labels_write(bench_labels *l, FILE *f);
/* 1 when the two boxes share more than a boundary. */
int bench_labels_overlap(const label_box *a, const label_box *b);

#endif
