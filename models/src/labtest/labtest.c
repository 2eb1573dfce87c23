/* Virtual lab tests: common set-up and the drop test.
 *
 * Drop test (Gelnar & Zegzulka 2019, §6.1, eq 6.3): a sphere falls from rest from H_p onto a
 * horizontal plate and bounces to h_p; the coefficient of restitution is e = sqrt(h_p / H_p)
 * (energy ratio of the free flights before and after the impact, no air drag). In the DEM the
 * bounce apex is taken from the first free-flight step after separation as z + v_z^2 / (2 g):
 * velocity Verlet is exact for a constant force, so this is the apex the run would reach, with
 * no step-size error from catching the apex itself. Gravity acting during the ~50 us contact
 * changes v_out by g t_c (< 0.1 % at H = 0.1 m): the test of the DEM's restitution is within
 * that of the pair's e, as it is in the lab. */
#include <mdl/labtest.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include <dem/dem.h>

#include "labtest_impl.h"

mdl_lab_setup mdl_lab_setup_default(void)
{
    mdl_lab_setup s;
    memset(&s, 0, sizeof s); /* no materials and no radius: mdl_lab_setup_load, or the caller's */
    s.pw = dem_pair_default();
    s.pp = dem_pair_default();
    s.dt_fraction = 0.25;
    s.seed = 1;
    s.threads = 1;
    return s;
}

int lab_dem_fail(mdl_ctx *m, dem_ctx *d, int rc, const char *test, const char *what)
{
    return MDL_FAIL(m, rc, "%s test: %s: %s", test, what, d ? dem_ctx_errmsg(d) : "");
}

int lab_ctx_create(mdl_ctx *m, const mdl_lab_setup *s, double v_impact_m_s, dem_ctx **out,
                   lab_mats *mats)
{
    *out = NULL;
    if (!s) return MDL_FAIL(m, MDL_E_INPUT, "lab test: no set-up");
    if (!(s->radius_m > 0.0) || !isfinite(s->radius_m))
        return MDL_FAIL(m, MDL_E_INPUT, "lab set-up: radius_m = %g: must be > 0", s->radius_m);
    if (!(s->particle.density_kg_m3 > 0) || !(s->particle.G_Pa > 0) || !(s->wall.G_Pa > 0))
        return MDL_FAIL(m, MDL_E_INPUT, "lab set-up: no particle or wall material (density, "
                        "shear modulus): give them, or mdl_lab_setup_load");
    if (s->threads < 1)
        return MDL_FAIL(m, MDL_E_INPUT, "lab set-up: threads = %d: must be >= 1", s->threads);
    dem_ctx *d = NULL;
    int rc = dem_ctx_create(&d);
    if (rc) return MDL_FAIL(m, rc, "lab test: cannot create the DEM context");
    dem_material mp = s->particle, mw = s->wall;
    mp.name = "particle";
    mw.name = "wall";
    dem_pair ww = dem_pair_default();
    if ((rc = dem_material_add(d, &mp, &mats->mp)) ||
        (rc = dem_material_add(d, &mw, &mats->mw)) ||
        (rc = dem_pair_set(d, mats->mp, mats->mp, &s->pp)) ||
        (rc = dem_pair_set(d, mats->mp, mats->mw, &s->pw)) ||
        (rc = dem_pair_set(d, mats->mw, mats->mw, &ww)) ||
        (rc = dem_ctx_set_dt_fraction(d, s->dt_fraction > 0 ? s->dt_fraction : 0.25)) ||
        (rc = dem_ctx_set_threads(d, s->threads)) ||
        (rc = dem_ctx_set_seed(d, s->seed)) ||
        (rc = dem_ctx_set_max_impact_speed(d, v_impact_m_s > 0.1 ? v_impact_m_s : 0.1)) ||
        (rc = dem_ctx_set_radius_range(d, s->radius_m, s->radius_m))) {
        rc = lab_dem_fail(m, d, rc, "lab", "set-up");
        dem_ctx_free(&d);
        return rc;
    }
    *out = d;
    return MDL_OK;
}

int mdl_labtest_drop_eval(mdl_ctx *m, const mdl_lab_setup *s, double H, mdl_lab_drop_result *out)
{
    if (!(H > 0.0 && H <= 10.0))
        return MDL_FAIL(m, MDL_E_INPUT, "drop test: drop_height_m = %g: must be in (0, 10]", H);
    const double g = DEM_GRAVITY_EARTH_M_S2;
    const double v_in = sqrt(2.0 * g * H);
    dem_ctx *d = NULL;
    lab_mats mt;
    int rc = lab_ctx_create(m, s, 1.2 * v_in, &d, &mt);
    if (rc) return rc;
    const double R = s->radius_m;
    const double n[3] = {0, 0, 1}, o[3] = {0, 0, 0};
    int plate;
    int64_t id;
    dem_particle p = {.x_m = {0, 0, R + H}, .radius_m = R, .material = mt.mp};
    if ((rc = dem_part_create_plane(d, o, n, mt.mw, &plate)) ||
        (rc = dem_particle_add(d, &p, 1, &id)) || (rc = dem_ctx_init(d))) {
        rc = lab_dem_fail(m, d, rc, "drop", "set-up");
        dem_ctx_free(&d);
        return rc;
    }
    /* Phases: 0 falling, 1 in contact, 2 separated. */
    int phase = 0;
    double t_touch = 0.0, t_sep = 0.0, v_touch = 0.0, apex = 0.0;
    const double dt = dem_ctx_get_dt(d);
    /* Free fall takes sqrt(2H/g); give it that plus 1 s for the contact and the rebound. */
    const long max_steps = (long)((sqrt(2.0 * H / g) + 1.0) / dt);
    for (long k = 0; k < max_steps && phase < 2; k++) {
        dem_particle prev;
        dem_particle_get(d, id, &prev);
        if ((rc = dem_ctx_step(d, 1))) {
            rc = lab_dem_fail(m, d, rc, "drop", "step");
            dem_ctx_free(&d);
            return rc;
        }
        long nc = 0;
        dem_part_get_contacts(d, plate, &nc);
        dem_particle q;
        dem_particle_get(d, id, &q);
        if (phase == 0 && nc > 0) {
            phase = 1;
            /* touch (z = R) from the free flight of the last step before it: solve
             * z_prev + v t - g t^2 / 2 = R for the first t > 0 */
            const double v = prev.v_m_s[2], h0 = prev.x_m[2] - R;
            v_touch = sqrt(v * v + 2.0 * g * (h0 > 0 ? h0 : 0.0));
            t_touch = dem_ctx_get_time(d) - dt + (v + v_touch) / g;
        } else if (phase == 1 && nc == 0) {
            phase = 2;
            /* separation (z = R) from the free flight back from the first free state */
            const double v = q.v_m_s[2], h1 = q.x_m[2] - R;
            t_sep = dem_ctx_get_time(d) -
                    (v > 0 ? (-v + sqrt(v * v + 2.0 * g * (h1 > 0 ? h1 : 0.0))) / g : 0.0);
            if (q.v_m_s[2] > 0.0)
                apex = q.x_m[2] - R + q.v_m_s[2] * q.v_m_s[2] / (2.0 * g);
            else
                apex = 0.0;
        }
    }
    dem_ctx_free(&d);
    if (phase < 2)
        return MDL_FAIL(m, MDL_E_NOCONV,
                        "drop test: the sphere did not leave the plate (H = %g m, e = %g)", H,
                        s->pw.restitution);
    out->drop_height_m = H;
    out->bounce_height_m = apex;
    out->restitution = sqrt(apex > 0 ? apex / H : 0.0);
    out->impact_speed_m_s = v_touch;
    out->contact_time_s = t_sep - t_touch;
    return MDL_OK;
}
