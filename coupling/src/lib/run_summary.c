/* The summary of a coupled run (cpl/run.h): the reductions of the series and the run's own
 * figures into the summary channels (run_channels.c), and the generic writers of the tables:
 * <prefix>_summary.json (one member per channel, "group.member" channels as one-line objects,
 * the two lists as arrays of objects) and <prefix>_series.csv (one column per series channel). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cpl/filling.h>
#include <dem/diag.h>

#include "atomic_file.h"
#include "json_out.h"
#include "run_impl.h"

/* The reducer of channel c over the series (cpl/run.h: CPL_RUN_MEAN_HALF .. _ABS_MAX). */
static double reduce(const cpl_run *run, const cpl_run_channel *c)
{
    const size_t i0 = run->n / 2, nh = run->n - i0;
    double v = c->reducer == CPL_RUN_MAX ? -INFINITY : c->reducer == CPL_RUN_MIN ? INFINITY : 0;
    for (size_t i = 0; i < run->n; i++) {
        const double x = run->ser[i][c->series];
        const double y = c->series2 >= 0 ? run->ser[i][c->series2] : x;
        switch (c->reducer) {
        case CPL_RUN_MEAN_HALF: if (i >= i0) v += x / nh; break;
        case CPL_RUN_MAX: v = fmax(v, c->series2 >= 0 ? fmax(x, y) : x); break;
        case CPL_RUN_MIN: v = fmin(v, c->series2 >= 0 ? fmin(x, y) : x); break;
        case CPL_RUN_ABS_MAX: if (fabs(x) > fabs(v)) v = x; break;
        }
    }
    return v;
}

/* k_phi, content and entry speed over the passes of the second half, as the other means (the
 * first passes come before the feed reaches the buckets, or while a bed is being dug into);
 * eq 4.11 with the run's own content and entry speed: F_s = m_b (v_1 + v) v / t_k, where m_b is
 * the mean content per bucket pass (measured at z_ref, no packing assumption). */
static void reduce_filling(cpl_run *run)
{
    const mdl_elevator_settings *S = run->S;
    const double t = run->t, rho = S->bulk_density_kg_m3, Vk = run->bc.Vk;
    double kphi = 0, mb = 0;
    size_t nk = 0, nmb = 0;
    for (size_t i = 0; i < run->npass; i++)
        if (Vk > 0 && run->pass[i].t_s >= 0.5 * t) kphi += run->pass[i].mass_kg / (rho * Vk), nk++;
    if (nk) kphi /= nk;
    for (size_t i = 0; i < run->npass; i++)
        if (run->pass[i].t_s >= 0.5 * t) mb += run->pass[i].mass_kg, nmb++;
    if (nmb) mb /= nmb;
    const double v1 = run->v1_mass > 0 ? run->v1_mom / run->v1_mass : 0;
    const double tkp = run->pitch;
    const double v = fabs(run->val[RS_BELT_SPEED][0]);
    run->n_second_half_passes = nk;
    run->val[RS_KPHI_MEAN][0] = kphi, run->val[RS_CONTENT][0] = mb, run->val[RS_V1][0] = v1;
    run->val[RS_PITCH][0] = tkp, run->val[RS_EQ411][0] = cpl_filling_eq411_N(mb, v1, v, tkp);
}

static void set3(double *dst, const double *src, int n)
{
    for (int q = 0; q < n; q++) dst[q] = src[q];
}

static void reduce_energy(cpl_run *run)
{
    cpl_energy e;
    cpl_sim_get_energy(run->sim, &e);
    const double E[] = {e.electric_in_J, e.inserted_J, e.drum_work_J, e.leg_work_J,
                        e.d_stored_drive_J, e.d_stored_particles_J, e.dissipated_drive_J,
                        e.dissipated_dem_J, e.carried_out_J, e.bucket_work_J, e.load_work_J,
                        e.exchange_J, e.residual_J, e.relative, e.exchange_correction_J,
                        e.drum_work_is_input, e.drive_loss.motor_J, e.drive_loss.gear_J,
                        e.drive_loss.belt_damping_J, e.drive_loss.slip_J, e.drive_loss.effects_J,
                        e.drive_loss.stop_J};
    for (int i = 0; i <= RS_L_STOP - RS_E_ELECTRIC; i++) run->val[RS_E_ELECTRIC + i][0] = E[i];
    cpl_timing tm;
    cpl_sim_get_timing(run->sim, &tm);
    const double T[] = {tm.dem_s, tm.drive_s, tm.exchange_s, tm.dem_cpu_s, tm.drive_cpu_s,
                        tm.exchange_cpu_s, tm.total_cpu_s, tm.total_s};
    for (int i = 0; i <= RS_WALL_LOOP - RS_WALL_DEM; i++) run->val[RS_WALL_DEM + i][0] = T[i];
}

static void reduce_contacts(cpl_run *run)
{
    double (*v)[3] = run->val;
    dem_diag_contacts dc;
    dem_diag_get_contacts(run->d, &dc);
    dem_energy de1;
    dem_ctx_get_energy(run->d, &de1);
    const double to = run->t_off;
    v[RS_PART_OVERLAP][0] = dc.part_overlap_R, v[RS_PART_SPHERE][0] = (double)dc.part_id;
    v[RS_PART_TIME][0] = dc.part_t_s - to, set3(v[RS_PART_POINT], dc.part_pos_m, 3);
    v[RS_PAIR_OVERLAP][0] = dc.pair_overlap_R;
    v[RS_PAIR_SPHERES][0] = (double)dc.pair_id[0], v[RS_PAIR_SPHERES][1] = (double)dc.pair_id[1];
    v[RS_PAIR_TIME][0] = dc.pair_t_s - to, set3(v[RS_PAIR_POINT], dc.pair_pos_m, 3);
    v[RS_BEHIND_STEPS][0] = (double)dc.behind_steps;
    v[RS_CONTACT_LOSS][0] = de1.contact_loss_J;
    v[RS_ENERGY_GAIN][0] = de1.contact_loss_J - de1.dissipated_J;
    v[RS_U_START][0] = run->elastic0_J, v[RS_U_END][0] = de1.elastic_J;
    v[RS_U_PAIR][0] = dc.pair_elastic_J, v[RS_U_PART][0] = dc.part_elastic_J;
    v[RS_U_MOST_ON_J][0] = dc.part_elastic_max_J;
    char b[64];
    snprintf(run->label[0], sizeof run->label[0], "%s",
             cpl_run_part_label(run, dc.part, b, sizeof b));
    snprintf(run->label[1], sizeof run->label[1], "%s",
             cpl_run_part_label(run, dc.part_elastic_max_part, b, sizeof b));
}

void cpl_run_reduce(cpl_run *run)
{
    const mdl_elevator_settings *S = run->S;
    double (*v)[3] = run->val, lost_kg = 0;
    size_t n;
    const cpl_run_channel *c = cpl_run_summary_channels(&n);
    memset(run->val, 0, sizeof run->val);
    for (size_t i = 0; i < n; i++)
        if (c[i].reducer != CPL_RUN_FROM_RUN && c[i].reducer != CPL_RUN_LIST)
            v[i][0] = reduce(run, &c[i]);
    const long lost = dem_ctx_get_lost(run->d, &lost_kg);
    const double t = run->t, hours = run->wall / 3600;
    v[RS_SIMULATED][0] = t, v[RS_WALL][0] = run->wall, v[RS_SIM_PER_HOUR][0] = hours > 0 ? t / hours : 0;
    v[RS_G_SCALE][0] = S->G_scale, v[RS_EXCHANGE_EVERY][0] = run->s.exchange_every;
    v[RS_DT][0] = run->dt, v[RS_PARTICLES][0] = (double)dem_particle_count(run->d);
    v[RS_DISCHARGED][0] = (double)lost, v[RS_DISCHARGED_KG][0] = lost_kg;
    v[RS_SPILLED_KG][0] = run->spilled_kg, v[RS_FEED_HEIGHT][0] = S->feed_height_m;
    double loop_kg = 0;
    v[RS_LOOP_TAKEN][0] = (double)dem_ctx_get_taken(run->d, &loop_kg), v[RS_LOOP_KG][0] = loop_kg;
    v[RS_THROUGHPUT][0] = t > 0 ? lost_kg / t * 3.6 : 0; /* t/h */
    v[RS_SETTLE][0] = run->s.settle_s, v[RS_BED_KG][0] = run->bed_kg;
    v[RS_BED_TOP][0] = run->bed_kg > 0 ? run->bed_top : 0;
    v[RS_DIG_DEPTH][0] = run->bed_kg > 0 ? run->bed_depth : 0;
    v[RS_BED_SWEPT][0] = run->bed_swept, v[RS_FEED_T_H][0] = S->feed_t_h;
    v[RS_CAPACITY_T_H][0] = S->capacity_t_h, v[RS_BULK_DENSITY][0] = S->bulk_density_kg_m3;
    v[RS_BUCKET_VOLUME][0] = run->bc.Vk;
    reduce_filling(run);
    reduce_energy(run);
    reduce_contacts(run);
}

int cpl_run_get(const cpl_run *run, const char *key, double *value)
{
    size_t n;
    const cpl_run_channel *c = cpl_run_summary_channels(&n);
    for (size_t i = 0; run->finished && i < n; i++)
        if (!strcmp(c[i].key, key) && c[i].reducer != CPL_RUN_LIST &&
            c[i].format != CPL_RUN_STR) {
            *value = run->val[i][0];
            return CPL_OK;
        }
    return CPL_E_INPUT;
}

/* ---- JSON ---- */

static void json_string(FILE *f, const char *s)
{
    fputc('"', f);
    cpl_json_escaped(f, s);
    fputc('"', f);
}

/* JSON has no inf or nan: those are null */
static void json_number(FILE *f, int format, double v)
{
    if (format == CPL_RUN_BOOL) fputs(v != 0 ? "true" : "false", f);
    else if (!isfinite(v)) fputs("null", f);
    else if (format == CPL_RUN_INT) fprintf(f, "%lld", (long long)v);
    else fprintf(f, format == CPL_RUN_G9 ? "%.9g" : "%.6g", v);
}

static void json_value(FILE *f, const cpl_run_channel *c, const double *v, const char *s)
{
    if (c->format == CPL_RUN_STR) {
        json_string(f, s);
        return;
    }
    if (c->n == 1) {
        json_number(f, c->format, v[0]);
        return;
    }
    fputc('[', f);
    for (int q = 0; q < c->n; q++) {
        if (q) fputs(", ", f);
        json_number(f, c->format, v[q]);
    }
    fputc(']', f);
}

/* one record of a list: {"key": value, ...} */
static void json_record(FILE *f, const cpl_run_channel *tab, size_t n, double (*v)[3],
                        const char *const *s)
{
    fputc('{', f);
    for (size_t j = 0; j < n; j++) {
        fprintf(f, "%s\"%s\": ", j ? ", " : "", tab[j].key);
        json_value(f, &tab[j], v[j], s[j]);
    }
    fputc('}', f);
}

static void pass_record(const cpl_run *run, size_t i, double (*v)[3], const char **s)
{
    const run_pass *p = &run->pass[i];
    const double Vk = run->bc.Vk, rho = run->S->bulk_density_kg_m3;
    v[0][0] = p->bucket, v[1][0] = p->t_s, v[2][0] = p->mass_kg;
    v[3][0] = Vk > 0 ? p->mass_kg / (rho * Vk) : 0;
    s[0] = s[1] = s[2] = s[3] = NULL;
}

/* a particle that left unwatched: id -1, its position and velocity zeros */
static void loss_record(const cpl_run *run, const dem_diag_loss *l, double (*v)[3],
                        const char **s, char *lb, size_t n)
{
    v[0][0] = (double)l->id, v[1][0] = l->t_s - run->t_off;
    for (int q = 0; q < 3; q++) {
        v[2][q] = isfinite(l->pos_m[q]) ? l->pos_m[q] : 0.0;
        v[3][q] = isfinite(l->vel_m_s[q]) ? l->vel_m_s[q] : 0.0;
    }
    s[0] = s[1] = s[2] = s[3] = s[5] = NULL;
    s[4] = cpl_run_part_label(run, l->last_part, lb, n);
    v[5][0] = isfinite(l->last_part_t_s) ? l->last_part_t_s - run->t_off : -1.0;
}

/* the passes inline ([{..}, {..}]), the losses one a line */
static void json_list(FILE *f, const cpl_run *run, int id)
{
    size_t n;
    double v[6][3] = {{0}};
    const char *s[6];
    fputc('[', f);
    if (id == RS_PASSES) {
        const cpl_run_channel *tab = cpl_run_pass_channels(&n);
        for (size_t i = 0; i < run->npass; i++) {
            fputs(i ? ", " : "", f);
            pass_record(run, i, v, s);
            json_record(f, tab, n, v, s);
        }
    } else {
        const cpl_run_channel *tab = cpl_run_loss_channels(&n);
        const dem_diag_loss *L = NULL;
        size_t nL = 0;
        dem_diag_get_losses(run->d, &L, &nL);
        for (size_t k = 0; k < nL; k++) {
            char lb[64];
            fputs(k ? ",\n    " : "\n    ", f);
            loss_record(run, &L[k], v, s, lb, sizeof lb);
            json_record(f, tab, n, v, s);
        }
    }
    fputc(']', f);
}

static const char *summary_string(const cpl_run *run, int id)
{
    if (id == RS_CASE) return run->S->name;
    return id == RS_PART_LABEL ? run->label[0] : run->label[1];
}

/* length of the group part of a key ("energy_J" of "energy_J.residual"), 0 for none */
static size_t group_len(const char *key)
{
    const char *dot = strchr(key, '.');
    return dot ? (size_t)(dot - key) : 0;
}

static int w_json(FILE *f, cpl_run *run)
{
    size_t n;
    const cpl_run_channel *c = cpl_run_summary_channels(&n);
    fputs("{\n", f);
    for (size_t i = 0; i < n;) {
        const size_t g = group_len(c[i].key);
        fprintf(f, "%s  \"%.*s\": ", i ? ",\n" : "", (int)(g ? g : strlen(c[i].key)), c[i].key);
        if (c[i].reducer == CPL_RUN_LIST) {
            json_list(f, run, (int)i++);
            continue;
        }
        if (!g) {
            json_value(f, &c[i], run->val[i], summary_string(run, (int)i));
            i++;
            continue;
        }
        fputc('{', f);
        for (size_t j = i; i < n && group_len(c[i].key) == g && !strncmp(c[i].key, c[j].key, g);
             i++) {
            fprintf(f, "%s\"%s\": ", i > j ? ", " : "", c[i].key + g + 1);
            json_value(f, &c[i], run->val[i], summary_string(run, (int)i));
        }
        fputc('}', f);
    }
    fputs("\n}\n", f);
    return 0;
}

/* ---- CSV, text and the files ---- */

static int w_csv(FILE *f, cpl_run *run)
{
    size_t n;
    const cpl_run_channel *c = cpl_run_series_channels(&n);
    for (size_t j = 0; j < n; j++) fprintf(f, "%s%s", j ? "," : "", c[j].key);
    fputc('\n', f);
    for (size_t i = 0; i < run->n; i++)
        for (size_t j = 0; j < n; j++)
            fprintf(f, c[j].format == CPL_RUN_G9 ? "%.9g%s" : "%.6g%s", run->ser[i][j],
                    j + 1 < n ? "," : "\n");
    return 0;
}

static int w_text(FILE *f, cpl_run *run) { return cpl_run_summary_text(run, f); }

/* <prefix><suffix> through <path>.tmp, fsync and rename (common/atomic_file.h) */
static int write_file(cpl_run *run, const char *suffix, int (*fn)(FILE *, cpl_run *))
{
    char path[2200], tmp[2300];
    snprintf(path, sizeof path, "%s%s", run->prefix, suffix);
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    FILE *f = fopen(tmp, "wb");
    if (!f)
        return CPL_FAIL(&run->err, CPL_E_IO, "%.1000s: cannot write", tmp);
    int bad = fn(f, run);
    char msg[sizeof run->err.msg];
    if (atomic_file_close(f, tmp, path, bad, msg, sizeof msg))
        return CPL_FAIL(&run->err, CPL_E_IO, "%s", msg);
    return CPL_OK;
}

int cpl_run_write(cpl_run *run, int plots)
{
    if (!run->finished)
        return CPL_FAIL(&run->err, CPL_E_INPUT, "summary before the run's end");
    int rc = write_file(run, "_summary.txt", w_text);
    if (!rc) rc = write_file(run, "_summary.json", w_json);
    if (!rc) rc = write_file(run, "_series.csv", w_csv);
    if (!rc && plots && run->n > 1) rc = cpl_run_plot(run);
    return rc;
}
