/* Files of the filling observer (cpl/filling.h): passes and force series as CSV, the run's
 * figures as JSON; each written to a temporary file and renamed, so a reader never sees half a
 * file (and a failed write leaves the previous one). */
#include <cpl/filling.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "atomic_file.h"
#include "filling_impl.h"

typedef int (*writer)(FILE *fp, cpl_filling *f);

static int write_atomic(cpl_filling *f, const char *prefix, const char *suffix, writer fn)
{
    char path[4096], tmp[4200];
    if (snprintf(path, sizeof path, "%s%s", prefix, suffix) >= (int)sizeof path)
        return CPL_FAIL(&f->err, CPL_E_IO, "%.900s%s: path too long", prefix, suffix);
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    FILE *fp = fopen(tmp, "w");
    if (!fp) return CPL_FAIL(&f->err, CPL_E_IO, "%.1000s: cannot write", tmp);
    int bad = fn(fp, f);
    bad |= ferror(fp);
    bad |= fclose(fp) != 0;
    if (bad || atomic_file_commit(tmp, path, NULL, 0)) {
        remove(tmp);
        return CPL_FAIL(&f->err, CPL_E_IO, "%.1000s: write failed", path);
    }
    return CPL_OK;
}

static int w_passes(FILE *fp, cpl_filling *f)
{
    fprintf(fp, "bucket,t_in_s,t_out_s,path_m,work_J,force_mean_N,force_peak_N,content_kg,"
                "content_count,k_phi,A_h_J_kg\n");
    for (size_t i = 0; i < f->npass; i++) {
        const cpl_filling_pass *p = &f->pass[i];
        fprintf(fp, "%d,%.9g,%.9g,%.6g,%.6g,%.6g,%.6g,%.6g,%ld,%.6g,%.6g\n", p->bucket, p->t_in_s,
                p->t_out_s, p->path_m, p->work_J, p->force_mean_N, p->force_peak_N, p->content_kg,
                p->content_count, p->k_phi, p->A_h_J_kg);
    }
    return 0;
}

static int w_force(FILE *fp, cpl_filling *f)
{
    fprintf(fp, "time_s,bucket,path_m,force_run_N,work_J,in_zone,delivered_kg\n");
    for (size_t w = 0; w < f->nobs; w++)
        for (int k = 0; k < f->nb; k++) {
            const bucket_obs *b = &f->b[k];
            fprintf(fp, "%.9g,%d,%.6g,%.6g,%.6g,%d,%.6g\n", f->ts[w], k, b->S[w], b->F[w],
                    b->W[w], b->Z[w], f->dlv_m[w]);
        }
    return 0;
}

static int w_series(FILE *fp, cpl_filling *f)
{
    fprintf(fp, "time_s,power_W,head_shaft_torque_N_m,boot_bed_kg,delivered_kg\n");
    for (size_t w = 0; w < f->nobs; w++)
        fprintf(fp, "%.9g,%.6g,%.6g,%.6g,%.6g\n", f->ts[w], f->pw[w], f->tq[w], f->bed[w],
                f->dlv_m[w]);
    return 0;
}

static int w_summary(FILE *fp, cpl_filling *f)
{
    cpl_filling_results r;
    cpl_filling_get_results(f, &r);
    fprintf(fp, "{\n  \"V_k_m3\": %.9g,\n  \"brim_m\": %.6g,\n  \"bulk_density_kg_m3\": %.6g,\n"
                "  \"pitch_m\": %.6g,\n  \"belt_speed_m_s\": %.6g,\n  \"zone_m\": [%.6g, %.6g],\n"
                "  \"passes\": %zu,\n  \"k_phi_mean\": %.6g,\n  \"Q_h_eq41_t_h\": %.6g,\n"
                "  \"delivered_kg\": %.6g,\n  \"measure_window_s\": [%.6g, %.6g],\n"
                "  \"Q_h_measured_t_h\": %.6g,\n  \"left_domain_kg\": %.6g,\n"
                "  \"work_total_J\": %.6g,\n  \"content_total_kg\": %.6g,\n"
                "  \"A_h_J_kg\": %.6g,\n  \"fall_height_m\": %.6g,\n  \"F_s_eq411_N\": %.6g,\n"
                "  \"returned\": %ld,\n  \"returned_kg\": %.6g,\n  \"return_owed\": %ld,\n"
                "  \"power_mean_W\": %.6g,\n  \"power_sd_W\": %.6g,\n  \"power_pitch_means\": %zu,\n"
                "  \"head_shaft_torque_mean_N_m\": %.6g,\n  \"boot_bed_mean_kg\": %.6g,\n"
                "  \"pass\": [",
            r.V_k_m3, r.brim_m, r.bulk_density_kg_m3, r.pitch_m, r.belt_speed_m_s,
            f->s.zone_from_m, f->s.zone_to_m, r.n_passes, r.k_phi_mean, r.Q_h_eq41_t_h,
            r.delivered_kg, r.measure_from_s, r.measure_to_s, r.Q_h_measured_t_h,
            r.left_domain_kg, r.work_total_J, r.content_total_kg, r.A_h_J_kg, f->s.fall_height_m,
            r.F_s_eq411_N, r.returned, r.returned_kg, r.return_owed, r.power_mean_W,
            r.power_sd_W, r.power_pitch_means, r.torque_mean_N_m, r.bed_mean_kg);
    for (size_t i = 0; i < r.n_passes; i++) {
        const cpl_filling_pass *p = &r.pass[i];
        fprintf(fp, "%s\n    {\"bucket\": %d, \"t_in_s\": %.6g, \"t_out_s\": %.6g, \"path_m\": "
                    "%.6g, \"work_J\": %.6g, \"force_mean_N\": %.6g, \"force_peak_N\": %.6g, "
                    "\"content_kg\": %.6g, \"content_count\": %ld, \"k_phi\": %.6g, "
                    "\"A_h_J_kg\": %.6g}",
                i ? "," : "", p->bucket, p->t_in_s, p->t_out_s, p->path_m, p->work_J,
                p->force_mean_N, p->force_peak_N, p->content_kg, p->content_count, p->k_phi,
                p->A_h_J_kg);
    }
    fprintf(fp, "\n  ]\n}\n");
    return 0;
}

int cpl_filling_write(cpl_filling *f, const char *prefix)
{
    int rc = write_atomic(f, prefix, "_fill_passes.csv", w_passes);
    if (!rc) rc = write_atomic(f, prefix, "_fill_force.csv", w_force);
    if (!rc) rc = write_atomic(f, prefix, "_fill_series.csv", w_series);
    if (!rc) rc = write_atomic(f, prefix, "_fill_summary.json", w_summary);
    return rc;
}
