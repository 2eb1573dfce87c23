/* Virtual pouring tests: angle of repose and bulk density (Gelnar & Zegzulka 2019, §6.1, the
 * bulk properties measured in the lab before calibration).
 *
 * Angle of repose (fixed-base method): spheres poured from a funnel outlet (a cylinder of radius
 * 5 R above the tray's centre, filled at the pour rate) onto a round tray of the wall material
 * with a rim 2 R high. The rim keeps a first layer of spheres, so the pile stands on a bed of
 * its own spheres, as a lab tray roughened with glued grains does (on a bare smooth plate the
 * book's spheres, mu_r ~ 0.01-0.02, roll away: a first try kept 51 of 500). Once the pile's
 * foot reaches the rim, further spheres roll over it and leave the domain, so the slope is set
 * by the material, not by the amount poured. The tray radius by default is that of a 27 deg
 * cone holding n_particles at a solid fraction 0.6. The pile is read as the lab reads
 * photographs taken all round it (mdl_labtest_repose_read): the sphere tops visible from above,
 * split into azimuthal sectors (8 by default); in each sector a least-squares line through the
 * tops on the flank (between 20 % and 80 % of the way from the bed to the apex: off the rounded
 * top and the foot) gives that sector's angle; the angle is the sectors' mean and its standard
 * error their spread / sqrt(n). Why sectors and visible tops instead of one line through the
 * highest sphere of each ring (the first reading): a ring's maximum is one grain, so each point
 * carried a grain's scatter (~ R) and a 1000-sphere pile read to ~2 deg; the visible tops are
 * a few hundred points, and the sectors' spread measures the reading's own uncertainty.
 * A pile of 1000-2000 spheres is 10-15 diameters across: its angle still differs from pour to
 * pour (seed) by more than the reading's error, so the calibration averages seeds
 * (docs/material-calibration.md).
 *
 * Bulk density: spheres placed at random in a tall cylinder region inside a tube (a two-sided
 * triangle mesh, radius 10 R by default -- less for few spheres, so that the fill stands >= 20 R
 * high --, of the wall material) on a floor of the wall material,
 * dropped and settled. The core density counts the sphere volume (exact sphere-slab
 * intersections) between 5 R above the floor and 5 R below the highest sphere top, over the
 * tube's cross-section: this excludes the floor's and the free surface's loose layers but keeps
 * the wall zone, which a lab cylinder includes too: with a radius of 10 R the wall's loosened
 * layer (~ 1-2 R, Benenati & Brosilow 1962) lowers the density by a few percent against an
 * unbounded packing. */
#include <mdl/labtest.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <dem/dem.h>

#include "labtest_impl.h"

#define N_SEG 48

mdl_lab_pour_opts mdl_lab_pour_default(void)
{
    mdl_lab_pour_opts o;
    memset(&o, 0, sizeof o);
    o.n_particles = 1500;
    o.pour_rate_kg_s = 0.2;
    o.settle_s = 0.3;
    return o;
}

static int check_opts(mdl_ctx *m, const char *test, const mdl_lab_pour_opts *o)
{
    if (o->n_particles < 50 || o->n_particles > 200000)
        return MDL_FAIL(m, MDL_E_INPUT, "%s test: n_particles = %ld: must be in 50..200000", test,
                        o->n_particles);
    if (!(o->pour_rate_kg_s > 0) || !(o->settle_s >= 0) || !(o->tray_radius_m >= 0) ||
        !(o->cylinder_radius_m >= 0))
        return MDL_FAIL(m, MDL_E_INPUT,
                        "%s test: pour_rate_kg_s > 0, settle_s, tray_radius_m, cylinder_radius_m "
                        ">= 0 required", test);
    return MDL_OK;
}

/* Run until the inserter is done, then settle_s more; stop early when the kinetic energy per
 * sphere falls below that of a sphere moving at 1 mm/s. */
static int pour_run(mdl_ctx *m, dem_ctx *d, const char *test, double settle_s, double max_s)
{
    const double dt = dem_ctx_get_dt(d);
    const long chunk = (long)ceil(0.005 / dt);
    double t_done = -1;
    for (;;) {
        int rc = dem_ctx_step(d, chunk);
        if (rc) return lab_dem_fail(m, d, rc, test, "run");
        double t = dem_ctx_get_time(d);
        dem_insert_stats st;
        dem_insert_get_stats(d, 0, &st);
        if (st.done && t_done < 0) t_done = t;
        if (t_done >= 0) {
            dem_energy e;
            dem_ctx_get_energy(d, &e);
            dem_particle_view v;
            dem_particle_get_view(d, &v);
            double m_tot = 0;
            for (size_t i = 0; i < v.n; i++) m_tot += v.m[i];
            if (t - t_done >= settle_s) break;
            if (t - t_done > 0.05 && m_tot > 0 && e.kinetic_J < 0.5 * m_tot * 1e-6) break;
        }
        if (t > max_s)
            return MDL_FAIL(m, MDL_E_NOCONV, "%s test: not settled after %g s", test, max_s);
    }
    return MDL_OK;
}

/* A tube (open cylinder wall) of radius r from z0 to z1 as a two-sided mesh of 2 N_SEG
 * triangles (outward normals). */
static int make_tube(dem_ctx *d, double r, double z0, double z1, int material, int *part)
{
    double vtx[2 * N_SEG * 3];
    int tri[2 * N_SEG * 3];
    for (int k = 0; k < N_SEG; k++) {
        double a = 2 * M_PI * k / N_SEG;
        for (int j = 0; j < 2; j++) {
            vtx[3 * (2 * k + j) + 0] = r * cos(a);
            vtx[3 * (2 * k + j) + 1] = r * sin(a);
            vtx[3 * (2 * k + j) + 2] = j ? z1 : z0;
        }
    }
    for (int k = 0; k < N_SEG; k++) {
        int b0 = 2 * k, t0 = 2 * k + 1, b1 = 2 * ((k + 1) % N_SEG), t1 = b1 + 1;
        int *t = tri + 6 * k;
        t[0] = b0, t[1] = b1, t[2] = t1;
        t[3] = b0, t[4] = t1, t[5] = t0;
    }
    return dem_part_create_trimesh(d, vtx, 2 * N_SEG, tri, 2 * N_SEG, material, part);
}

int mdl_labtest_repose_eval(mdl_ctx *m, const mdl_lab_setup *s, const mdl_lab_pour_opts *oin,
                            mdl_lab_repose_result *out)
{
    mdl_lab_pour_opts o = oin ? *oin : mdl_lab_pour_default();
    int rc = check_opts(m, "repose", &o);
    if (rc) return rc;
    const double R = s->radius_m;
    const double vp = 4.0 / 3.0 * M_PI * R * R * R;
    double Rt = o.tray_radius_m;
    if (Rt <= 0) Rt = cbrt(3.0 * (double)o.n_particles * vp / 0.6 / (M_PI * tan(27.0 * M_PI / 180)));
    /* outlet above the apex of a 40 deg cone on the tray, plus 6 R */
    const double z_in = Rt * 0.84 + 6.0 * R;
    dem_ctx *d = NULL;
    lab_mats mt;
    if ((rc = lab_ctx_create(m, s, sqrt(2 * DEM_GRAVITY_EARTH_M_S2 * (z_in + 5 * R)) + 1.0, &d, &mt))) return rc;
    const double I[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    const double lo[3] = {-3 * Rt, -3 * Rt, -0.05}, hi[3] = {3 * Rt, 3 * Rt, z_in + 20 * R};
    const double thick = 4.0 * R;
    int tray, rim;
    double pos[3] = {0, 0, -thick / 2};
    if ((rc = dem_part_create_cylinder(d, Rt, thick, mt.mw, &tray)) ||
        (rc = dem_part_set_pose(d, tray, pos, I)) ||
        (rc = make_tube(d, Rt, 0.0, 2.0 * R, mt.mw, &rim)) || (rc = dem_ctx_set_domain(d, lo, hi)))
        goto fail;
    dem_insert_spec sp = dem_insert_spec_default();
    sp.name = "funnel";
    sp.region.type = "cylinder";
    sp.region.base_m[2] = z_in;
    sp.region.axis[2] = 1.0;
    sp.region.radius_m = 5.0 * R;
    sp.region.length_m = 4.0 * R;
    sp.size.type = "constant";
    sp.size.radius_m = R;
    sp.material = mt.mp;
    sp.count = o.n_particles;
    sp.count_per_s = o.pour_rate_kg_s / (s->particle.density_kg_m3 * vp);
    sp.v_m_s[2] = -0.5;
    sp.v_spread_m_s = 0.05;
    if ((rc = dem_insert_add(d, &sp, NULL)) || (rc = dem_ctx_init(d))) goto fail;
    if ((rc = pour_run(m, d, "repose", o.settle_s, 60.0))) {
        dem_ctx_free(&d);
        return rc;
    }
    const double t_sim = dem_ctx_get_time(d);
    dem_particle_view v;
    dem_particle_get_view(d, &v);
    mdl_lab_repose_read_opts ro = mdl_lab_repose_read_default();
    if (o.n_sectors > 0) ro.n_sectors = o.n_sectors;
    rc = mdl_labtest_repose_read(m, v.x, v.y, v.z, v.r, v.n, Rt, &ro, out);
    dem_ctx_free(&d);
    if (!rc) out->sim_s = t_sim;
    return rc;
fail:
    rc = lab_dem_fail(m, d, rc, "repose", "set-up");
    dem_ctx_free(&d);
    return rc;
}

mdl_lab_repose_read_opts mdl_lab_repose_read_default(void)
{
    mdl_lab_repose_read_opts o = {.n_sectors = 8, .band_lo = 0.2, .band_hi = 0.8,
                                  .cover_radius = 1.25};
    return o;
}

/* Least squares z = a - b r through (r_i, z_i); slope b and its standard error. */
static int line_fit(const double *r, const double *z, int n, double *b, double *se)
{
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (int i = 0; i < n; i++) sx += r[i], sy += z[i], sxx += r[i] * r[i], sxy += r[i] * z[i];
    const double den = n * sxx - sx * sx;
    if (n < 3 || !(den > 0)) return -1;
    *b = -(n * sxy - sx * sy) / den;
    const double a = (sy + *b * sx) / n;
    double ss = 0;
    for (int i = 0; i < n; i++) ss += (z[i] - (a - *b * r[i])) * (z[i] - (a - *b * r[i]));
    *se = sqrt(ss / (n - 2) * n / den);
    return 0;
}

int mdl_labtest_repose_read(mdl_ctx *m, const double *x, const double *y, const double *z,
                            const double *rad, size_t n, double tray_radius_m,
                            const mdl_lab_repose_read_opts *oin, mdl_lab_repose_result *out)
{
    mdl_lab_repose_read_opts o = oin ? *oin : mdl_lab_repose_read_default();
    if (o.n_sectors < 3 || o.n_sectors > MDL_LAB_MAX_SECTORS || !(o.band_lo >= 0) ||
        !(o.band_hi <= 1) || !(o.band_lo < o.band_hi) || !(o.cover_radius > 0) ||
        !(tray_radius_m > 0))
        return MDL_FAIL(m, MDL_E_INPUT, "repose reading: n_sectors = %d (3..%d), band [%g, %g] "
                        "(0 <= lo < hi <= 1), cover_radius %g (> 0), tray_radius_m %g (> 0)",
                        o.n_sectors, MDL_LAB_MAX_SECTORS, o.band_lo, o.band_hi, o.cover_radius,
                        tray_radius_m);
    /* the spheres on the tray, and which of them are visible from above: no other sphere's
     * centre within cover_radius R horizontally and more than R higher. A sphere of the layer
     * above rests in a hollow (horizontal offset 2R/sqrt 3 = 1.15 R): it covers; the uphill
     * neighbour on the slope (offset 2R cos(angle) >= 1.7 R below 30 deg) does not. */
    long *on = malloc((n + 1) * sizeof *on);
    char *vis = calloc(n + 1, 1);
    double *pr = malloc((n + 1) * sizeof *pr), *pz = malloc((n + 1) * sizeof *pz);
    int *ps = malloc((n + 1) * sizeof *ps);
    if (!on || !vis || !pr || !pz || !ps) {
        free(on), free(vis), free(pr), free(pz), free(ps);
        return MDL_FAIL(m, MDL_E_NOMEM, "repose reading: out of memory (%zu spheres)", n);
    }
    long non = 0;
    double z_top = 0;
    for (size_t i = 0; i < n; i++)
        if (z[i] >= 0 && hypot(x[i], y[i]) <= tray_radius_m) {
            on[non++] = (long)i;
            z_top = fmax(z_top, z[i] + rad[i]);
        }
    long nvis = 0;
    for (long a = 0; a < non; a++) {
        const long i = on[a];
        int covered = 0;
        for (long b = 0; b < non && !covered; b++) {
            const long j = on[b];
            const double c = o.cover_radius * rad[i];
            covered = j != i && z[j] > z[i] + rad[i] && fabs(x[j] - x[i]) < c &&
                      fabs(y[j] - y[i]) < c && hypot(x[j] - x[i], y[j] - y[i]) < c;
        }
        if (covered) continue;
        vis[i] = 1;
        pr[nvis] = hypot(x[i], y[i]);
        pz[nvis] = z[i] + rad[i];
        double az = atan2(y[i], x[i]) + M_PI; /* [0, 2 pi] */
        int s = (int)(az / (2 * M_PI) * o.n_sectors);
        ps[nvis++] = s >= o.n_sectors ? o.n_sectors - 1 : s;
    }
    /* bed: the median visible top in the outer tenth of the tray (the layer the rim holds);
     * apex: the highest top */
    double *tmp = malloc((size_t)(nvis + 1) * sizeof *tmp);
    long nb = 0;
    double z_apex = 0;
    for (long k = 0; tmp && k < nvis; k++) {
        z_apex = fmax(z_apex, pz[k]);
        if (pr[k] > 0.9 * tray_radius_m) tmp[nb++] = pz[k];
    }
    double z_bed = 0;
    if (tmp && nb > 0) { /* median by insertion sort: a few dozen values */
        for (long a = 1; a < nb; a++)
            for (long b = a; b > 0 && tmp[b - 1] > tmp[b]; b--) {
                double t = tmp[b];
                tmp[b] = tmp[b - 1], tmp[b - 1] = t;
            }
        z_bed = tmp[nb / 2];
    }
    const double lo = z_bed + o.band_lo * (z_apex - z_bed), hi = z_bed + o.band_hi * (z_apex - z_bed);
    double rmax_ = 0;
    for (long q = 0; q < non; q++) rmax_ = fmax(rmax_, rad[on[q]]);
    /* per sector: a least-squares line through the visible tops on the flank band. The band is
     * chosen in r, not in z: selecting points by the fitted variable (z) cuts off the jitter's
     * tails unequally at both ends and flattens the slope (a 20 deg cone read 19.5 deg); so a
     * first line through all tops in the z band gives the radii at which the flank crosses
     * lo and hi, and the fits use the tops between those radii. */
    memset(out, 0, sizeof *out);
    int nsec = 0;
    double sum = 0, sum2 = 0, pooled_b = 0, pooled_se = 0;
    double *sr = tmp ? malloc((size_t)(nvis + 1) * sizeof *sr) : NULL;
    double *sz = sr ? malloc((size_t)(nvis + 1) * sizeof *sz) : NULL;
    long npool = 0;
    double r_in = 0, r_out = -1;
    if (sz && z_apex - z_bed > 4 * rmax_) { /* a pile at least two diameters above its bed */
        int k = 0;
        for (long q = 0; q < nvis; q++)
            if (pz[q] >= lo && pz[q] <= hi) sr[k] = pr[q], sz[k++] = pz[q];
        double b, se;
        if (!line_fit(sr, sz, k, &b, &se) && b > 0) {
            double a = 0;
            for (int q = 0; q < k; q++) a += sz[q] + b * sr[q];
            a /= k;
            r_in = (a - hi) / b, r_out = (a - lo) / b;
        }
    }
    for (int s = 0; r_out > r_in && s <= o.n_sectors; s++) { /* s == n_sectors: pooled */
        int k = 0;
        for (long q = 0; q < nvis; q++)
            if ((s == o.n_sectors || ps[q] == s) && pr[q] >= r_in && pr[q] <= r_out)
                sr[k] = pr[q], sz[k++] = pz[q];
        double b, se;
        if (s == o.n_sectors) {
            npool = k;
            if (!line_fit(sr, sz, k, &b, &se)) pooled_b = b, pooled_se = se;
            continue;
        }
        out->sector_angle_rad[s] = NAN;
        if (k < 5 || line_fit(sr, sz, k, &b, &se)) continue;
        out->sector_angle_rad[s] = atan(b);
        sum += atan(b), sum2 += atan(b) * atan(b);
        nsec++;
    }
    free(sr), free(sz), free(tmp), free(on), free(vis), free(pr), free(pz), free(ps);
    if (nsec < 3)
        return MDL_FAIL(m, MDL_E_NOCONV, "repose reading: only %d of %d sectors have >= 5 "
                        "visible spheres on the pile's flank (%ld spheres on the tray, apex %.4f m, "
                        "bed %.4f m: a pile must stand >= 2 diameters above its bed)", nsec,
                        o.n_sectors, non, z_apex, z_bed);
    const double mean = sum / nsec, var = nsec > 1 ? (sum2 - nsec * mean * mean) / (nsec - 1) : 0;
    out->angle_rad = mean;
    out->sector_sd_rad = sqrt(fmax(var, 0.0));
    out->angle_sd_rad = out->sector_sd_rad / sqrt((double)nsec);
    out->n_sectors = nsec;
    out->pooled_angle_rad = atan(pooled_b);
    out->pooled_sd_rad = pooled_se / (1 + pooled_b * pooled_b);
    out->n_surface = npool;
    out->height_m = z_top;
    out->bed_m = z_bed;
    out->n_on_tray = non;
    return MDL_OK;
}

/* Volume of a sphere (centre zc, radius r) between the planes z1 < z2. */
static double sphere_slab(double zc, double r, double z1, double z2)
{
    double a = fmax(z1, zc - r) - zc, b = fmin(z2, zc + r) - zc;
    if (b <= a) return 0.0;
    /* integral of pi (r^2 - u^2) du from a to b */
    return M_PI * (r * r * (b - a) - (b * b * b - a * a * a) / 3.0);
}

int mdl_labtest_bulk_eval(mdl_ctx *m, const mdl_lab_setup *s, const mdl_lab_pour_opts *oin,
                          mdl_lab_bulk_result *out)
{
    mdl_lab_pour_opts o = oin ? *oin : mdl_lab_pour_default();
    int rc = check_opts(m, "bulk", &o);
    if (rc) return rc;
    const double R = s->radius_m;
    const double vp = 4.0 / 3.0 * M_PI * R * R * R;
    /* default radius 10 R, narrower for few spheres so that the fill stands >= 20 R high (a
     * core of >= 10 R between the excluded floor and surface layers) */
    double rc_ = o.cylinder_radius_m;
    if (rc_ <= 0)
        rc_ = fmax(4.0 * R,
                   fmin(10.0 * R, sqrt((double)o.n_particles * vp / (0.55 * M_PI * 20.0 * R))));
    if (rc_ < 3 * R)
        return MDL_FAIL(m, MDL_E_INPUT, "bulk test: cylinder_radius_m = %g: must be >= 3 R", rc_);
    const double area = M_PI * rc_ * rc_;
    /* the spheres start at a solid fraction 0.3 in a region above the floor */
    const double h_cloud = (double)o.n_particles * vp / (0.3 * M_PI * pow(rc_ - R, 2));
    const double h_tube = h_cloud + 4 * R;
    dem_ctx *d = NULL;
    lab_mats mt;
    if ((rc = lab_ctx_create(m, s, sqrt(2 * DEM_GRAVITY_EARTH_M_S2 * h_tube) + 0.5, &d, &mt))) return rc;
    const double o3[3] = {0, 0, 0}, up[3] = {0, 0, 1};
    int floor_, tube;
    if ((rc = dem_part_create_plane(d, o3, up, mt.mw, &floor_)) ||
        (rc = make_tube(d, rc_, 0.0, h_tube, mt.mw, &tube)))
        goto fail;
    dem_insert_spec sp = dem_insert_spec_default();
    sp.name = "fill";
    sp.region.type = "cylinder";
    sp.region.base_m[2] = 2 * R;
    sp.region.axis[2] = 1.0;
    sp.region.radius_m = rc_ - 1.05 * R;
    sp.region.length_m = h_cloud;
    sp.size.type = "constant";
    sp.size.radius_m = R;
    sp.material = mt.mp;
    sp.count = o.n_particles;
    if ((rc = dem_insert_add(d, &sp, NULL)) || (rc = dem_ctx_init(d))) goto fail;
    if ((rc = pour_run(m, d, "bulk", o.settle_s, 60.0))) {
        dem_ctx_free(&d);
        return rc;
    }
    dem_particle_view v;
    dem_particle_get_view(d, &v);
    double top = 0, mass = 0;
    for (size_t i = 0; i < v.n; i++) {
        if (v.z[i] + v.r[i] > top) top = v.z[i] + v.r[i];
        mass += v.m[i];
    }
    const double z1 = 5 * R, z2 = top - 5 * R;
    double vol = 0;
    for (size_t i = 0; i < v.n; i++) vol += sphere_slab(v.z[i], v.r[i], z1, z2);
    dem_ctx_free(&d);
    if (z2 <= z1 + 2 * R)
        return MDL_FAIL(m, MDL_E_INPUT, "bulk test: fill height %g m too low for a core: pour "
                        "more spheres or use a narrower cylinder", top);
    out->solid_fraction = vol / (area * (z2 - z1));
    out->density_kg_m3 = out->solid_fraction * s->particle.density_kg_m3;
    out->density_full_kg_m3 = mass / (area * top);
    out->fill_height_m = top;
    return MDL_OK;
fail:
    rc = lab_dem_fail(m, d, rc, "bulk", "set-up");
    dem_ctx_free(&d);
    return rc;
}
