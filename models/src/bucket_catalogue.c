/* The bucket catalogue (mdl/bucket_catalogue.h): one family's entry of buckets.yaml as the
 * parametric bucket. */
#include <mdl/bucket_catalogue.h>
#include <mdl/cfg.h>
#include <mdl/data.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

static int read_size(mdl_ctx *ctx, mdl_node *fam, mdl_node *e, const char *label, mdl_bucket *b)
{
    double tilt = NAN;
    int rc = mdl_node_get_double(ctx, fam, "front_tilt_deg", MDL_REQUIRED, 0, 60, &tilt);
    const char *txt;
    if (!rc) rc = mdl_node_get_string(ctx, fam, "standard", "", &txt);
    if (!rc) rc = mdl_node_get_string(ctx, fam, "rule", "", &txt);
    if (!rc) rc = mdl_node_get_double(ctx, e, "width_m", MDL_REQUIRED, 1e-3, 10, &b->width_m);
    if (!rc) rc = mdl_node_get_double(ctx, e, "projection_m", MDL_REQUIRED, 1e-3, 10, &b->projection_m);
    if (!rc) rc = mdl_node_get_double(ctx, e, "height_m", MDL_REQUIRED, 1e-3, 10, &b->height_m);
    if (!rc) rc = mdl_node_get_double(ctx, e, "wall_m", MDL_REQUIRED, 1e-4, 1, &b->wall_m);
    if (!rc) rc = mdl_node_check_known(ctx, e, label);
    if (!rc) rc = mdl_node_check_known(ctx, fam, "family");
    b->front_tilt_rad = tilt * M_PI / 180;
    return rc;
}

int mdl_bucket_catalogue_find(mdl_ctx *ctx, const char *path, const char *family,
                              const char *size, mdl_bucket *b)
{
    char def[4096], known[512], wb[512];
    if (!path) {
        snprintf(def, sizeof def, "%s/buckets.yaml", mdl_data_dir());
        path = def;
    }
    mdl_cfg *cfg = NULL;
    int rc = mdl_cfg_open(ctx, path, &cfg);
    if (rc) return rc;
    mdl_node *fs = mdl_node_child(mdl_cfg_root(cfg), "families");
    mdl_node *fam = fs ? mdl_node_child(fs, family) : NULL;
    mdl_node *sz = fam ? mdl_node_child(fam, "sizes") : NULL;
    mdl_node *e = sz ? mdl_node_child(sz, size) : NULL;
    if (!fam) {
        mdl_node_keys(fs, known, sizeof known);
        rc = MDL_FAIL(ctx, MDL_E_INPUT, "%s: no bucket family '%s' (known: %s)", path, family, known);
    } else if (!e) {
        mdl_node_keys(sz, known, sizeof known);
        rc = MDL_FAIL(ctx, MDL_E_INPUT, "%s: %s: no size '%s' (the nominal width in mm; known: %s)",
                      mdl_node_where(sz ? sz : fam, wb, sizeof wb), family, size, known);
    } else {
        char label[160];
        snprintf(label, sizeof label, "%s.sizes.%s", family, size);
        rc = read_size(ctx, fam, e, label, b);
    }
    mdl_cfg_close(&cfg);
    return rc;
}
