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
 * cone holding n_particles at a solid fraction 0.6. The surface is read as the lab reads a
 * photograph: the highest sphere top in each of 16 rings out to the farthest sphere on the
 * tray; a least-squares line through the rings whose surface lies between 20 % and 80 % of the
 * way from the bed (the lowest ring) to the apex (off the rounded top and the foot) gives the
 * slope b and its standard error;
 * angle = atan(b). A pile of 1000-2000 spheres is 10-15 diameters across: the angle's
 * run-to-run scatter is about a degree (docs/material-calibration.md).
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

#define N_RINGS 16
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
    if ((rc = lab_ctx_create(m, s, sqrt(2 * 9.81 * (z_in + 5 * R)) + 1.0, &d, &mt))) return rc;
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
    /* the surface */
    dem_particle_view v;
    dem_particle_get_view(d, &v);
    double r_foot = 0, z_top = 0;
    long n_on = 0;
    for (size_t i = 0; i < v.n; i++) {
        if (v.z[i] < 0) continue;
        double r = hypot(v.x[i], v.y[i]);
        if (r > Rt) continue;
        n_on++;
        if (r > r_foot) r_foot = r;
        if (v.z[i] + v.r[i] > z_top) z_top = v.z[i] + v.r[i];
    }
    double zmax[N_RINGS];
    for (int k = 0; k < N_RINGS; k++) zmax[k] = -1;
    for (size_t i = 0; i < v.n; i++) {
        if (v.z[i] < 0) continue;
        double r = hypot(v.x[i], v.y[i]);
        if (r > Rt) continue;
        int k = (int)(r / r_foot * N_RINGS);
        if (k >= N_RINGS) k = N_RINGS - 1;
        if (v.z[i] + v.r[i] > zmax[k]) zmax[k] = v.z[i] + v.r[i];
    }
    /* the slope: rings whose surface lies between 20 % and 80 % of the way from the bed (the
     * lowest ring: the layer the rim holds) up to the apex -- off the rounded top and the
     * foot's transition into the bed; least squares z = a - b r through them */
    double z_bed = INFINITY, z_apex = -INFINITY;
    for (int k = 0; k < N_RINGS; k++)
        if (zmax[k] > 0) z_bed = fmin(z_bed, zmax[k]), z_apex = fmax(z_apex, zmax[k]);
    const double dz = z_apex - z_bed;
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    int n = 0;
    double xs[N_RINGS], ys[N_RINGS];
    for (int k = 0; k < N_RINGS; k++) {
        double rc_ = (k + 0.5) / N_RINGS * r_foot;
        if (zmax[k] < z_bed + 0.2 * dz || zmax[k] > z_bed + 0.8 * dz) continue;
        xs[n] = rc_;
        ys[n] = zmax[k];
        sx += rc_;
        sy += zmax[k];
        sxx += rc_ * rc_;
        sxy += rc_ * zmax[k];
        n++;
    }
    dem_ctx_free(&d);
    if (n < 3)
        return MDL_FAIL(m, MDL_E_NOCONV, "repose test: only %d rings on the pile's slope (%ld "
                        "spheres on the tray)", n, n_on);
    double den = n * sxx - sx * sx;
    double b = -(n * sxy - sx * sy) / den, a = (sy + b * sx) / n;
    double ss = 0;
    for (int k = 0; k < n; k++) ss += pow(ys[k] - (a - b * xs[k]), 2);
    double se_b = n > 2 ? sqrt(ss / (n - 2) * n / den) : 0.0;
    out->angle_rad = atan(b);
    out->angle_sd_rad = se_b / (1 + b * b);
    out->height_m = z_top;
    out->n_on_tray = n_on;
    out->sim_s = t_sim;
    return MDL_OK;
fail:
    rc = lab_dem_fail(m, d, rc, "repose", "set-up");
    dem_ctx_free(&d);
    return rc;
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
    if ((rc = lab_ctx_create(m, s, sqrt(2 * 9.81 * h_tube) + 0.5, &d, &mt))) return rc;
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
