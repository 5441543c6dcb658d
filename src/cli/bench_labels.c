/* bench_labels.c — see bench_labels.h. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "bench_labels.h"

/* The gap between a point and its label's nearest edge: more than the
 * half size of the marker at the point, which the label must not cover. */
#define OFFSET 7.0

void bench_labels_init(bench_labels *l, double x0, double y0, double x1, double y1)
{
    l->plot.x0 = x0;
    l->plot.y0 = y0;
    l->plot.x1 = x1;
    l->plot.y1 = y1;
    l->nreq = l->nmarkers = l->placed = l->dropped = 0;
}

void bench_labels_marker(bench_labels *l, double x, double y, double r)
{
    label_box *b;
    if (l->nmarkers >= LABEL_MARKERS)
        return;
    b = &l->marker[l->nmarkers++];
    b->x0 = x - r;
    b->y0 = y - r;
    b->x1 = x + r;
    b->y1 = y + r;
}

void bench_labels_want(bench_labels *l, double x, double y, const char *text,
                       const char *colour, int priority)
{
    label_req *q;
    if (l->nreq >= LABEL_MAX) {
        l->dropped++;
        return;
    }
    q = &l->req[l->nreq];
    q->x = x;
    q->y = y;
    snprintf(q->text, sizeof q->text, "%s", text);
    q->colour = colour;
    q->priority = priority;
    q->order = l->nreq++;
}

int bench_labels_overlap(const label_box *a, const label_box *b)
{
    return a->x0 < b->x1 && b->x0 < a->x1 && a->y0 < b->y1 && b->y0 < a->y1;
}

static int by_priority(const void *a, const void *b)
{
    const label_req *x = a, *y = b;
    if (x->priority != y->priority)
        return x->priority < y->priority ? -1 : 1;
    return (x->order > y->order) - (x->order < y->order);
}

/* Candidate k (0..7) of a w-wide label for the point (x, y): right, left,
 * above, below and the four corners. */
static label_box candidate(double x, double y, double w, int k)
{
    static const int dx[8] = {1, -1, 0, 0, 1, -1, 1, -1}, dy[8] = {0, 0, -1, 1, -1, -1, 1, 1};
    label_box b;
    double cx = dx[k] > 0 ? x + OFFSET : dx[k] < 0 ? x - OFFSET - w : x - 0.5 * w;
    double cy = dy[k] < 0 ? y - OFFSET - LABEL_H : dy[k] > 0 ? y + OFFSET : y - 0.5 * LABEL_H;
    b.x0 = cx;
    b.y0 = cy;
    b.x1 = cx + w;
    b.y1 = cy + LABEL_H;
    return b;
}

static int free_place(const bench_labels *l, const label_box *placed, int n, const label_box *b)
{
    int i;
    if (b->x0 < l->plot.x0 || b->x1 > l->plot.x1 || b->y0 < l->plot.y0 || b->y1 > l->plot.y1)
        return 0;
    for (i = 0; i < n; i++)
        if (bench_labels_overlap(&placed[i], b))
            return 0;
    for (i = 0; i < l->nmarkers; i++)
        if (bench_labels_overlap(&l->marker[i], b))
            return 0;
    return 1;
}

void bench_labels_write(bench_labels *l, FILE *f)
{
    label_box *placed = malloc(sizeof *placed * (size_t)(l->nreq ? l->nreq : 1));
    int i, k, n = 0;
    if (!placed) {
        l->dropped += l->nreq;
        return;
    }
    qsort(l->req, (size_t)l->nreq, sizeof l->req[0], by_priority);
    for (i = 0; i < l->nreq; i++) {
        const label_req *q = &l->req[i];
        double w = LABEL_CHAR_W * (double)strlen(q->text);
        for (k = 0; k < 8; k++) {
            label_box b = candidate(q->x, q->y, w, k);
            if (!free_place(l, placed, n, &b))
                continue;
            placed[n++] = b;
            /* baseline 2.5 pixels above the box's bottom: room for descenders */
            fprintf(f, "<text class=\"label\" data-box=\"%.1f %.1f %.1f %.1f\" x=\"%.1f\" "
                       "y=\"%.1f\" font-size=\"10\" fill=\"%s\">%s</text>\n",
                    b.x0, b.y0, b.x1, b.y1, b.x0, b.y1 - 2.5, q->colour, q->text);
            break;
        }
        if (k == 8)
            l->dropped++;
    }
    l->placed = n;
    free(placed);
}
