/* grow.h — arrays that grow as a parser fills them (internal). */
#ifndef SCANLIT_GROW_H
#define SCANLIT_GROW_H

#include <stdlib.h>

/* p itself when it has room for `need` elements of `elem` bytes (capacity
 * *cap), else a bigger block: `first` elements at first, then doubling, but
 * never more than max; NULL (p still valid) when memory is short or need
 * is over max. */
static inline void *sl_grow(void *p, int *cap, int need, int first, int max, size_t elem)
{
    void *q;
    int c = *cap ? *cap : first;
    if (need <= *cap)
        return p;
    if (need > max)
        return NULL; /* callers check their limit first; this keeps the loop finite */
    while (c < need)
        c = c > max / 2 ? max : 2 * c;
    if (c > max)
        c = max;
    q = realloc(p, (size_t)c * elem);
    if (q)
        *cap = c;
    return q;
}

#endif
