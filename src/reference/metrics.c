/* metrics.c — image comparison: coverage, exact / within-1 shares, max
 * error, RMSE, PSNR, and the error heat map.  See scanlit/metrics.h.
 *
 * Sums are exact integers (uint64_t: 255^2 * 3 * SL_MAX_IMAGE_SIDE^2, under
 * 2^46 at the default side of 16384), so the result does not depend on the
 * order pixels are visited in.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "scanlit/metrics.h"
#include "scanlit/render.h"

static int check_args(int width, int height, const uint8_t *a, const uint8_t *b, sl_error *err)
{
    if (!a || !b)
        return sl_error_set(err, "", 0, "compare: missing image");
    if (width < 1 || height < 1 || width > SL_MAX_IMAGE_SIDE || height > SL_MAX_IMAGE_SIDE)
        return sl_error_set(err, "", 0, "compare: bad image size %dx%d", width, height);
    return SL_OK;
}

/* 1 when pixel i counts as covered: the mask says so, or (no mask) it
 * differs from bg, or (no mask, no bg) always. */
static int covered(const uint8_t *rgb, const uint8_t *mask, const uint8_t *bg, size_t i)
{
    const uint8_t *p = rgb + 3 * i;
    if (mask)
        return mask[i] != 0;
    if (!bg)
        return 1;
    return p[0] != bg[0] || p[1] != bg[1] || p[2] != bg[2];
}

static int pixel_max_diff(const uint8_t *p, const uint8_t *q)
{
    int c, m = 0;
    for (c = 0; c < 3; c++) {
        int d = p[c] > q[c] ? p[c] - q[c] : q[c] - p[c];
        if (d > m)
            m = d;
    }
    return m;
}

int sl_metrics_compute(int width, int height, const uint8_t *a, const uint8_t *mask_a,
                       const uint8_t *b, const uint8_t *mask_b, const uint8_t bg[3],
                       sl_metrics *out, sl_error *err)
{
    size_t n, i;
    uint64_t sq = 0;
    long exact = 0, within1 = 0;
    int c;

    if (check_args(width, height, a, b, err) != SL_OK)
        return SL_FAIL;
    memset(out, 0, sizeof *out);
    n = (size_t)width * (size_t)height;
    out->pixels = (long)n;
    for (i = 0; i < n; i++) {
        int ca = covered(a, mask_a, bg, i), cb = covered(b, mask_b, bg, i);
        if (ca != cb)
            out->coverage_mismatch++;
        if (!ca || !cb)
            continue;
        out->covered_both++;
        for (c = 0; c < 3; c++) {
            int d = (int)a[3 * i + c] - (int)b[3 * i + c];
            int ad = d < 0 ? -d : d;
            sq += (uint64_t)(d * d);
            exact += ad == 0;
            within1 += ad <= 1;
            if (ad > out->max_abs)
                out->max_abs = ad;
        }
    }
    out->coverage_mismatch_pct = 100.0 * (double)out->coverage_mismatch / (double)n;
    out->channels = 3 * out->covered_both;
    if (out->channels == 0) {
        out->exact_pct = out->within1_pct = 100.0;
        out->psnr = SL_PSNR_CAP;
        return SL_OK;
    }
    out->exact_pct = 100.0 * (double)exact / (double)out->channels;
    out->within1_pct = 100.0 * (double)within1 / (double)out->channels;
    out->rmse = sqrt((double)sq / (double)out->channels);
    /* PSNR = 20 log10(255 / RMSE), capped where RMSE = 0 */
    out->psnr = out->rmse > 0.0 ? 20.0 * log10(255.0 / out->rmse) : SL_PSNR_CAP;
    if (out->psnr > SL_PSNR_CAP)
        out->psnr = SL_PSNR_CAP;
    return SL_OK;
}

const char *sl_metrics_format(const sl_metrics *m, char *buf, size_t size)
{
    if (size == 0)
        return buf;
    snprintf(buf, size, "coverage_mismatch=%ld (%.4f%%) exact=%.4f%% within1=%.4f%% max=%d rmse=%.3f",
             m->coverage_mismatch, m->coverage_mismatch_pct, m->exact_pct, m->within1_pct,
             m->max_abs, m->rmse);
    return buf;
}

static uint8_t ramp(int v, int lo, int len)
{
    return (uint8_t)(((v - lo) * 255 + len / 2) / len);
}

/* black (0) -> blue (64) -> green (128) -> yellow (192) -> white (255) */
void sl_heat_color(int v, uint8_t rgb[3])
{
    v = v < 0 ? 0 : (v > 255 ? 255 : v);
    if (v <= 64) {
        rgb[0] = 0; rgb[1] = 0; rgb[2] = ramp(v, 0, 64);
    } else if (v <= 128) {
        rgb[0] = 0; rgb[1] = ramp(v, 64, 64); rgb[2] = (uint8_t)(255 - rgb[1]);
    } else if (v <= 192) {
        rgb[0] = ramp(v, 128, 64); rgb[1] = 255; rgb[2] = 0;
    } else {
        rgb[0] = 255; rgb[1] = 255; rgb[2] = ramp(v, 192, 63);
    }
}

/* Largest per-pixel difference over the pixels both images cover. */
static int largest_diff(size_t n, const uint8_t *a, const uint8_t *mask_a, const uint8_t *b,
                        const uint8_t *mask_b, const uint8_t *bg)
{
    size_t i;
    int m = 0;
    for (i = 0; i < n; i++) {
        if (covered(a, mask_a, bg, i) && covered(b, mask_b, bg, i)) {
            int d = pixel_max_diff(a + 3 * i, b + 3 * i);
            if (d > m)
                m = d;
        }
    }
    return m;
}

int sl_metrics_heatmap(int width, int height, const uint8_t *a, const uint8_t *mask_a,
                       const uint8_t *b, const uint8_t *mask_b, const uint8_t bg[3],
                       int amplify, uint8_t *out, sl_error *err)
{
    size_t n, i;
    double scale;

    if (check_args(width, height, a, b, err) != SL_OK)
        return SL_FAIL;
    if (!out)
        return sl_error_set(err, "", 0, "heat map: missing output buffer");
    n = (size_t)width * (size_t)height;
    if (amplify > 0) {
        scale = (double)amplify;
    } else {
        int m = largest_diff(n, a, mask_a, b, mask_b, bg);
        scale = m > 0 ? 255.0 / (double)m : 1.0;
    }
    for (i = 0; i < n; i++) {
        int ca = covered(a, mask_a, bg, i), cb = covered(b, mask_b, bg, i);
        uint8_t *o = out + 3 * i;
        if (ca && cb) {
            double v = (double)pixel_max_diff(a + 3 * i, b + 3 * i) * scale;
            sl_heat_color(v >= 255.0 ? 255 : (int)(v + 0.5), o);
        } else if (ca || cb) {
            o[0] = SL_HEAT_MISMATCH_R; o[1] = SL_HEAT_MISMATCH_G; o[2] = SL_HEAT_MISMATCH_B;
        } else {
            o[0] = o[1] = o[2] = SL_HEAT_EMPTY;
        }
    }
    return SL_OK;
}
