/* A synthetic recording from a coupled run (cpl/synth.h). */
#include <cpl/synth.h>

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include <cpl/case.h>
#include <cpl/sim.h>
#include <drive/drive.h>
#include <mdl/elevator.h>
#include <mdl/machine.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

enum { NCH = 6 };

/* What one generation holds. */
typedef struct {
    mdl_ctx *m;
    mdl_elevator_case *ec;
    const mdl_elevator_settings *S;
    cpl_sim *sim;
    size_t n;                   /* samples */
    double *t, *ts, *f, *y[NCH]; /* written times, true instants, frequency, channels */
    char *err;
    size_t errlen;
} gen;

static int gfail(gen *g, int code, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static int gfail(gen *g, int code, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(g->err, g->errlen, fmt, ap);
    va_end(ap);
    return code;
}

/* The header names the case's machine (a name as it is, a file as an absolute path) and its
 * machine_overrides, so that the replay sees the machine the run had; a take-up force given to
 * the generator wins over the case's. */
static int header_machine(gen *g, const char *case_path, mdl_synth_spec *s)
{
    const mdl_elevator_settings *S = g->S;
    if (strlen(S->machine) >= sizeof s->machine)
        return gfail(g, CPL_E_INPUT, "%s: machine path %s too long for the header", case_path,
                     S->machine);
    memcpy(s->machine, S->machine, strlen(S->machine) + 1);
    for (int i = 0; i < S->n_machine_overrides && s->n_overrides < 8; i++) {
        const char *key = S->machine_override_key[i];
        if (!strcmp(key, "takeup_force_N") && !isnan(s->takeup_force_N)) continue;
        snprintf(s->override_key[s->n_overrides], 64, "%s", key);
        s->override_value[s->n_overrides++] = S->machine_override_value[i];
    }
    return CPL_OK;
}

/* The drive train: the converter's plateaus with ramps or the case's held frequency, the
 * machine file's own effects (declared), then the hidden ones, started in steady running at
 * the first frequency's synchronous belt speed (as mdl_synth_write). */
static int make_drive(gen *g, const cpl_synth_coupled_spec *c, mdl_synth_spec *s, double T,
                      drive_ctx **out)
{
    drive_params P = *mdl_elevator_case_get_machine(g->ec);
    if (!isnan(s->takeup_force_N)) P.takeup_force_N = s->takeup_force_N;
    double st[MDL_SYNTH_MAX_SCHEDULE], sf[MDL_SYNTH_MAX_SCHEDULE];
    size_t ns = 1;
    if (c->use_steps) ns = mdl_synth_schedule(s, st, sf);
    else {
        st[0] = 0, sf[0] = g->S->frequency_Hz;
        s->steps_Hz[0] = g->S->frequency_Hz, s->n_steps = 1, s->hold_s = T + 1;
    }
    drive_ctx *drv = NULL;
    int rc = drive_ctx_create(&P, &drv), eff = 0;
    if (!rc) rc = drive_set_schedule(drv, ns, st, sf);
    if (!rc) rc = eff = mdl_machine_effects_apply(g->m, &g->S->machine_effects, drv);
    for (int e = 0; !rc && e < s->n_eff; e++) {
        rc = drive_set_effect(drv, s->eff_name[e], 1);
        for (int q = 0; !rc && q < s->eff_n_kv[e]; q++)
            rc = drive_set_effect_param(drv, s->eff_name[e], s->eff_key[e][q], s->eff_val[e][q]);
    }
    const double v0 = P.drum_radius_m * 2 * M_PI * sf[0] / (0.5 * P.motor_poles) / P.gear_ratio;
    if (!rc) rc = drive_set_initial_speed(drv, v0);
    if (rc) {
        gfail(g, CPL_E_INPUT, "%s: drive: %s", c->case_path,
              drv && !eff ? drive_ctx_errmsg(drv) : mdl_ctx_errmsg(g->m));
        drive_ctx_free(&drv);
        return CPL_E_INPUT;
    }
    *out = drv;
    return CPL_OK;
}

/* The sampling instants: written times on the grid, true instants with a Gaussian clock error
 * (seed + 17: not the noise stream of mdl_synth_write_series), kept increasing. */
static int sample_times(gen *g, const cpl_synth_coupled_spec *c, const mdl_synth_spec *s)
{
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    if (!rng) return gfail(g, CPL_E_NOMEM, "out of memory");
    gsl_rng_set(rng, s->seed + 17);
    for (size_t i = 0; i < g->n; i++) {
        g->t[i] = i * s->sample_dt_s;
        g->ts[i] = g->t[i] + (i ? gsl_ran_gaussian(rng, s->jitter_s) : 0);
        if (i && g->ts[i] <= g->ts[i - 1]) g->ts[i] = g->ts[i - 1] + 1e-6;
        g->f[i] = c->use_steps ? mdl_synth_frequency_at(s, g->t[i]) : g->S->frequency_Hz;
    }
    gsl_rng_free(rng);
    return CPL_OK;
}

/* Advance the coupled run to every true instant and read the drive's sensor outputs. */
static int run_samples(gen *g, const cpl_synth_coupled_spec *c, double T)
{
    drive_ctx *d = cpl_sim_get_drive(g->sim);
    for (size_t i = 0; i < g->n; i++) {
        if (g->ts[i] > cpl_sim_get_time(g->sim) && cpl_sim_advance_to(g->sim, g->ts[i]))
            return gfail(g, CPL_E_NOCONV, "t = %.4f s: %s", cpl_sim_get_time(g->sim),
                         cpl_sim_errmsg(g->sim));
        drive_outputs o;
        drive_get_outputs(d, &o);
        g->y[0][i] = o.power_meas_W, g->y[1][i] = o.current_meas_A;
        g->y[2][i] = o.drum_speed_meas_rpm, g->y[3][i] = o.belt_speed_m_s;
        g->y[4][i] = o.head_shaft_torque_N_m, g->y[5][i] = o.takeup_travel_m;
        if (c->progress)
            c->progress(c->user, cpl_sim_get_time(g->sim), T, o.power_W, o.head_shaft_torque_N_m);
    }
    return CPL_OK;
}

/* The case, the series' arrays, the drive train and the coupled sim. */
static int open_gen(gen *g, const cpl_synth_coupled_spec *c, mdl_synth_spec *s, double *T)
{
    if (mdl_ctx_create(&g->m)) return gfail(g, CPL_E_NOMEM, "out of memory");
    if (mdl_elevator_case_open(g->m, c->case_path, &g->ec))
        return gfail(g, CPL_E_INPUT, "%s", mdl_ctx_errmsg(g->m));
    g->S = mdl_elevator_case_get_settings(g->ec);
    int rc = header_machine(g, c->case_path, s);
    if (rc) return rc;
    *T = c->use_steps ? s->n_steps * s->hold_s
                      : (c->duration_s > 0 ? c->duration_s : g->S->duration_s);
    g->n = (size_t)floor(*T / s->sample_dt_s + 1e-9);
    g->t = calloc(g->n + 1, sizeof *g->t), g->ts = calloc(g->n + 1, sizeof *g->ts);
    g->f = calloc(g->n + 1, sizeof *g->f);
    int bad = !g->t || !g->ts || !g->f;
    for (int k = 0; k < NCH; k++) bad |= !(g->y[k] = calloc(g->n + 1, sizeof(double)));
    if (bad) return gfail(g, CPL_E_NOMEM, "out of memory");
    drive_ctx *drv = NULL;
    if ((rc = make_drive(g, c, s, *T, &drv))) return rc;
    cpl_settings cs = cpl_case_settings(g->S);
    cs.prescribed_speed_m_s = 0; /* a recording is of the coupled machine */
    rc = cpl_sim_create(mdl_elevator_case_get_dem(g->ec), drv, &cs, &g->sim); /* owns drv */
    if (!rc) rc = cpl_sim_init(g->sim);
    if (rc) return gfail(g, CPL_E_INPUT, "%s: %s", c->case_path, cpl_sim_errmsg(g->sim));
    return CPL_OK;
}

static void close_gen(gen *g)
{
    cpl_sim_free(&g->sim); /* frees the drive too (not the DEM: borrowed from the case) */
    mdl_elevator_case_close(&g->ec);
    mdl_ctx_free(&g->m);
    free(g->t), free(g->ts), free(g->f);
    for (int k = 0; k < NCH; k++) free(g->y[k]);
}

int cpl_synth_coupled(const cpl_synth_coupled_spec *c, mdl_synth_spec *s, double *T_s,
                      char *err, size_t errlen)
{
    gen g = {.err = err, .errlen = errlen};
    double T = 0;
    int rc = open_gen(&g, c, s, &T);
    if (!rc) rc = sample_times(&g, c, s);
    if (!rc) rc = run_samples(&g, c, T);
    if (!rc && !s->note[0])
        snprintf(s->note, sizeof s->note, "synthetic coupled run of %s (elevsim synth --coupled, "
                 "seed %lu)", g.S->name, s->seed);
    if (!rc && mdl_synth_write_series(g.m, s, c->filling, g.n, g.t, g.f, NULL,
                                      (const double *const *)g.y, c->out))
        rc = gfail(&g, CPL_E_IO, "%s", mdl_ctx_errmsg(g.m));
    close_gen(&g);
    *T_s = T;
    return rc;
}
