/* design.c: the design object (cpl/design.h): reading the drive case and its `design:` section,
 * the steady duty run over whole belt loops after the start, its power breakdown from the drive
 * train's energy account, and the two starts from rest (DOL and the converter's ramp). */
#include "design_impl.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <mdl/cfg.h>
#include <mdl/duty.h>
#include <drive/takeup.h>
#include <mdl/machine.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static const double DT = 0.01; /* the runs' sample interval [s] */

int design_series_add(design_series *s, drive_ctx *c)
{
    if (s->n == s->cap) {
        size_t cap = s->cap ? 2 * s->cap : 1024;
        double **col[] = {&s->t, &s->power, &s->head_torque, &s->tight, &s->slack,
                          &s->defl, &s->travel, &s->current, &s->speed};
        for (size_t k = 0; k < sizeof col / sizeof *col; k++) {
            double *q = realloc(*col[k], cap * sizeof **col[k]);
            if (!q) return CPL_E_NOMEM;
            *col[k] = q;
        }
        s->cap = cap;
    }
    drive_outputs o;
    drive_get_outputs(c, &o);
    const size_t i = s->n++;
    s->t[i] = o.time_s, s->power[i] = o.power_W, s->head_torque[i] = o.head_shaft_torque_N_m;
    s->tight[i] = o.tension_tight_N, s->slack[i] = o.tension_slack_N;
    s->defl[i] = o.deflection_max_m, s->travel[i] = o.takeup_travel_m;
    s->current[i] = o.current_A, s->speed[i] = o.belt_speed_m_s;
    return CPL_OK;
}

void design_series_free(design_series *s)
{
    free(s->t), free(s->power), free(s->head_torque), free(s->tight), free(s->slack);
    free(s->defl), free(s->travel), free(s->current), free(s->speed);
    memset(s, 0, sizeof *s);
}

double design_digging_force(const cpl_design *d, double v)
{
    const design_digging *g = &d->dig;
    if (!g->given) return 0;
    return g->F0_N + g->c_N_s2_m2 * v * v + (g->has_bed ? g->k_N_kg * (g->bed_kg - g->bed_ref_kg) : 0);
}

double design_digging_torque(const cpl_design *d, double v)
{
    if (!d->dig.given) return 0;
    const drive_params *p = &d->dc.p;
    /* F over the zone's path is the work of one pass, F s; passes come every pitch / v, so the
     * power is F s v / t_k, on the boot drum a torque F s r / t_k (the drum turns at v / r) */
    const double tk = p->belt_length_m / p->n_buckets;
    return design_digging_force(d, v) * d->dig.path_m / tk * p->drum_radius_m;
}

/* An optional number: def (NaN allowed: "not given") when the key or the map is missing. */
static int opt(mdl_ctx *m, mdl_node *map, const char *key, double def, double lo, double hi,
               double *out)
{
    *out = def;
    if (!map || !mdl_node_child(map, key)) return MDL_OK;
    return mdl_node_get_double(m, map, key, MDL_REQUIRED, lo, hi, out);
}

static double wall_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* The map's optional bed term (bed_N_kg with bed_ref_kg and bed_range_kg, all or none). */
static int read_bed_term(cpl_design *d, mdl_node *dg)
{
    design_digging *g = &d->dig;
    if (!mdl_node_child(dg, "bed_N_kg")) {
        const char *stray = mdl_node_child(dg, "bed_ref_kg") ? "bed_ref_kg" :
                            mdl_node_child(dg, "bed_range_kg") ? "bed_range_kg" : NULL;
        return stray ? MDL_FAIL(d->m, MDL_E_INPUT, "%s:%d: design.digging.%s without bed_N_kg "
                                "(the bed term is bed_N_kg, bed_ref_kg and bed_range_kg)", d->path,
                                mdl_node_line(dg), stray) : MDL_OK;
    }
    double range[2] = {0, 0};
    g->has_bed = 1;
    int rc = mdl_node_get_double(d->m, dg, "bed_N_kg", MDL_REQUIRED, -1e6, 1e6, &g->k_N_kg);
    if (!rc) rc = mdl_node_get_double(d->m, dg, "bed_ref_kg", MDL_REQUIRED, 0, 1e9, &g->bed_ref_kg);
    if (!rc) rc = mdl_node_get_vec(d->m, dg, "bed_range_kg", 2, 1, range);
    if (!rc && !(range[0] <= range[1] && range[0] >= 0))
        rc = MDL_FAIL(d->m, MDL_E_INPUT, "%s:%d: design.digging.bed_range_kg: [%g, %g] is empty "
                      "(give [m_min, m_max], 0 <= m_min <= m_max)", d->path, mdl_node_line(dg),
                      range[0], range[1]);
    g->bed_min_kg = range[0], g->bed_max_kg = range[1];
    return rc;
}

/* The `digging:` map of the design section. */
static int read_digging(cpl_design *d, mdl_node *dg)
{
    const char *src = "";
    double range[2] = {0, 0};
    if (!dg) return MDL_OK;
    d->dig.given = 1;
    int rc = mdl_node_get_double(d->m, dg, "F0_N", MDL_REQUIRED, 0, 1e6, &d->dig.F0_N);
    if (!rc) rc = mdl_node_get_double(d->m, dg, "c_N_s2_m2", MDL_REQUIRED, -1e6, 1e6,
                                      &d->dig.c_N_s2_m2);
    if (!rc) rc = mdl_node_get_double(d->m, dg, "path_m", MDL_REQUIRED, 1e-6, 1e3, &d->dig.path_m);
    if (!rc) rc = mdl_node_get_vec(d->m, dg, "speed_range_m_s", 2, 1, range);
    if (!rc) rc = mdl_node_get_string(d->m, dg, "source", "", &src);
    if (!rc && !(range[0] <= range[1] && range[0] > 0))
        rc = MDL_FAIL(d->m, MDL_E_INPUT, "%s:%d: design.digging.speed_range_m_s: [%g, %g] is "
                      "empty (give [v_min, v_max], 0 < v_min <= v_max)", d->path,
                      mdl_node_line(dg), range[0], range[1]);
    if (!rc) rc = read_bed_term(d, dg);
    if (!rc) rc = mdl_node_check_known(d->m, dg, "design.digging");
    d->dig.v_min_m_s = range[0], d->dig.v_max_m_s = range[1];
    snprintf(d->dig.source, sizeof d->dig.source, "%s", src);
    return rc;
}

/* design.coupled_case (a path relative to the design case's directory), its run length and the
 * tolerance of the electric input (10 %: the and docs/sizing.md's figure). */
static int read_coupled(cpl_design *d, mdl_node *ds)
{
    const char *cc = "";
    int rc = opt(d->m, ds, "coupled_duration_s", 0, 0, 1e6, &d->coupled_duration_s);
    if (!rc) rc = opt(d->m, ds, "coupled_tolerance", 0.10, 0, 1, &d->coupled_tol);
    if (!rc && ds) rc = mdl_node_get_string(d->m, ds, "coupled_case", "", &cc);
    const char *sl = strrchr(d->path, '/');
    if (!rc && cc[0] && cc[0] != '/' && sl)
        snprintf(d->coupled_case, sizeof d->coupled_case, "%.*s/%s", (int)(sl - d->path), d->path,
                 cc);
    else if (!rc) snprintf(d->coupled_case, sizeof d->coupled_case, "%s", cc);
    return rc;
}

/* The `design:` section; every key optional (docs/sizing.md gives the defaults and their
 * grounds). */
static int read_section(cpl_design *d, mdl_node *ds)
{
    mdl_ctx *m = d->m;
    const double F = drive_takeup_force(&d->dc.p, 0.0), nan = NAN;
    double allow[2] = {1.1, 1.3};
    int rc = 0;
    long loops = 2;
    rc = opt(m, ds, "frequency_Hz", nan, 0, 1e4, &d->f_Hz);
    if (!rc) rc = opt(m, ds, "power_margin", 0.10, 0, 5, &d->power_margin);
    if (!rc) rc = opt(m, ds, "deflection_limit_m", nan, 0, 10, &d->defl_limit_m);
    if (!rc) rc = opt(m, ds, "belt_safety_factor_min", 10, 1, 100, &d->sf_min);
    if (!rc) rc = opt(m, ds, "takeup_min_N", 0.1 * F, 0, 1e8, &d->takeup_min_N);
    if (!rc) rc = opt(m, ds, "takeup_max_N", 1.5 * F, 0, 1e8, &d->takeup_max_N);
    if (!rc) rc = opt(m, ds, "takeup_step_N", 0.1 * F, 1e-6, 1e8, &d->takeup_step_N);
    if (!rc) rc = opt(m, ds, "takeup_margin", 0.2, 0, 10, &d->takeup_margin);
    if (!rc) rc = opt(m, ds, "creep_allowance", 0.005, 0, 0.2, &d->creep);
    if (!rc) rc = opt(m, ds, "thermal_strain", 0, -0.1, 0.1, &d->heat_strain);
    if (!rc) rc = opt(m, ds, "ramp_s", 5, 0.01, 600, &d->ramp_s);
    if (!rc) rc = opt(m, ds, "vfd_overload", 1.5, 1, 10, &d->vfd_overload);
    if (!rc && ds) rc = mdl_node_get_int(m, ds, "loops", 2, 0, 1, 100, &loops);
    if (!rc && ds && mdl_node_child(ds, "hand_allowance"))
        rc = mdl_node_get_vec(m, ds, "hand_allowance", 2, 1, allow);
    if (!rc && ds) rc = read_digging(d, mdl_node_child(ds, "digging"));
    if (!rc) rc = opt(m, ds, "boot_bed_kg", d->dig.bed_ref_kg, 0, 1e9, &d->dig.bed_kg);
    if (!rc && ds && mdl_node_child(ds, "boot_bed_kg") && !d->dig.has_bed)
        rc = MDL_FAIL(m, MDL_E_INPUT, "%s:%d: design.boot_bed_kg: the digging map has no bed term "
                      "(bed_N_kg; elevsim design --fit-digging gives one from runs at two fill "
                      "levels)", d->path, mdl_node_line(mdl_node_child(ds, "boot_bed_kg")));
    if (!rc) rc = opt(m, ds, "uncertainty_rel", 0.2, 0, 0.9, &d->unc_rel);
    if (!rc) rc = read_coupled(d, ds);
    if (!rc) rc = opt(m, ds, "hand_scooping_work_J_kg", nan, 0, 1e6, &d->hand_Ah);
    if (!rc) rc = opt(m, ds, "hand_c_k", 1, 0, 10, &d->hand_ck);
    if (!rc) rc = opt(m, ds, "hand_secondary", 0.05, 0, 5, &d->hand_secondary);
    mdl_node *un = ds ? mdl_node_child(ds, "uncertainty") : NULL;
    for (size_t i = 0; !rc && un && i < mdl_node_len(un) && i < CPL_DESIGN_MAX_INPUTS; i++) {
        const char *key;
        mdl_node *v = mdl_node_at(un, i, &key);
        double x, probe;
        if ((rc = mdl_node_as_double(m, v, key, &x))) break;
        if (mdl_machine_param_get(&d->dc.p, key, &probe) || !(x > 0 && x < 1))
            rc = MDL_FAIL(m, MDL_E_INPUT, "%s:%d: design.uncertainty.%s: %s", d->path,
                          mdl_node_line(v), key, !(x > 0 && x < 1) ? "a relative range in (0, 1)"
                          : "not a machine parameter (the flat names of overrides:)");
        snprintf(d->unc_name[d->n_unc], 64, "%s", key);
        d->unc_value[d->n_unc++] = x;
    }
    if (!rc && ds) rc = mdl_node_check_known(m, ds, "design");
    d->loops = (int)loops, d->allow_lo = allow[0], d->allow_hi = allow[1];
    return rc;
}

/* The machine file's nameplate and the ratings the design holds the belt and gearbox to. */
static int read_machine_extras(cpl_design *d)
{
    mdl_cfg *cfg = NULL;
    int declared, rc = mdl_cfg_open(d->m, d->machine_path, &cfg);
    if (rc) return rc;
    mdl_node *root = mdl_cfg_root(cfg);
    rc = mdl_machine_read_nameplate(d->m, root, &d->np, &declared);
    mdl_node *belt = mdl_node_child(root, "belt"), *gb = mdl_node_child(root, "gearbox");
    if (!rc) rc = opt(d->m, belt, "strength_N_mm", NAN, 0, 1e5, &d->strength_N_mm);
    if (!rc) rc = opt(d->m, gb, "rated_torque_N_m", NAN, 0, 1e9, &d->gear_rated_N_m);
    if (!rc) rc = opt(d->m, belt, "width_m", NAN, 0, 100, &d->belt_width_m);
    mdl_node *bk = mdl_node_child(root, "buckets");
    if (!rc) rc = opt(d->m, bk, "bolts", NAN, 1, 100, &d->bolts);
    if (!rc) rc = opt(d->m, bk, "bolt_pullout_N", NAN, 0, 1e8, &d->bolt_pullout_N);
    if (!rc) rc = opt(d->m, bk, "bolt_lever_m", NAN, 1e-4, 10, &d->bolt_lever_m);
    if (!rc && !isnan(d->bolts) && d->bolts != floor(d->bolts))
        rc = MDL_FAIL(d->m, MDL_E_INPUT, "%s:%d: buckets.bolts: %g is not a whole number",
                      d->machine_path, mdl_node_line(mdl_node_child(bk, "bolts")), d->bolts);
    mdl_cfg_close(&cfg);
    return rc;
}

int cpl_design_create(const char *path, cpl_design **out)
{
    cpl_design *d = calloc(1, sizeof *d);
    *out = d;
    if (!d) return CPL_E_NOMEM;
    snprintf(d->path, sizeof d->path, "%s", path);
    snprintf(d->r.version, sizeof d->r.version, "elevsim");
    if (mdl_ctx_create(&d->m)) return CPL_FAIL(&d->err, CPL_E_NOMEM, "out of memory");
    if (mdl_drive_case_read(d->m, path, &d->dc))
        return CPL_FAIL(&d->err, CPL_E_INPUT, "%s", mdl_ctx_errmsg(d->m));
    mdl_cfg *cfg = NULL;
    int rc = mdl_cfg_open(d->m, path, &cfg);
    if (!rc) rc = read_section(d, mdl_node_child(mdl_cfg_root(cfg), "design"));
    mdl_cfg_close(&cfg);
    if (!rc) rc = mdl_machine_path_from(d->m, path, d->dc.machine, d->machine_path,
                                        sizeof d->machine_path);
    if (!rc) rc = read_machine_extras(d);
    if (rc) return CPL_FAIL(&d->err, CPL_E_INPUT, "%s", mdl_ctx_errmsg(d->m));
    if (isnan(d->f_Hz)) d->f_Hz = d->dc.sch_n ? d->dc.sch_f[d->dc.sch_n - 1] : d->dc.p.vfd_f_rated_Hz;
    if (d->f_Hz < d->dc.p.vfd_f_min_Hz || d->f_Hz > d->dc.p.vfd_f_max_Hz)
        return CPL_FAIL(&d->err, CPL_E_INPUT, "%s: design.frequency_Hz %g outside the "
                        "converter's %g .. %g Hz", path, d->f_Hz, d->dc.p.vfd_f_min_Hz,
                        d->dc.p.vfd_f_max_Hz);
    d->defl_given = !isnan(d->defl_limit_m);
    if (isnan(d->defl_limit_m)) d->defl_limit_m = d->dc.p.head_height_m / 320;
    return CPL_OK;
}

void cpl_design_free(cpl_design **dp)
{
    cpl_design *d = dp ? *dp : NULL;
    if (!d) return;
    mdl_drive_case_free(&d->dc);
    mdl_ctx_free(&d->m);
    design_series_free(&d->steady), design_series_free(&d->dol), design_series_free(&d->ramp);
    free(d->span_z), free(d->span_w), free(d->span_wmax), free(d->tens_s), free(d->tens_T);
    free(d);
    *dp = NULL;
}

const char *cpl_design_errmsg(const cpl_design *d) { return d ? d->err.msg : "out of memory"; }
const cpl_design_result *cpl_design_get_result(const cpl_design *d) { return &d->r; }

void cpl_design_set_version(cpl_design *d, const char *version)
{
    snprintf(d->r.version, sizeof d->r.version, "%s", version);
}

const char *cpl_verdict_name(cpl_verdict v)
{
    return v == CPL_VERDICT_PASS ? "pass" : v == CPL_VERDICT_FAIL ? "FAIL" : "not checked";
}

int design_make_drive(cpl_design *d, const drive_params *p, size_t n, const double *ts,
                      const double *fs, double v0, drive_ctx **c)
{
    mdl_drive_case dc = d->dc;
    dc.p = *p;
    dc.sch_n = n, dc.sch_t = (double *)ts, dc.sch_f = (double *)fs, dc.v0_m_s = v0;
    if (mdl_drive_case_create_drive(d->m, &dc, c))
        return CPL_FAIL(&d->err, CPL_E_INPUT, "%s: %s", d->path, mdl_ctx_errmsg(d->m));
    return CPL_OK;
}

/* Advance one sample interval with the case's load and the digging map applied. */
int design_step(cpl_design *d, drive_ctx *c, double t)
{
    drive_outputs o;
    drive_get_outputs(c, &o);
    int rc = d->dc.loaded ? drive_load_apply(c, &d->dc.load) : 0;
    if (!rc) rc = drive_set_drum_loads(c, 0, design_digging_torque(d, fmax(o.belt_speed_m_s, 0)));
    if (!rc) rc = drive_advance_to(c, t);
    if (rc) return CPL_FAIL(&d->err, CPL_E_NOCONV, "%s: %s", d->path, drive_ctx_errmsg(c));
    return CPL_OK;
}

/* The take-up force at which the drive drum would just hold the belt with the present head
 * tensions (capstan, Euler-Eytelwein T1 / T2 <= e^(mu theta), wrap theta = pi): a gravity take-up's
 * force change dF moves both tensions by dF / 2 (quasi-static), so the slip limit is met at
 * F + 2 (T_hi - e T_lo) / (e - 1). */
double design_capstan_force(const drive_params *p, const drive_outputs *o)
{
    const double e = exp(p->belt_drum_friction * M_PI);
    const double hi = fmax(o->tension_tight_N, o->tension_slack_N);
    const double lo = fmin(o->tension_tight_N, o->tension_slack_N);
    return drive_takeup_force(p, 0.0) + 2 * (hi - e * lo) / (e - 1);
}

static void add_row(cpl_design_result *r, const char *name, double P, const char *how)
{
    if (r->n_rows >= CPL_DESIGN_MAX_ROWS) return;
    cpl_design_row *w = &r->row[r->n_rows++];
    snprintf(w->name, sizeof w->name, "%s", name);
    snprintf(w->how, sizeof w->how, "%s", how);
    w->power_W = P;
}

/* The breakdown of the window's electric input from the energy account (drive/ctx.h), the load
 * work split into the lift by hand (content mass rate x g x height from the feed to the head
 * drum's top, where drive_load_apply puts the weight), eq 4.11's filling drag and the digging
 * map; what the drive's load work holds beyond them is its own row. */
static void breakdown(cpl_design *d, const drive_energy *e0, const drive_energy *e1, double v,
                      double w_boot)
{
    cpl_design_result *r = &d->r;
    const drive_params *p = &d->dc.p;
    const double dt = r->window_t1_s - r->window_t0_s;
    const double tk = p->belt_length_m / p->n_buckets, mb = d->dc.loaded ? r->bucket_content_kg : 0;
    const double lift = mb / tk * v * p->gravity_m_s2 * r->lift_m;
    const double fill = d->dc.loaded && d->dc.load.direct_flow
                            ? drive_load_filling_drag(&d->dc.load, p, v) * v : 0;
    const double dig = design_digging_torque(d, v) * w_boot;
    const double load = -(e1->external_J - e0->external_J) / dt;
    const double st1 = e1->kinetic_J + e1->potential_J + e1->elastic_J;
    const double st0 = e0->kinetic_J + e0->potential_J + e0->elastic_J;
    char how[160];
    snprintf(how, sizeof how, "m' g dH: %.4g kg/s x %.3g m (feed %.3g m to the content's height "
             "over the head drum's top)", mb / tk * v, r->lift_m, d->dc.load.feed_height_m);
    add_row(r, "lift", lift, how);
    add_row(r, "direct-flow filling", fill, "eq 4.11: F_s v, F_s = V_k k_phi rho (v_1 + v) v / t_k");
    add_row(r, "scooping / digging", dig, !d->dig.given ? "not on the fast path without a digging "
            "map (design.digging)" : d->dig.has_bed ? "digging map: (F0 + c v^2 + k (m_bed - m_ref)) "
            "over the zone path s, F s v / t_k" : "digging map: (F0 + c v^2) over the zone path s, "
            "F s v / t_k");
    add_row(r, "other load work", load - lift - fill - dig, "the drive's bucket-load work beyond "
            "the rows above (the load's smoothing over a pitch)");
    add_row(r, "belt damping", (e1->belt_damping_J - e0->belt_damping_J) / dt,
            "Kelvin-Voigt and transverse damping of the belt model");
    add_row(r, "belt slip on the drums", (e1->slip_J - e0->slip_J) / dt, "belt-drum friction work");
    add_row(r, "bearings, bending, drag (effects)", (e1->effects_J - e0->effects_J) / dt,
            "the machine's and the case's loss effects");
    add_row(r, "take-up end stops", (e1->stop_J - e0->stop_J) / dt, "end-stop damping");
    add_row(r, "gearbox", (e1->gear_loss_J - e0->gear_loss_J) / dt, "the gearbox's loss model");
    add_row(r, "motor", (e1->motor_loss_J - e0->motor_loss_J) / dt,
            "copper and iron losses of the motor circuit");
    add_row(r, "stored (change)", (st1 - st0) / dt, "kinetic + potential + elastic over the window");
    double sum = 0;
    for (int i = 0; i < r->n_rows; i++) sum += r->row[i].power_W;
    r->audit_residual_W = r->electric_W - sum;
    r->motor_shaft_W = r->electric_W - (e1->motor_loss_J - e0->motor_loss_J) / dt;
}

/* The motor's loading and required rating from the window's shaft power, and the digging map's
 * force at the window's belt speed with whether the map covers it. */
static void rating_and_map(cpl_design *d)
{
    cpl_design_result *r = &d->r;
    const double v = r->belt_speed_m_s;
    r->required_rating_W = r->motor_shaft_W * (1 + d->power_margin);
    r->loading = r->rated_power_W > 0 ? r->motor_shaft_W / r->rated_power_W : NAN;
    r->digging = d->dig.given;
    r->digging_force_N = design_digging_force(d, v);
    /* in range within 2 %: a map from one speed covers the run at that speed's slip */
    r->digging_in_range = !d->dig.given || (v >= 0.98 * d->dig.v_min_m_s &&
                                            v <= 1.02 * d->dig.v_max_m_s);
    const design_digging *g = &d->dig;
    r->digging_bed_kg = g->given && g->has_bed ? g->bed_kg : NAN;
    r->digging_bed_in_range = !g->given || !g->has_bed ||
                              (g->bed_kg >= 0.98 * g->bed_min_kg && g->bed_kg <= 1.02 * g->bed_max_kg);
}

/* The steady duty run: start at the synchronous belt speed, hold f, settle for half a loop
 * (at least 1 s), then measure over d->loops whole belt loops. */
static int steady_run(cpl_design *d)
{
    cpl_design_result *r = &d->r;
    const drive_params *p = &d->dc.p;
    const double v = mdl_duty_belt_speed(p, d->f_Hz, mdl_duty_rated_slip(d->m, d->machine_path));
    const double ts[1] = {0}, fs[1] = {d->f_Hz};
    drive_ctx *c = NULL;
    int rc = design_make_drive(d, p, 1, ts, fs, v, &c);
    r->loop_s = p->belt_length_m / v;
    r->window_t0_s = DT * ceil(fmax(1.0, 0.5 * r->loop_s) / DT);
    r->window_t1_s = r->window_t0_s + DT * ceil(d->loops * r->loop_s / DT);
    drive_energy e0 = {0}, e1;
    r->capstan_min_N = -INFINITY;
    double sP = 0, sP2 = 0, sQ = 0, sV = 0, sWb = 0;
    long n = 0;
    for (long k = 1; !rc && k * DT <= r->window_t1_s + 1e-9; k++) {
        rc = design_step(d, c, k * DT);
        if (!rc) rc = design_series_add(&d->steady, c);
        if (rc || k * DT < r->window_t0_s - 1e-9) continue;
        if (n == 0) drive_get_energy(c, &e0);
        drive_outputs o;
        drive_get_outputs(c, &o);
        sP += o.power_W, sP2 += o.power_W * o.power_W, sQ += o.head_shaft_torque_N_m;
        sV += o.belt_speed_m_s, sWb += o.boot_speed_rad_s, n++;
        r->electric_peak_W = fmax(r->electric_peak_W, o.power_W);
        r->head_torque_peak_N_m = fmax(r->head_torque_peak_N_m, o.head_shaft_torque_N_m);
        r->tight_max_N = fmax(r->tight_max_N, o.tension_tight_N);
        r->defl_max_m = fmax(r->defl_max_m, fabs(o.deflection_max_m));
        r->capstan_min_N = fmax(r->capstan_min_N, design_capstan_force(p, &o));
        if (d->span_w && !drive_get_span_state(c, 0, d->span_z, d->span_w, NULL, NULL))
            for (int g = 0; g < d->n_span; g++)
                d->span_wmax[g] = fmax(d->span_wmax[g], fabs(d->span_w[g]));
    }
    if (!rc) {
        drive_get_energy(c, &e1);
        r->window_t0_s = r->window_t1_s - (n - 1) * DT;
        r->electric_W = sP / n, r->head_torque_N_m = sQ / n, r->belt_speed_m_s = sV / n;
        r->electric_sd_W = sqrt(fmax(sP2 / n - r->electric_W * r->electric_W, 0));
        breakdown(d, &e0, &e1, r->belt_speed_m_s, sWb / n);
        rating_and_map(d);
        r->head_shaft_W = r->head_torque_N_m * r->belt_speed_m_s / p->drum_radius_m;
        d->n_tens = p->n_nodes;
        d->tens_s = malloc(d->n_tens * sizeof *d->tens_s);
        d->tens_T = malloc(d->n_tens * sizeof *d->tens_T);
        if (d->tens_s && d->tens_T) drive_get_tension(c, d->tens_s, d->tens_T, &d->n_tens);
        else d->n_tens = 0;
    }
    drive_ctx_free(&c);
    return rc;
}

/* A start from rest: the full frequency at t = 0 (ramp_s 0: direct on line) or a linear ramp
 * from 0 Hz, then 1.5 s (at least a fifth of a loop) at the duty frequency. */
static int start_run(cpl_design *d, double ramp_s, design_series *s, cpl_design_start *o)
{
    const double ts[2] = {0, ramp_s}, fs[2] = {ramp_s > 0 ? 0 : d->f_Hz, d->f_Hz};
    drive_ctx *c = NULL;
    int rc = design_make_drive(d, &d->dc.p, 2, ts, fs, 0, &c);
    memset(o, 0, sizeof *o);
    o->ramp_s = ramp_s, o->min_slip_margin = INFINITY, o->t95_s = NAN;
    o->capstan_min_N = -INFINITY;
    o->duration_s = DT * ceil((ramp_s + fmax(1.5, 0.2 * d->r.loop_s)) / DT);
    for (long k = 1; !rc && k * DT <= o->duration_s + 1e-9; k++) {
        rc = design_step(d, c, k * DT);
        if (!rc) rc = design_series_add(s, c);
        if (rc) break;
        drive_outputs q;
        drive_get_outputs(c, &q);
        o->peak_current_A = fmax(o->peak_current_A, q.current_A);
        o->peak_motor_torque_N_m = fmax(o->peak_motor_torque_N_m, fabs(q.motor_torque_N_m));
        o->peak_head_torque_N_m = fmax(o->peak_head_torque_N_m, fabs(q.head_shaft_torque_N_m));
        o->peak_power_W = fmax(o->peak_power_W, q.power_W);
        o->peak_tight_N = fmax(o->peak_tight_N, q.tension_tight_N);
        o->min_slip_margin = fmin(o->min_slip_margin, q.slip_margin);
        o->capstan_min_N = fmax(o->capstan_min_N, design_capstan_force(&d->dc.p, &q));
        if (isnan(o->t95_s) && q.belt_speed_m_s >= 0.95 * d->r.belt_speed_m_s) o->t95_s = k * DT;
    }
    drive_ctx_free(&c);
    return rc;
}

/* The duty's figures known before the runs. */
static void duty(cpl_design *d)
{
    cpl_design_result *r = &d->r;
    const drive_params *p = &d->dc.p;
    snprintf(r->case_path, sizeof r->case_path, "%s", d->path);
    const char *mb = strrchr(d->dc.machine, '/'); /* a path: its file name labels the report */
    snprintf(r->machine, sizeof r->machine, "%.255s", mb ? mb + 1 : d->dc.machine);
    r->frequency_Hz = d->f_Hz, r->loops = d->loops, r->power_margin = d->power_margin;
    r->bucket_content_kg = d->dc.loaded ? drive_load_bucket_mass(&d->dc.load) : 0;
    /* from the feed to the head drum's top, where the content's centre of mass stands its lever
     * arm above the pitch line (drive_load_apply weighs the buckets between) */
    r->lift_m = p->head_height_m + p->drum_radius_m +
                (d->dc.loaded ? d->dc.load.content_offset_m - d->dc.load.feed_height_m : 0);
    r->rated_power_W = d->np.rated_power_W;
    r->defl_limit_m = d->defl_limit_m, r->safety_factor_min = d->sf_min;
    d->n_span = p->n_span_points + 2;
    d->span_z = calloc(d->n_span, sizeof *d->span_z);
    d->span_w = calloc(d->n_span, sizeof *d->span_w);
    d->span_wmax = calloc(d->n_span, sizeof *d->span_wmax);
    if (!d->span_z || !d->span_w || !d->span_wmax) { /* the envelope plot is left out */
        free(d->span_z), free(d->span_w), free(d->span_wmax);
        d->span_z = d->span_w = d->span_wmax = NULL, d->n_span = 0;
    }
}

int cpl_design_run(cpl_design *d, void (*progress)(void *, const char *, double), void *user)
{
    const double w0 = wall_s();
    if (d->ran) return CPL_FAIL(&d->err, CPL_E_INPUT, "a design runs once");
    d->ran = 1;
    duty(d);
    if (progress) progress(user, "steady duty run", 0);
    int rc = steady_run(d);
    if (!rc) design_hand(d);
    if (!rc && progress) progress(user, "direct-on-line start", 0.2);
    if (!rc) rc = start_run(d, 0, &d->dol, &d->r.dol);
    if (!rc && progress) progress(user, "ramp start", 0.3);
    if (!rc) rc = start_run(d, d->ramp_s, &d->ramp, &d->r.ramp);
    if (!rc) rc = design_uncertainty(d, progress, user);
    if (!rc) rc = design_takeup_run(d, progress, user);
    if (!rc) rc = design_bolts(d);
    if (!rc) design_checks(d);
    d->r.wall_s = wall_s() - w0;
    return rc;
}
