/* Stand-alone drive-train sweeps: power vs belt speed and take-up sizing (mdl/drive_sweep.h). */
#include <mdl/drive_sweep.h>

#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <drive/drive.h>
#include <mdl/bucket.h>
#include <mdl/cfg.h>
#include <mdl/drive_case.h>
#include <mdl/duty.h>
#include <mdl/elevator.h>
#include <mdl/machine.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

enum { NF = MDL_DRIVE_SWEEP_MAX_FREQ };

struct mdl_drive_sweep {
    mdl_ctx *ctx;                    /* borrowed */
    drive_params p;
    char name[256];                  /* the machine as named (option, case or default) */
    char path[PATH_MAX + 64];        /* the machine file */
    mdl_cfg *cfg;                    /* the drive case, while its load section is read */
    mdl_node *case_load;
    double F[NF + 1];                /* the frequencies, f0 at [nf] */
    int nf;
    double dlim, Tmax, A0, A1, dA;
    double boot_N_m;                 /* a resisting torque on the boot drum (a digging map) */
    mdl_machine_effects eff;         /* the machine file's effects (without a case) */
    mdl_drive_case dc;               /* the drive case's effects and their parameters */
    int has_case;
    int loaded;
    drive_analytic_load L[NF + 1];   /* the load at each frequency */
    int can[NF + 1];
    char why[NF + 1][256];
};

/* The case's machine overrides (none without a case). */
static int apply_overrides(mdl_drive_sweep *sw)
{
    mdl_node *ov = sw->cfg ? mdl_node_child(mdl_cfg_root(sw->cfg), "overrides") : NULL;
    for (size_t i = 0; ov && i < mdl_node_len(ov); i++) {
        const char *key;
        mdl_node *v = mdl_node_at(ov, i, &key);
        double x;
        char wb[512];
        if (mdl_node_as_double(sw->ctx, v, key, &x) ||
            mdl_machine_override(sw->ctx, &sw->p, key, x, mdl_node_where(v, wb, sizeof wb)))
            return MDL_E_INPUT;
    }
    return MDL_OK;
}

int mdl_drive_sweep_create(mdl_ctx *ctx, const char *case_path, const char *machine,
                           mdl_drive_sweep **out)
{
    *out = NULL;
    mdl_drive_sweep *sw = calloc(1, sizeof *sw);
    if (!sw) return MDL_FAIL(ctx, MDL_E_NOMEM, "drive sweep: out of memory");
    sw->ctx = ctx;
    int rc = MDL_OK;
    if (case_path) { /* a drive case: its machine, overrides and load */
        const char *mn = NULL;
        rc = mdl_cfg_open(ctx, case_path, &sw->cfg);
        if (!rc) rc = mdl_node_get_string(ctx, mdl_cfg_root(sw->cfg), "machine", NULL, &mn);
        if (!rc && !machine) machine = mn;
        if (!rc) sw->case_load = mdl_node_child(mdl_cfg_root(sw->cfg), "load");
    }
    if (!machine) machine = "validation-elevator";
    snprintf(sw->name, sizeof sw->name, "%s", machine);
    if (!rc) rc = mdl_machine_path_from(ctx, case_path, machine, sw->path, sizeof sw->path);
    if (!rc) rc = mdl_machine_load(ctx, sw->path, &sw->p);
    char abs_path[PATH_MAX]; /* the machine file named absolute in what follows */
    if (!rc && realpath(sw->path, abs_path) && strlen(abs_path) < sizeof sw->path)
        snprintf(sw->path, sizeof sw->path, "%s", abs_path);
    if (!rc) rc = apply_overrides(sw);
    /* the loss effects every run gets: the case's (the machine file's, then its own), else the
     * machine file's */
    if (!rc && case_path) rc = mdl_drive_case_read(ctx, case_path, &sw->dc), sw->has_case = !rc;
    else if (!rc) rc = mdl_machine_load_effects(ctx, sw->path, &sw->eff);
    if (rc) {
        mdl_drive_sweep_free(&sw);
        return rc;
    }
    *out = sw;
    return MDL_OK;
}

void mdl_drive_sweep_free(mdl_drive_sweep **sw)
{
    if (!sw || !*sw) return;
    mdl_cfg_close(&(*sw)->cfg);
    mdl_drive_case_free(&(*sw)->dc);
    free(*sw);
    *sw = NULL;
}

const drive_params *mdl_drive_sweep_machine(const mdl_drive_sweep *sw) { return &sw->p; }
const char *mdl_drive_sweep_machine_path(const mdl_drive_sweep *sw) { return sw->path; }
const char *mdl_drive_sweep_machine_name(const mdl_drive_sweep *sw) { return sw->name; }
int mdl_drive_sweep_n_frequencies(const mdl_drive_sweep *sw) { return sw->nf; }
double mdl_drive_sweep_frequency(const mdl_drive_sweep *sw, int i) { return sw->F[i]; }
int mdl_drive_sweep_loaded(const mdl_drive_sweep *sw) { return sw->loaded; }

int mdl_drive_sweep_set_frequencies(mdl_drive_sweep *sw, const double *f, int n, double f0)
{
    const drive_params *p = &sw->p;
    sw->nf = 0;
    if (n > 0)
        for (int i = 0; i < n && i < NF; i++) sw->F[sw->nf++] = f[i];
    else
        for (double x = fmax(p->vfd_f_min_Hz, 5); x <= p->vfd_f_max_Hz + 1e-9 && sw->nf < NF;
             x += 5)
            sw->F[sw->nf++] = x;
    for (int i = 0; i < sw->nf; i++)
        if (sw->F[i] < p->vfd_f_min_Hz || sw->F[i] > p->vfd_f_max_Hz)
            return MDL_FAIL(sw->ctx, MDL_E_INPUT, "%g Hz: outside the converter's range %g .. %g "
                            "Hz (%s: vfd.f_min_Hz, vfd.f_max_Hz)", sw->F[i], p->vfd_f_min_Hz,
                            p->vfd_f_max_Hz, sw->path);
    if (isnan(f0)) f0 = p->vfd_f_rated_Hz;
    sw->F[sw->nf] = f0;
    if (f0 < p->vfd_f_min_Hz || f0 > p->vfd_f_max_Hz)
        return MDL_FAIL(sw->ctx, MDL_E_INPUT, "--frequency-Hz %g: outside the converter's range "
                        "%g .. %g Hz", f0, p->vfd_f_min_Hz, p->vfd_f_max_Hz);
    return MDL_OK;
}

int mdl_drive_sweep_set_takeup(mdl_drive_sweep *sw, double dlim, double Tmax, double A0,
                               double A1, double dA)
{
    const drive_params *p = &sw->p;
    const double Fa = drive_takeup_force(p, 0.0);
    sw->dlim = isnan(dlim) ? p->head_height_m / 320 : dlim;
    sw->Tmax = isnan(Tmax) ? 6 * Fa : Tmax;
    sw->A0 = isnan(A0) ? 0.1 * Fa : A0;
    sw->A1 = isnan(A1) ? 1.5 * Fa : A1;
    sw->dA = isnan(dA) ? 0.1 * Fa : dA;
    if (!(sw->dA > 0) || !(sw->A1 >= sw->A0))
        return MDL_FAIL(sw->ctx, MDL_E_INPUT, "take-up range %g .. %g N in steps of %g N: empty",
                        sw->A0, sw->A1, sw->dA);
    return MDL_OK;
}

void mdl_drive_sweep_set_boot_load(mdl_drive_sweep *sw, double torque_N_m)
{
    sw->boot_N_m = torque_N_m;
}

void mdl_drive_sweep_get_takeup(const mdl_drive_sweep *sw, double *dlim, double *Tmax,
                                double *A0, double *A1, double *dA)
{
    *dlim = sw->dlim, *Tmax = sw->Tmax, *A0 = sw->A0, *A1 = sw->A1, *dA = sw->dA;
}

int mdl_drive_sweep_n_takeup(const mdl_drive_sweep *sw)
{
    return (int)floor((sw->A1 - sw->A0) / sw->dA + 1e-9) + 1;
}

/* The load at frequency i from the options: at the feed height (the deflection probe, else
 * mid-leg), 0.1 m drop, 45 deg chute, direct flow; a capacity sets the filling factor at the
 * speed of i. */
static void options_load(mdl_drive_sweep *sw, int i, double v, double kphi, double Vk,
                         double rho, double Q)
{
    const drive_params *p = &sw->p;
    sw->L[i] = (drive_analytic_load){kphi, Vk, rho,
                                     isnan(p->deflection_probe_z_m) ? 0.5 * p->head_height_m
                                                                    : p->deflection_probe_z_m,
                                     0.1, 45, 1, 0};
    const double pitch = p->belt_length_m / p->n_buckets;
    if (!isnan(Q) && mdl_duty_filling_factor(sw->ctx, "--mass-rate-t-h", Q, Vk, pitch, rho, v,
                                             &sw->L[i].filling_factor)) {
        sw->can[i] = 0;
        snprintf(sw->why[i], sizeof sw->why[i], "%s", mdl_ctx_errmsg(sw->ctx));
    }
    mdl_bucket b; /* the content's lever arm, as a case's load section defaults it */
    if (!mdl_bucket_of_machine(sw->ctx, sw->path, &b))
        sw->L[i].content_offset_m = mdl_bucket_content_offset(&b, sw->L[i].filling_factor);
}

int mdl_drive_sweep_set_load(mdl_drive_sweep *sw, const char *material, double kphi, double Vk,
                             double rho, double Q)
{
    const double slip = mdl_duty_rated_slip(sw->ctx, sw->path);
    if (!sw->case_load) {
        mdl_bulk_material bm;
        if (material && mdl_bulk_material_find(sw->ctx, NULL, material, &bm)) return MDL_E_INPUT;
        if (material && isnan(rho)) rho = bm.bulk_density_kg_m3;
        mdl_bucket b;
        if (isnan(Vk) && !mdl_bucket_of_machine(sw->ctx, sw->path, &b))
            mdl_bucket_volumes(sw->ctx, &b, NULL, &Vk);
    }
    sw->loaded = sw->case_load || (rho > 0 && Vk > 0);
    for (int i = 0; i <= sw->nf && sw->loaded; i++) {
        const double v = mdl_duty_belt_speed(&sw->p, sw->F[i], slip);
        mdl_duty_info info;
        sw->can[i] = 1, sw->why[i][0] = 0;
        if (!sw->case_load) options_load(sw, i, v, kphi, Vk, rho, Q);
        else if (mdl_duty_read_load(sw->ctx, sw->case_load, sw->path, &sw->p, v, &sw->L[i],
                                    &info)) {
            sw->can[i] = 0;
            snprintf(sw->why[i], sizeof sw->why[i], "%s", mdl_ctx_errmsg(sw->ctx));
        }
    }
    mdl_cfg_close(&sw->cfg); /* the load section is read */
    sw->case_load = NULL;
    return MDL_OK;
}

const drive_analytic_load *mdl_drive_sweep_load(const mdl_drive_sweep *sw, int i,
                                                const char **why)
{
    *why = sw->loaded && !sw->can[i] ? sw->why[i] : NULL;
    return sw->loaded ? &sw->L[i] : NULL;
}

double mdl_drive_sweep_run_s(const mdl_drive_sweep *sw, double dur, double f)
{
    return fmax(dur, sw->p.belt_length_m / mdl_duty_belt_speed(&sw->p, f, 0));
}

/* A run's samples every 10 ms: power and belt speed, the extremes after the first fifth of the
 * first length nk0. */
typedef struct {
    double *P, *V;
    int nk0, nmax;
} series;

/* Advance c from sample k to nk, the load applied before each step. */
static int advance(drive_ctx *c, const drive_analytic_load *l, series *s, int *k, int nk,
                   mdl_drive_sweep_point *o)
{
    int rc = 0;
    for (; !rc && *k <= nk; (*k)++) {
        if (l) drive_load_apply(c, l);
        rc = drive_advance_to(c, 0.01 * *k);
        drive_outputs q;
        drive_get_outputs(c, &q);
        s->P[*k] = q.power_W, s->V[*k] = q.belt_speed_m_s;
        if (*k > s->nk0 / 5) { /* after the first transient */
            if (q.slip_margin < o->margin_min) o->margin_min = q.slip_margin;
            if (fabs(q.deflection_max_m) > o->defl_max_m) o->defl_max_m = fabs(q.deflection_max_m);
            if (q.tension_tight_N > o->tight_max_N) o->tight_max_N = q.tension_tight_N;
            o->travel_min_m = fmin(o->travel_min_m, q.takeup_travel_m);
            o->travel_max_m = fmax(o->travel_max_m, q.takeup_travel_m);
        }
    }
    return rc;
}

/* Steady: the mean power of the last quarter of nk samples within 1 % of the quarter before. */
static int steady(const series *s, int nk)
{
    double a3 = 0, a4 = 0;
    const int q1 = nk / 2, q2 = 3 * nk / 4;
    for (int i = q1 + 1; i <= q2; i++) a3 += s->P[i] / (q2 - q1);
    for (int i = q2 + 1; i <= nk; i++) a4 += s->P[i] / (nk - q2);
    return fabs(a4 - a3) <= 0.01 * fabs(a4);
}

/* One run: start at the synchronous belt speed, hold f, apply the load every 10 ms, for dur,
 * and on while the figures are not steady (up to 4 x dur). Power and speed are averaged over
 * the second half of the run. */
/* The sweep's loss effects on c (after its init). */
static int apply_effects(const mdl_drive_sweep *sw, drive_ctx *c)
{
    if (!sw->has_case) return mdl_machine_effects_apply(sw->ctx, &sw->eff, c) ? DRIVE_E_INPUT : 0;
    const mdl_drive_case *dc = &sw->dc;
    int rc = 0;
    for (int i = 0; !rc && i < dc->n_effects; i++) rc = drive_set_effect(c, dc->effect[i], 1);
    for (int i = 0; !rc && i < dc->n_params; i++)
        rc = drive_set_effect_param(c, dc->param_effect[i], dc->param_key[i], dc->param_value[i]);
    return rc;
}

static int one_run(const mdl_drive_sweep *sw, const drive_params *p, double f,
                   const drive_analytic_load *l, double boot_N_m, double dur,
                   mdl_drive_sweep_point *o)
{
    mdl_ctx *ctx = sw->ctx;
    drive_ctx *c = NULL;
    double w_sync = 2 * M_PI * f / (p->motor_poles / 2.0) / p->gear_ratio;
    int rc = drive_ctx_create(p, &c);
    if (!rc) rc = drive_set_initial_speed(c, w_sync * p->drum_radius_m);
    if (!rc) rc = drive_ctx_init(c);
    double ts[1] = {0}, fs[1] = {f};
    if (!rc) rc = drive_set_schedule(c, 1, ts, fs);
    if (!rc) rc = apply_effects(sw, c);
    if (!rc && boot_N_m != 0) rc = drive_set_drum_loads(c, 0, boot_N_m);
    *o = (mdl_drive_sweep_point){0, 0, INFINITY, 0, 0, INFINITY, -INFINITY, 0, 0};
    series s = {.nk0 = (int)(dur / 0.01 + 0.5)};
    s.nmax = 4 * s.nk0;
    s.P = malloc((s.nmax + 1) * sizeof *s.P), s.V = malloc((s.nmax + 1) * sizeof *s.V);
    if (!s.P || !s.V) rc = 1;
    int nk = s.nk0, k = 1;
    while (!rc && !(rc = advance(c, l, &s, &k, nk, o))) {
        if ((o->steady = steady(&s, nk)) || nk + s.nk0 > s.nmax) break;
        nk += s.nk0;
    }
    if (rc) MDL_FAIL(ctx, MDL_E_NOCONV, "f = %g Hz: %s", f, c ? drive_ctx_errmsg(c) : "out of memory");
    int nav = 0;
    for (int i = nk / 2 + 1; !rc && i <= nk; i++) o->power_W += s.P[i], o->speed_m_s += s.V[i], nav++;
    o->power_W /= nav ? nav : 1;
    o->speed_m_s /= nav ? nav : 1;
    free(s.P), free(s.V);
    drive_ctx_free(&c);
    return rc ? MDL_E_NOCONV : MDL_OK;
}

int mdl_drive_sweep_run_speed(const mdl_drive_sweep *sw, int i, int loaded, double dur,
                              mdl_drive_sweep_point *out)
{
    const double f = sw->F[i];
    return one_run(sw, &sw->p, f, loaded ? &sw->L[i] : NULL, loaded ? sw->boot_N_m : 0,
                   mdl_drive_sweep_run_s(sw, dur, f), out);
}

int mdl_drive_sweep_run_takeup(const mdl_drive_sweep *sw, int k, double dur,
                               mdl_drive_sweep_point *out, double *force_N, int *ok)
{
    drive_params q = sw->p;
    const double f0 = sw->F[sw->nf];
    q.takeup = "gravity";
    q.takeup_force_N = sw->A0 + k * sw->dA;
    const int rc = one_run(sw, &q, f0, sw->loaded ? &sw->L[sw->nf] : NULL,
                           sw->loaded ? sw->boot_N_m : 0, mdl_drive_sweep_run_s(sw, dur, f0), out);
    *force_N = q.takeup_force_N;
    out->fails = rc ? MDL_SWEEP_FAIL_NOCONV : 0;
    if (!rc && !(out->margin_min > 0)) out->fails |= MDL_SWEEP_FAIL_SLIP;
    if (!rc && !(out->defl_max_m < sw->dlim)) out->fails |= MDL_SWEEP_FAIL_DEFLECTION;
    if (!rc && !(out->tight_max_N < sw->Tmax)) out->fails |= MDL_SWEEP_FAIL_TENSION;
    if (!rc && (out->travel_min_m < q.takeup_travel_min_m ||
                out->travel_max_m > q.takeup_travel_max_m))
        out->fails |= MDL_SWEEP_FAIL_TRAVEL;
    *ok = out->fails == 0;
    return MDL_OK;
}

void mdl_drive_sweep_fails_format(unsigned fails, char *buf, size_t len)
{
    static const char *const word[] = {"slip", "deflection", "tension", "travel",
                                       "the drive refused or failed"};
    size_t k = 0;
    buf[0] = 0;
    for (int b = 0; b < 5 && k < len; b++)
        if (fails & (1u << b)) {
            const int w = snprintf(buf + k, len - k, "%s%s", k ? ", " : "", word[b]);
            k += w > 0 ? (size_t)w : 0;
        }
}

int mdl_feasible_intervals(const double *x, const int *ok, int n, mdl_interval *out)
{
    int m = 0;
    for (int i = 0; i < n; i++) {
        if (!ok[i]) continue;
        if (i == 0 || !ok[i - 1]) out[m++] = (mdl_interval){x[i], x[i]};
        else out[m - 1].hi = x[i];
    }
    return m;
}

void mdl_intervals_format(const mdl_interval *iv, int n, const char *unit, char *buf, size_t len)
{
    size_t k = 0;
    buf[0] = 0;
    if (n == 0) snprintf(buf, len, "none");
    for (int i = 0; i < n && k < len; i++) {
        const char *sep = i ? ", " : "";
        int w = iv[i].lo == iv[i].hi
                    ? snprintf(buf + k, len - k, "%s%g %s", sep, iv[i].lo, unit)
                    : snprintf(buf + k, len - k, "%s%g .. %g %s", sep, iv[i].lo, iv[i].hi, unit);
        k += w > 0 ? (size_t)w : 0;
    }
}
