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

static void mean_peak(const drive_record *rec, const char *name, double *mean, double *peak)
{
    const double *x = drive_record_channel(rec, mdl_drive_record_channel(name));
    const size_t n = drive_record_len(rec);
    double s = 0, pk = -INFINITY;
    for (size_t i = 0; i < n; i++) {
        s += x[i];
        if (x[i] > pk) pk = x[i];
    }
    *mean = n ? s / n : 0;
    *peak = pk;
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
    mean_peak(rec, "power_W", &s->power_mean_W, &s->power_peak_W);
    mean_peak(rec, "head_shaft_torque_N_m", &s->torque_mean_N_m, &s->torque_peak_N_m);
    mean_peak(rec, "tension_tight_N", &s->tight_mean_N, &s->tight_peak_N);
    mean_peak(rec, "takeup_travel_m", &um, &s->takeup_peak_m);
    mean_peak(rec, "head_speed_rad_s", &s->head_speed_mean_rad_s, &np);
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
