/* The casing around any elevator, derived from its drums and buckets, and bucket meshes from
 * STL files.
 *
 * Each casing dimension is derived from the buckets' sweep with a clearance, so that no bucket
 * touches a wall: a bucket reaching e = rear offset + projection outward of the pitch line and
 * h long along it runs, on a drum of pitch radius r, with its rim corner on the radius
 * sweep = sqrt((r + e)^2 + h^2). A machine file or a case may give any dimension instead
 * (mdl_casing_spec); the clearances are the defaults of docs/machine-format.md ("Casing"). */
#include <mdl/elevator.h>

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <dem/dem.h>
#include <dem/part.h>

mdl_casing_spec mdl_casing_spec_none(void)
{
    mdl_casing_spec s;
    double *v = (double *)&s;
    for (size_t i = 0; i < sizeof s / sizeof(double); i++) v[i] = NAN;
    return s;
}

/* an optional key: *out keeps its value (NaN: not given) when the key is absent */
static int opt(mdl_ctx *ctx, mdl_node *sec, const char *key, double lo, double hi, double *out)
{
    if (!mdl_node_child(sec, key)) return MDL_OK;
    return mdl_node_get_double(ctx, sec, key, MDL_REQUIRED, lo, hi, out);
}

static int opt2(mdl_ctx *ctx, mdl_node *sec, const char *key, double *out)
{
    if (!mdl_node_child(sec, key)) return MDL_OK;
    return mdl_node_get_vec(ctx, sec, key, 2, 1, out);
}

int mdl_casing_spec_read(mdl_ctx *ctx, mdl_node *sec, mdl_casing_spec *s)
{
    int rc;
    if (!sec) return MDL_OK;
    if ((rc = opt(ctx, sec, "half_width_m", 1e-4, 100, &s->half_width_m)) ||
        (rc = opt(ctx, sec, "outer_x_m", 1e-4, 100, &s->outer_x_m)) ||
        (rc = opt(ctx, sec, "divider_x_m", 1e-4, 100, &s->divider_x_m)) ||
        (rc = opt(ctx, sec, "divider_clearance_m", 0, 1000, &s->divider_clearance_m)) ||
        (rc = opt(ctx, sec, "boot_floor_z_m", -100, 100, &s->boot_floor_z_m)) ||
        (rc = opt(ctx, sec, "boot_floor_half_m", 0, 100, &s->boot_floor_half_m)) ||
        (rc = opt(ctx, sec, "boot_clearance_m", 0, 0.1, &s->boot_clearance_m)) ||
        (rc = opt(ctx, sec, "roof_clearance_m", 0, 100, &s->roof_clearance_m)) ||
        (rc = opt2(ctx, sec, "feed_outlet_m", s->feed_outlet_m)) ||
        (rc = opt(ctx, sec, "feed_angle_deg", 5, 85, &s->feed_angle_deg)) ||
        (rc = opt(ctx, sec, "feed_length_m", 1e-4, 100, &s->feed_length_m)) ||
        (rc = opt2(ctx, sec, "feed_opening_z_m", s->feed_opening_z_m)) ||
        (rc = opt(ctx, sec, "discharge_lip_x_m", 1e-4, 100, &s->discharge_lip_x_m)) ||
        (rc = opt(ctx, sec, "discharge_lip_below_head_m", -100, 100,
                  &s->discharge_lip_below_head_m)) ||
        (rc = opt(ctx, sec, "discharge_angle_deg", 5, 85, &s->discharge_angle_deg)) ||
        (rc = opt(ctx, sec, "discharge_length_m", 1e-4, 100, &s->discharge_length_m)) ||
        (rc = opt2(ctx, sec, "discharge_opening_below_head_m",
                   s->discharge_opening_below_head_m)) ||
        (rc = opt(ctx, sec, "wall_m", 1e-5, 1, &s->wall_m)))
        return rc;
    return MDL_OK;
}

int mdl_casing_for_machine(mdl_ctx *ctx, const char *machine_path, const drive_params *P,
                           const mdl_bucket *b, mdl_casing *out)
{
    mdl_cfg *cfg = NULL;
    int rc = mdl_cfg_open(ctx, machine_path, &cfg);
    if (rc) return rc;
    mdl_node *root = mdl_cfg_root(cfg);
    double w, th;
    mdl_casing_spec s = mdl_casing_spec_none();
    if (!(rc = mdl_belt_dims(ctx, root, b->width_m, &w, &th)) &&
        !(rc = mdl_casing_spec_read(ctx, mdl_node_child(root, "casing"), &s))) {
        const mdl_casing_basis bs = {P->drum_radius_m, P->head_height_m,
                                     b->rear_offset_m + b->projection_m, b->projection_m,
                                     b->height_m, fmax(w, b->width_m)};
        *out = mdl_casing_derive(&bs, &s);
    }
    mdl_cfg_close(&cfg);
    return rc;
}

int mdl_belt_dims(mdl_ctx *m, mdl_node *root, double bucket_width_m, double *width_m,
                  double *thickness_m)
{
    mdl_node *belt = mdl_node_child(root, "belt");
    *width_m = bucket_width_m + 0.05, *thickness_m = 0.008;
    if (!belt) return MDL_OK;
    int rc = mdl_node_get_double(m, belt, "thickness_m", *thickness_m, 0, 1, thickness_m);
    if (!rc) rc = mdl_node_get_double(m, belt, "width_m", *width_m, 0, 100, width_m);
    return rc;
}

static double given(double v, double derived) { return isnan(v) ? derived : v; }

mdl_casing mdl_casing_derive(const mdl_casing_basis *b, const mdl_casing_spec *s)
{
    const double r = b->drum_radius_m, H = b->head_height_m, e = b->reach_m, h = b->height_m;
    const double sweep = sqrt((r + e) * (r + e) + h * h);
    mdl_casing c;
    memset(&c, 0, sizeof c);
    c.half_width_m = given(s->half_width_m, 0.5 * b->width_m + 0.03); /* 30 mm to the edge */
    c.outer_x_m = given(s->outer_x_m, r + e + 0.063); /* 63 mm outside the buckets on the legs */
    c.divider_x_m = given(s->divider_x_m, r - 0.015); /* just inside the belt's inner face */
    /* the divider's ends clear both drums by 0.6 r, or meet half way between the drums and
     * the middle of the centres on short machines */
    const double dc = given(s->divider_clearance_m, fmin(1.6 * r, 0.5 * (r + 0.5 * H)));
    c.divider_z_m[0] = dc;
    c.divider_z_m[1] = H - dc;
    c.boot_clearance_m = given(s->boot_clearance_m, 0);
    c.boot_floor_z_m = c.boot_clearance_m > 0 ? -(sweep + c.boot_clearance_m)
                                              : given(s->boot_floor_z_m, -(sweep + 0.020));
    /* the slopes' lines z -+ x = zf - b clear the sweep by 45 mm */
    c.boot_floor_half_m = given(s->boot_floor_half_m,
                                fmax(sqrt(2.0) * (sweep + 0.045) + c.boot_floor_z_m, 1e-3));
    c.roof_z_m = H + sweep + given(s->roof_clearance_m, 0.040);
    c.feed_angle_rad = isnan(s->feed_angle_deg) ? M_PI / 4 : s->feed_angle_deg * M_PI / 180;
    /* the feed chute's outlet 3 mm outside the up-leg buckets, two bucket lengths above the
     * boot sweep (the buckets are on the straight leg there) */
    c.feed_outlet_m[0] = given(s->feed_outlet_m[0], -(r + e + 0.003));
    c.feed_outlet_m[1] = given(s->feed_outlet_m[1], sweep + 2 * h);
    c.feed_length_m = given(s->feed_length_m, (b->projection_m + 0.03) / cos(c.feed_angle_rad));
    { /* the opening: a bucket length and 10 / 20 mm below and above where the chute crosses
       * the outer wall */
        const double zc = c.feed_outlet_m[1] +
                          (c.outer_x_m - fabs(c.feed_outlet_m[0])) * tan(c.feed_angle_rad);
        c.feed_opening_z_m[0] = given(s->feed_opening_z_m[0], zc - (h + 0.01));
        c.feed_opening_z_m[1] = given(s->feed_opening_z_m[1], zc + (h + 0.02));
    }
    c.discharge_angle_rad =
        isnan(s->discharge_angle_deg) ? M_PI / 4 : s->discharge_angle_deg * M_PI / 180;
    /* the discharge lip 18 mm outside the down-leg buckets, r + 0.8 h below the head axis */
    c.discharge_lip_m[0] = given(s->discharge_lip_x_m, r + e + 0.018);
    const double lip_below = given(s->discharge_lip_below_head_m, r + 0.8 * h);
    c.discharge_lip_m[1] = H - lip_below;
    c.discharge_length_m = given(s->discharge_length_m, 1.2 * sweep);
    { /* the opening from 0.6 sweep below where the chute crosses the wall to 0.25 sweep below
       * the head axis */
        const double cross = lip_below + (c.outer_x_m - c.discharge_lip_m[0]) *
                                             tan(c.discharge_angle_rad);
        c.discharge_opening_z_m[0] = H - given(s->discharge_opening_below_head_m[0],
                                               cross + 0.6 * sweep);
        c.discharge_opening_z_m[1] = H - given(s->discharge_opening_below_head_m[1],
                                               0.25 * sweep);
    }
    c.wall_m = given(s->wall_m, 0.005);
    return c;
}

const char *mdl_casing_part_name(int i)
{
    static const char *const names[MDL_CASING_N] = {
        "cover -y", "cover +y", "boot floor", "up shaft outer wall (below feed)",
        "up shaft outer wall and hood (above feed)", "down shaft outer wall (below discharge)",
        "hood wall (above discharge)", "hood roof", "shaft divider", "feed chute",
        "discharge chute", "boot slope -x", "boot slope +x"};
    return i >= 0 && i < MDL_CASING_N ? names[i] : "?";
}

/* "file:line" of the casing key as given in the case, else in the machine file, else
 * "derived from <machine file>"; "" without w. */
static const char *key_where(const mdl_casing_where *w, const char *key, char *buf, size_t n)
{
    buf[0] = 0;
    if (!w) return buf;
    mdl_node *k = w->case_section ? mdl_node_child(w->case_section, key) : NULL;
    if (!k && w->machine_section) k = mdl_node_child(w->machine_section, key);
    if (k) {
        char wb[256];
        snprintf(buf, n, "%s: ", mdl_node_where(k, wb, sizeof wb));
    } else {
        snprintf(buf, n, "derived from %s (no casing.%s given): ",
                 w->machine_path ? w->machine_path : "the machine", key);
    }
    return buf;
}

/* MDL_E_INPUT: "<where key>: casing.<key> <message>" */
static int refuse(mdl_ctx *ctx, const mdl_casing_where *w, const char *key, const char *fmt, ...)
{
    char where[600], msg[768];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    return MDL_FAIL(ctx, MDL_E_INPUT, "%scasing.%s %s", key_where(w, key, where, sizeof where),
                    key, msg);
}

int mdl_casing_check(mdl_ctx *ctx, const mdl_casing *c, double r, double H, double reach,
                     double height, const mdl_casing_where *w)
{
    const double sweep = sqrt((r + reach) * (r + reach) + height * height);
    const struct { const char *k; double v; } pos[] = {
        {"half_width_m", c->half_width_m}, {"outer_x_m", c->outer_x_m},
        {"divider_x_m", c->divider_x_m}, {"feed_length_m", c->feed_length_m},
        {"discharge_length_m", c->discharge_length_m}, {"wall_m", c->wall_m}};
    for (size_t i = 0; i < sizeof pos / sizeof pos[0]; i++)
        if (!(pos[i].v > 0) || !isfinite(pos[i].v))
            return refuse(ctx, w, pos[i].k, "= %g: must be > 0", pos[i].v);
    if (c->outer_x_m <= r + reach)
        return refuse(ctx, w, "outer_x_m", "= %g: inside the buckets' sweep (r + reach = %g m): "
                      "give more than %g m", c->outer_x_m, r + reach, r + reach);
    if (c->divider_x_m >= r)
        return refuse(ctx, w, "divider_x_m", "= %g: must lie inside the belt loop (< drum radius "
                      "%g m)", c->divider_x_m, r);
    if (c->boot_floor_z_m >= -sweep)
        return refuse(ctx, w, "boot_floor_z_m", "= %g: must clear the buckets' sweep (radius %g "
                      "m about the boot axis): give less than %g m", c->boot_floor_z_m, sweep,
                      -sweep);
    if (c->roof_z_m <= H + sweep)
        return refuse(ctx, w, "roof_clearance_m", "(roof at z = %g m) must clear the buckets' "
                      "sweep (radius %g m about the head axis, up to z = %g m)", c->roof_z_m,
                      sweep, H + sweep);
    if (c->boot_clearance_m <= 0 &&
        !(c->boot_floor_half_m > 0 && c->boot_floor_half_m < c->outer_x_m))
        return refuse(ctx, w, "boot_floor_half_m", "= %g: must be in (0, outer_x_m = %g)",
                      c->boot_floor_half_m, c->outer_x_m);
    if (!(c->boot_clearance_m >= 0 && c->boot_clearance_m < 0.1))
        return refuse(ctx, w, "boot_clearance_m", "= %g: must be in [0, 0.1) m (0: flat boot "
                      "floor)", c->boot_clearance_m);
    if (c->boot_clearance_m > 0) {
        /* trough of radius -zf about the boot axis; its slopes start at the rim (+-R, 0), the
         * point of each slope nearest to the axis, so R > sweep is the whole clearance test */
        const double R = -c->boot_floor_z_m;
        if (fabs(R - sweep - c->boot_clearance_m) > 1e-9)
            return refuse(ctx, w, "boot_floor_z_m", ": boot trough radius %g m must be the sweep "
                          "%g m + boot_clearance_m %g m", R, sweep, c->boot_clearance_m);
        if (!(c->outer_x_m > R))
            return refuse(ctx, w, "outer_x_m", "= %g: must lie outside the boot trough (radius "
                          "%g m)", c->outer_x_m, R);
    } else {   /* the slopes lie on the lines z -+ x = zf - b: distance |zf - b| / sqrt 2 */
        const double b = c->boot_floor_half_m, zf = c->boot_floor_z_m;
        const double dl = fabs(zf - b) / sqrt(2.0);
        if (dl <= sweep)
            return refuse(ctx, w, "boot_floor_half_m", "= %g: the boot slopes cut the buckets' "
                          "sweep (distance %g m < radius %g m): give more than %g m", b, dl,
                          sweep, sqrt(2.0) * sweep + zf);
    }
    if (!(c->divider_z_m[0] > r && c->divider_z_m[1] < H - r &&
          c->divider_z_m[0] < c->divider_z_m[1]))
        return refuse(ctx, w, "divider_clearance_m", "(divider z = [%g, %g] m): its ends must "
                      "lie between the drums (%g, %g): give a clearance in (%g, %g) m",
                      c->divider_z_m[0], c->divider_z_m[1], r, H - r, r, 0.5 * H);
    const double *f = c->feed_opening_z_m, *d = c->discharge_opening_z_m;
    if (!(c->boot_floor_z_m < f[0] && f[0] < f[1] && f[1] < c->roof_z_m))
        return refuse(ctx, w, "feed_opening_z_m", "= [%g, %g]: must be ordered within the "
                      "casing (%g, %g) m", f[0], f[1], c->boot_floor_z_m, c->roof_z_m);
    if (!(c->boot_floor_z_m < d[0] && d[0] < d[1] && d[1] < c->roof_z_m))
        return refuse(ctx, w, "discharge_opening_below_head_m", "(z = [%g, %g] m): must be "
                      "ordered within the casing (%g, %g) m", d[0], d[1], c->boot_floor_z_m,
                      c->roof_z_m);
    if (c->discharge_lip_m[0] <= r + reach)
        return refuse(ctx, w, "discharge_lip_x_m", "= %g: inside the down-leg buckets' path: "
                      "give more than %g m", c->discharge_lip_m[0], r + reach);
    if (-c->feed_outlet_m[0] < r + reach - 1e-9 && c->feed_outlet_m[1] > 0 &&
        c->feed_outlet_m[1] < H)
        return refuse(ctx, w, "feed_outlet_m", "x = %g: inside the up-leg buckets' path: give "
                      "less than %g m", c->feed_outlet_m[0], -(r + reach));
    return MDL_OK;
}

/* Rotation about +y that takes local x to (cos th, 0, sin th). */
static void rot_y(double th, double R[9])
{
    const double c = cos(th), s = sin(th);
    const double r[9] = {c, 0, -s, 0, 1, 0, s, 0, c};
    memcpy(R, r, sizeof r);
}

/* A thin box between (x0, z0) and (x1, z1) across the full width, its face on that line and
 * its body on the side opposite to the unit normal (nx, nz) (the particles' side). */
static int slab(dem_ctx *d, const mdl_casing *c, double x0, double z0, double x1, double z1,
                double nx, double nz, int mat, int *part)
{
    const double L = hypot(x1 - x0, z1 - z0), t = c->wall_m, th = atan2(z1 - z0, x1 - x0);
    const double half[3] = {0.5 * L, c->half_width_m + t, 0.5 * t};
    double R[9];
    rot_y(th, R);
    /* local z of the box = R e_z = (-sin th, 0, cos th): one of the slab's two normals */
    const double lz[2] = {-sin(th), cos(th)}, sgn = lz[0] * nx + lz[1] * nz > 0 ? 1 : -1;
    const double pos[3] = {0.5 * (x0 + x1) - sgn * 0.5 * t * lz[0], 0,
                           0.5 * (z0 + z1) - sgn * 0.5 * t * lz[1]};
    int rc = dem_part_create_box(d, half, mat, part);
    if (!rc) rc = dem_part_set_pose(d, *part, pos, R);
    return rc;
}

/* The boot trough: the lower half of a cylinder of radius R about the boot drum axis (along
 * y), across the full width, as a trimesh of TROUGH_N flat strips (chord sag R (1 - cos(pi /
 * 2N)) = 0.12 mm at R = 0.22 m; the strips meet at 3.75 deg, inside the solver's smooth angle,
 * so a sphere on a strip edge gets one contact). Normals point to the axis (the particles'
 * side). */
enum { TROUGH_N = 48 };
static int trough(dem_ctx *d, const mdl_casing *c, double R, int mat, int *part)
{
    double v[3 * 2 * (TROUGH_N + 1)];
    int t[3 * 2 * TROUGH_N];
    const double Y = c->half_width_m + c->wall_m;
    for (int k = 0; k <= TROUGH_N; k++) { /* phi from pi (x = -R, z = 0) to 2 pi (x = +R) */
        const double phi = M_PI * (1.0 + (double)k / TROUGH_N);
        const double x = k == 0 ? -R : k == TROUGH_N ? R : R * cos(phi);
        const double z = k == 0 || k == TROUGH_N ? 0 : R * sin(phi);
        const double a[6] = {x, -Y, z, x, Y, z};
        memcpy(v + 6 * k, a, sizeof a);
    }
    for (int k = 0; k < TROUGH_N; k++) { /* (a_k, a_k+1, b_k), (a_k+1, b_k+1, b_k) */
        const int a0 = 2 * k, b0 = 2 * k + 1, a1 = 2 * k + 2, b1 = 2 * k + 3;
        const int tri[6] = {a0, a1, b0, a1, b1, b0};
        memcpy(t + 6 * k, tri, sizeof tri);
    }
    const double pos[3] = {0, 0, 0}, I[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    int rc = dem_part_create_trimesh(d, v, 2 * (TROUGH_N + 1), t, 2 * TROUGH_N, mat, part);
    if (!rc) rc = dem_part_set_pose(d, *part, pos, I);
    return rc;
}

int mdl_casing_build(mdl_ctx *ctx, const mdl_casing *c, dem_ctx *d, int walls, int covers,
                     int *first)
{
    const double W = c->half_width_m, X = c->outer_x_m, zf = c->boot_floor_z_m, zr = c->roof_z_m;
    int p[MDL_CASING_N], rc = 0;
    const double pn[3] = {0, -W, 0}, nn[3] = {0, 1, 0}, pp[3] = {0, W, 0}, np[3] = {0, -1, 0};
    if (!rc) rc = dem_part_create_plane(d, pn, nn, covers, &p[MDL_CASING_COVER_NEG_Y]);
    if (!rc) rc = dem_part_create_plane(d, pp, np, covers, &p[MDL_CASING_COVER_POS_Y]);
    if (c->boot_clearance_m > 0) {
        if (!rc) rc = trough(d, c, -zf, walls, &p[MDL_CASING_BOOT_FLOOR]);
    } else if (!rc) {
        rc = slab(d, c, -X, zf, X, zf, 0, 1, walls, &p[MDL_CASING_BOOT_FLOOR]);
    }
    if (!rc) rc = slab(d, c, -X, zf, -X, c->feed_opening_z_m[0], 1, 0, walls,
                       &p[MDL_CASING_UP_OUTER_LOW]);
    if (!rc) rc = slab(d, c, -X, c->feed_opening_z_m[1], -X, zr, 1, 0, walls,
                       &p[MDL_CASING_UP_OUTER_HIGH]);
    if (!rc) rc = slab(d, c, X, zf, X, c->discharge_opening_z_m[0], -1, 0, walls,
                       &p[MDL_CASING_DOWN_OUTER_LOW]);
    if (!rc) rc = slab(d, c, X, c->discharge_opening_z_m[1], X, zr, -1, 0, walls,
                       &p[MDL_CASING_DOWN_OUTER_HIGH]);
    if (!rc) rc = slab(d, c, -X, zr, X, zr, 0, -1, walls, &p[MDL_CASING_ROOF]);
    if (!rc) { /* the divider: a box filling the loop's interior between the drums */
        const double half[3] = {c->divider_x_m, W + c->wall_m,
                                0.5 * (c->divider_z_m[1] - c->divider_z_m[0])};
        const double pos[3] = {0, 0, 0.5 * (c->divider_z_m[0] + c->divider_z_m[1])};
        const double I[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
        rc = dem_part_create_box(d, half, walls, &p[MDL_CASING_DIVIDER]);
        if (!rc) rc = dem_part_set_pose(d, p[MDL_CASING_DIVIDER], pos, I);
    }
    if (!rc) { /* feed chute: rises away from the belt (towards -x) from its outlet */
        const double x0 = c->feed_outlet_m[0], z0 = c->feed_outlet_m[1];
        const double x1 = x0 - c->feed_length_m * cos(c->feed_angle_rad);
        const double z1 = z0 + c->feed_length_m * sin(c->feed_angle_rad);
        rc = slab(d, c, x1, z1, x0, z0, sin(c->feed_angle_rad), cos(c->feed_angle_rad), walls,
                  &p[MDL_CASING_FEED_CHUTE]);
    }
    if (!rc) { /* discharge chute: falls away from the belt (towards +x) from its lip */
        const double x0 = c->discharge_lip_m[0], z0 = c->discharge_lip_m[1];
        const double x1 = x0 + c->discharge_length_m * cos(c->discharge_angle_rad);
        const double z1 = z0 - c->discharge_length_m * sin(c->discharge_angle_rad);
        rc = slab(d, c, x0, z0, x1, z1, sin(c->discharge_angle_rad),
                  cos(c->discharge_angle_rad), walls, &p[MDL_CASING_DISCHARGE_CHUTE]);
    }
    { /* boot slopes at 45 deg from the floor edges (the trough's rim) up to the outer walls:
         * material thrown out of the buckets onto them slides back (45 deg > the friction
         * angle atan 0.44 = 24 deg of Table 6.2's ABS on steel) */
        const double b = c->boot_clearance_m > 0 ? -zf : c->boot_floor_half_m;
        const double z0 = c->boot_clearance_m > 0 ? 0 : zf, zs = z0 + (X - b);
        const double s2 = sqrt(0.5);
        if (!rc) rc = slab(d, c, -X, zs, -b, z0, s2, s2, walls, &p[MDL_CASING_BOOT_SLOPE_NEG_X]);
        if (!rc) rc = slab(d, c, b, z0, X, zs, -s2, s2, walls, &p[MDL_CASING_BOOT_SLOPE_POS_X]);
    }
    for (int k = 0; k < MDL_CASING_N && !rc; k++)
        rc = dem_part_set_name(d, p[k], mdl_casing_part_name(k));
    { /* the covers close the casing: drawn over its outline, walls included */
        const double e = c->wall_m, lo[3] = {-X - e, -W, zf - e}, hi[3] = {X + e, W, zr + e};
        if (!rc) rc = dem_part_set_display_box(d, p[MDL_CASING_COVER_NEG_Y], lo, hi);
        if (!rc) rc = dem_part_set_display_box(d, p[MDL_CASING_COVER_POS_Y], lo, hi);
    }
    if (rc) return MDL_FAIL(ctx, MDL_E_INPUT, "casing: %s", dem_ctx_errmsg(d));
    *first = p[0];
    return MDL_OK;
}

int mdl_bucket_read_stl(mdl_ctx *ctx, const char *path, double scale, double **vert,
                        size_t *nv, int **tri, size_t *nt)
{
    /* read through the solver's STL reader into a scratch context, then take the surface at
     * the identity pose (dem/part.h has no array reader of its own) */
    *vert = NULL, *tri = NULL, *nv = *nt = 0;
    dem_ctx *d = NULL;
    int rc = dem_ctx_create(&d), mat = 0, part = 0;
    const dem_material m = {"stl", 1000, 1e9, 0, 0.3};
    if (!rc) rc = dem_material_add(d, &m, &mat);
    if (!rc) rc = dem_part_load_stl(d, path, scale, mat, &part);
    size_t n = 0;
    if (!rc) rc = dem_part_get_triangle_count(d, part, &n);
    double *xyz = rc ? NULL : malloc(9 * n * sizeof *xyz);
    if (!rc && !xyz) rc = DEM_E_NOMEM;
    if (!rc) rc = dem_part_get_triangles(d, part, xyz, n);
    if (rc) {
        int code = rc == DEM_E_IO ? MDL_E_IO : rc == DEM_E_NOMEM ? MDL_E_NOMEM : MDL_E_INPUT;
        rc = MDL_FAIL(ctx, code, "bucket STL %s: %s", path, d ? dem_ctx_errmsg(d) : "no memory");
        free(xyz);
        dem_ctx_free(&d);
        return rc;
    }
    dem_ctx_free(&d);
    double *v = malloc(9 * n * sizeof *v);
    int *t = malloc(3 * n * sizeof *t);
    if (!v || !t) {
        free(xyz), free(v), free(t);
        return MDL_FAIL(ctx, MDL_E_NOMEM, "bucket STL %s: %zu triangles", path, n);
    }
    size_t k = 0; /* merge identical vertices (quadratic, buckets are small meshes) */
    for (size_t i = 0; i < 3 * n; i++) {
        const double *p = xyz + 3 * i;
        size_t j = 0;
        while (j < k && memcmp(v + 3 * j, p, 3 * sizeof *p)) j++;
        if (j == k) memcpy(v + 3 * k++, p, 3 * sizeof *p);
        t[i] = (int)j;
    }
    free(xyz);
    *vert = v, *nv = k, *tri = t, *nt = n;
    return MDL_OK;
}

int mdl_drums_build(mdl_ctx *ctx, dem_ctx *d, double r, double H, double cover, double width,
                    int material, int *first)
{
    /* cylinder axis (local z) along world y: R e_z = e_y, R e_y = -e_z, R e_x = e_x */
    const double R[9] = {1, 0, 0, 0, 0, 1, 0, -1, 0};
    int p[2], rc = 0;
    for (int k = 0; k < 2 && !rc; k++) {
        const double pos[3] = {0, 0, k == MDL_DRUM_HEAD ? H : 0};
        rc = dem_part_create_cylinder(d, r + cover, width, material, &p[k]);
        if (!rc) rc = dem_part_set_pose(d, p[k], pos, R);
        if (!rc) rc = dem_part_set_name(d, p[k], k == MDL_DRUM_HEAD ? "head drum" : "boot drum");
    }
    if (rc) return MDL_FAIL(ctx, MDL_E_INPUT, "drums: %s", dem_ctx_errmsg(d));
    *first = p[0];
    return MDL_OK;
}
