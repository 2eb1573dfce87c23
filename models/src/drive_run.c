/* A drive case's run on the drive train and the figures of the run (mdl/drive_case.h). */
#include <mdl/drive_case.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

int mdl_drive_case_run(mdl_ctx *m, const mdl_drive_case *dc, drive_ctx *c, drive_record *rec,
                       void (*progress)(void *user, double t_s, const drive_outputs *o),
                       void *user)
{
    const size_t nsteps = (size_t)ceil(dc->duration_s / dc->dt_out_s - 1e-9);
    for (size_t k = 1; k <= nsteps; k++) {
        const double t = fmin(k * dc->dt_out_s, dc->duration_s);
        if (dc->loaded) drive_load_apply(c, &dc->load);
        if (drive_advance_to(c, t)) return MDL_FAIL(m, MDL_E_NOCONV, "%s", drive_ctx_errmsg(c));
        drive_record_sample(rec, c);
        drive_outputs o;
        drive_get_outputs(c, &o);
        if (progress) progress(user, t, &o);
    }
    return MDL_OK;
}

int mdl_drive_record_channel(const char *name)
{
    for (int c = 0; c < drive_record_n_channels(); c++)
        if (!strcmp(drive_record_channel_name(c), name)) return c;
    return -1;
}

/* Mean and peak of a channel over samples [i0, i1). */
static void mean_peak(const drive_record *rec, const char *name, size_t i0, size_t i1,
                      double *mean, double *peak)
{
    const double *x = drive_record_channel(rec, mdl_drive_record_channel(name));
    double s = 0, pk = -INFINITY;
    for (size_t i = i0; i < i1; i++) {
        s += x[i];
        if (x[i] > pk) pk = x[i];
    }
    *mean = i1 > i0 ? s / (double)(i1 - i0) : 0;
    *peak = pk;
}

/* The steady window's first sample: after the last sample whose belt speed is off its final
 * value by more than 2 %, after 1 s (a quarter of a run shorter than 4 s), then over whole belt
 * loops back from the end. */
static size_t steady_start(const drive_record *rec, const drive_params *p, mdl_drive_summary *s)
{
    const double *t = drive_record_channel(rec, mdl_drive_record_channel("time_s"));
    const double *v = drive_record_channel(rec, mdl_drive_record_channel("belt_speed_m_s"));
    const size_t n = s->n;
    if (n < 2) return 0;
    const double vf = v[n - 1], T = t[n - 1] - t[0];
    double ts = t[0] + (T >= 4 ? 1.0 : 0.25 * T);
    for (size_t i = n - 1; i-- > 0;)
        if (fabs(v[i] - vf) > 0.02 * fabs(vf)) {
            ts = fmax(ts, t[i + 1]);
            break;
        }
    s->loop_s = fabs(vf) > 0 ? p->belt_length_m / fabs(vf) : INFINITY;
    s->steady_loops = (int)floor((t[n - 1] - ts) / s->loop_s);
    if (s->steady_loops > 0) ts = t[n - 1] - s->steady_loops * s->loop_s;
    size_t i0 = 0;
    while (i0 + 1 < n && t[i0] < ts - 1e-9) i0++;
    s->steady_t0_s = t[i0], s->steady_t1_s = t[n - 1];
    return i0;
}

/* The deflection largest in size, the smallest slip margin and take-up travel. */
static void extremes(const drive_record *rec, mdl_drive_summary *s)
{
    const double *defl = drive_record_channel(rec, mdl_drive_record_channel("deflection_max_m"));
    const double *marg = drive_record_channel(rec, mdl_drive_record_channel("slip_margin"));
    const double *uu = drive_record_channel(rec, mdl_drive_record_channel("takeup_travel_m"));
    s->deflection_max_m = 0, s->slip_margin_min = INFINITY, s->takeup_min_m = INFINITY;
    for (size_t i = 0; i < s->n; i++) {
        if (fabs(defl[i]) > fabs(s->deflection_max_m)) s->deflection_max_m = defl[i];
        if (marg[i] < s->slip_margin_min) s->slip_margin_min = marg[i];
        if (uu[i] < s->takeup_min_m) s->takeup_min_m = uu[i];
    }
}

void mdl_drive_summarize(const drive_record *rec, drive_ctx *d, mdl_drive_summary *s)
{
    double um, np;
    memset(s, 0, sizeof *s);
    s->n = drive_record_len(rec);
    const size_t i0 = steady_start(rec, drive_get_params(d), s), n = s->n;
    mean_peak(rec, "power_W", i0, n, &s->power_mean_W, &s->power_peak_W);
    mean_peak(rec, "head_shaft_torque_N_m", i0, n, &s->torque_mean_N_m, &s->torque_peak_N_m);
    mean_peak(rec, "tension_tight_N", i0, n, &s->tight_mean_N, &s->tight_peak_N);
    mean_peak(rec, "head_speed_rad_s", i0, n, &s->head_speed_mean_rad_s, &np);
    mean_peak(rec, "power_W", 0, i0, &um, &s->start_power_peak_W);
    mean_peak(rec, "head_shaft_torque_N_m", 0, i0, &um, &s->start_torque_peak_N_m);
    mean_peak(rec, "takeup_travel_m", 0, n, &um, &s->takeup_peak_m);
    extremes(rec, s);
    drive_energy e;
    drive_get_energy(d, &e);
    s->stored_J = e.kinetic_J + e.potential_J + e.elastic_J - e.stored_initial_J;
    s->losses_J = e.motor_loss_J + e.gear_loss_J + e.belt_damping_J + e.slip_J + e.effects_J +
                  e.stop_J;
    s->energy_in_J = e.electric_J + e.external_J;
}

void mdl_drive_case_csv_header(const mdl_drive_case *dc, const char *case_path, char *buf,
                               size_t len)
{
    snprintf(buf, len, "# filling: %s\n# takeup_force_N: %g\n# note: elevsim drive %s\n",
             dc->loaded ? (dc->load.direct_flow ? "direct-flow" : "none") : "none",
             dc->p.takeup_force_N, case_path);
}
