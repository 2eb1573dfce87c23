/* The discharge sweep's files: per point the trace, the throw and the speed field; the sweep's
 * table as CSV and JSON, and the CSV read back for replotting (cpl/discharge_sweep.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <dem/particle.h>

#include "discharge_sweep_impl.h"
#include "json_out.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

int dsw_file_open(cpl_dsweep *sw, dsw_file *f, const char *path)
{
    snprintf(f->path, sizeof f->path, "%s", path);
    snprintf(f->tmp, sizeof f->tmp, "%s.tmp", f->path);
    f->f = fopen(f->tmp, "w");
    return f->f ? CPL_OK : dsw_fail(sw, CPL_E_IO, "%s: cannot write", f->tmp);
}

int dsw_file_close(dsw_file *f)
{
    int bad = fclose(f->f) != 0;
    f->f = NULL;
    if (bad || rename(f->tmp, f->path)) {
        remove(f->tmp);
        return -1;
    }
    return 0;
}

int dsw_trace_open(cpl_dsweep *sw, dsw_file *f, const cpl_dsweep_point *pt)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/trace-%s-%.2f.csv", sw->spec.out_dir, pt->gravity, pt->v_m_s);
    int rc = dsw_file_open(sw, f, path);
    if (!rc)
        fprintf(f->f, "time_s,bucket_x_m,bucket_z_m,bucket_vx_m_s,bucket_vz_m_s,"
                      "bucket_angle_deg,bucket_omega_rad_s,belt_speed_m_s,head_speed_rad_s,"
                      "motor_torque_N_m,tension_tight_N,takeup_travel_m,deflection_max_m,"
                      "bed_rel_kinetic_J,bed_top_m,bed_mean_height_m,n_above_rim,n_away,"
                      "other_load_max_N,other_load_bucket\n");
    return rc;
}

/* The bed in the bucket's frame (cpl_bucket_rotation: local z along the running direction, so
 * "height" is above the bucket floor on the up leg): kinetic energy of the spheres relative to
 * the bucket's rigid motion, the highest sphere centre, the sum of heights, how many are more
 * than a radius above the rim and how many are farther than 0.15 m. All of the case's spheres
 * count (the discharge case inserts only the fill). */
typedef struct {
    double ke, top, zsum;
    long above, away;
} bed_stats;

static bed_stats bed_of(const dem_particle_view *pv, const double p[3], const double v[3],
                        double om, const double R[9], double rim_m)
{
    bed_stats b = {0, -INFINITY, 0, 0, 0};
    for (size_t i = 0; i < pv->n; i++) {
        const double dx[3] = {pv->x[i] - p[0], pv->y[i] - p[1], pv->z[i] - p[2]};
        /* rigid velocity of the bucket at the sphere: v + omega e_y x dx */
        const double vr[3] = {pv->vx[i] - v[0] - om * dx[2], pv->vy[i] - v[1],
                              pv->vz[i] - v[2] + om * dx[0]};
        b.ke += 0.5 * pv->m[i] * (vr[0] * vr[0] + vr[1] * vr[1] + vr[2] * vr[2]);
        const double lz = R[2] * dx[0] + R[5] * dx[1] + R[8] * dx[2]; /* (R^T dx)_z */
        b.top = fmax(b.top, lz), b.zsum += lz;
        if (lz > rim_m + pv->r[i]) b.above++;
        if (dx[0] * dx[0] + dx[1] * dx[1] + dx[2] * dx[2] > 0.15 * 0.15) b.away++;
    }
    return b;
}

/* The largest DEM load on any bucket but k (a sphere lost from the fill, struck elsewhere). */
static double other_load(drive_ctx *drv, const cpl_sim *sim, int k, int *kmax)
{
    double fmax_ = 0;
    *kmax = -1;
    for (int j = 0; j < drive_get_n_buckets(drv); j++) {
        double F[3], M[3];
        if (j == k || cpl_sim_get_bucket_load(sim, j, F, M)) continue;
        const double fn = sqrt(F[0] * F[0] + F[1] * F[1] + F[2] * F[2]);
        if (fn > fmax_) fmax_ = fn, *kmax = j;
    }
    return fmax_;
}

void dsw_trace_row(FILE *f, const dem_ctx *d, drive_ctx *drv, const cpl_sim *sim, int k,
                   double rim_m)
{
    double p[3], v[3], a, om, R[9];
    drive_outputs o;
    if (drive_get_bucket_pose(drv, k, p, &a, v, &om) || drive_get_outputs(drv, &o)) return;
    cpl_bucket_rotation(a, R);
    dem_particle_view pv;
    dem_particle_get_view(d, &pv);
    const bed_stats b = bed_of(&pv, p, v, om, R, rim_m);
    int kmax;
    const double fmax_ = other_load(drv, sim, k, &kmax);
    fprintf(f, "%.6f,%.6g,%.6g,%.6g,%.6g,%.4f,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,"
               "%ld,%ld,%.6g,%d\n",
            o.time_s, p[0], p[2], v[0], v[2], a * 180 / M_PI, om, o.belt_speed_m_s,
            o.head_speed_rad_s, o.motor_torque_N_m, o.tension_tight_N, o.takeup_travel_m,
            o.deflection_max_m, b.ke, b.top, pv.n ? b.zsum / (double)pv.n : NAN, b.above, b.away,
            fmax_, kmax);
}

int dsw_write_throw(cpl_dsweep *sw, const cpl_dsweep_point *pt)
{
    const cpl_discharge_sample *sm;
    size_t ns = 0;
    char path[4096];
    dsw_file f;
    cpl_discharge_get_trajectory(sw->ob, 0, &sm, &ns);
    snprintf(path, sizeof path, "%s/throw-%s-%.2f.csv", sw->spec.out_dir, pt->gravity, pt->v_m_s);
    if (dsw_file_open(sw, &f, path)) return -1;
    fprintf(f.f, "time_s,angle_deg,flying_kg,x_m,z_m,vx_m_s,vz_m_s,spread_m,in_bucket_kg,"
                 "bucket_x_m,bucket_z_m\n");
    for (size_t i = 0; i < ns; i++)
        fprintf(f.f, "%.6f,%.3f,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g\n", sm[i].t_s,
                sm[i].angle_deg, sm[i].flying_kg, sm[i].x_m, sm[i].z_m, sm[i].vx_m_s,
                sm[i].vz_m_s, sm[i].spread_m, sm[i].in_bucket_kg, sm[i].bucket_x_m,
                sm[i].bucket_z_m);
    if (dsw_file_close(&f)) return dsw_fail(sw, CPL_E_IO, "%s: write failed", path), -1;
    return 0;
}

int dsw_write_field(cpl_dsweep *sw, const cpl_dsweep_point *pt)
{
    char path[4096], pw[4096];
    const char *o = sw->spec.out_dir, *g = pt->gravity;
    int bad = 0;
    snprintf(path, sizeof path, "%s/field-%s-%.2f.csv", o, g, pt->v_m_s);
    snprintf(pw, sizeof pw, "%s/field-windows-%s-%.2f.csv", o, g, pt->v_m_s);
    if (cpl_discharge_write_field_csv(sw->ob, path, pw))
        bad++, dsw_fail(sw, CPL_E_IO, "%s", cpl_discharge_errmsg(sw->ob));
    snprintf(path, sizeof path, "%s/field-%s-%.2f.h5", o, g, pt->v_m_s);
    if (cpl_discharge_write_field_h5(sw->ob, path))
        bad++, dsw_fail(sw, CPL_E_IO, "%s: write failed", path);
    return bad;
}

/* The regime the book observed, as the CSV writes it ("" where not compared). */
static const char *book_name(const cpl_dsweep_point *p)
{
    return p->book_regime ? cpl_discharge_regime_name(p->book_regime) : "";
}

static void csv_row(FILE *f, const cpl_dsweep_point *p)
{
    const cpl_discharge_result *r = &p->r;
    fprintf(f, "%s,%.6g,%g,%g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,"
               "%.6g,%.6g,%s,%s,%s,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,"
               "%.4g,%.4g,%.6g\n",
            p->gravity, p->g_m_s2, p->f_Hz, p->v_m_s, r->mass_kg, r->r_s_m, r->omega_rad_s,
            r->content_speed_m_s, r->start_deg, r->p10_deg, r->p50_deg, r->p90_deg, r->end_deg,
            r->eq48_deg, r->start_s, r->end_s, r->discharge_time_s, r->front_fraction,
            cpl_discharge_regime_name(r->regime_flow), cpl_discharge_regime_name(r->regime_pole),
            book_name(p), r->pole_m, r->r_inner_m, r->r_outer_m, r->chute_kg, r->up_shaft_kg,
            r->return_shaft_kg, r->retained_kg, r->undecided_kg, r->spread_max_m, p->sim_s,
            p->wall_s, p->cpu_s, r->p01_deg);
}

int cpl_dsweep_write_csv(cpl_dsweep *sw, const char *path, const cpl_dsweep_point *p, int n)
{
    dsw_file f;
    if (dsw_file_open(sw, &f, path)) return CPL_E_IO;
    fprintf(f.f, "gravity,gravity_m_s2,frequency_Hz,belt_speed_m_s,mass_kg,r_s_m,omega_rad_s,"
                 "content_speed_m_s,start_deg,p10_deg,p50_deg,p90_deg,end_deg,eq48_deg,"
                 "start_s,end_s,discharge_time_s,front_fraction,regime_flow,regime_pole,"
                 "regime_book,pole_m,r_inner_m,r_outer_m,chute_kg,up_shaft_kg,"
                 "return_shaft_kg,retained_kg,undecided_kg,spread_max_m,sim_s,wall_s,cpu_s,"
                 "p01_deg\n");
    for (int i = 0; i < n; i++) csv_row(f.f, &p[i]);
    if (dsw_file_close(&f)) return dsw_fail(sw, CPL_E_IO, "%s: write failed", path);
    return CPL_OK;
}

/* JSON has no NaN: a value not reached (an angle, eq 4.8 below the mixed speed) is null. */
static void json_row(FILE *f, const cpl_dsweep_point *p, int first)
{
    const cpl_discharge_result *r = &p->r;
    char jb[11][32];
    const double jv[11] = {r->omega_rad_s, r->start_deg, r->p10_deg, r->p50_deg, r->p90_deg,
                           r->end_deg, r->eq48_deg, r->discharge_time_s, r->front_fraction,
                           r->pole_m, r->p01_deg};
    for (int q = 0; q < 11; q++) {
        if (isfinite(jv[q])) snprintf(jb[q], sizeof jb[q], "%.6g", jv[q]);
        else snprintf(jb[q], sizeof jb[q], "null");
    }
    fprintf(f, "%s\n    {\"gravity\": \"%s\", \"gravity_m_s2\": %.6g, \"frequency_Hz\": %g, "
               "\"belt_speed_m_s\": %g, \"mass_kg\": %.6g, \"r_s_m\": %.6g, "
               "\"omega_rad_s\": %s, \"start_deg\": %s, \"p10_deg\": %s, "
               "\"p50_deg\": %s, \"p90_deg\": %s, \"end_deg\": %s, "
               "\"eq48_deg\": %s, \"discharge_time_s\": %s, \"front_fraction\": %s, "
               "\"regime_flow\": \"%s\", \"regime_pole\": \"%s\", \"pole_m\": %s, "
               "\"chute_kg\": %.6g, \"up_shaft_kg\": %.6g, \"return_shaft_kg\": %.6g, "
               "\"retained_kg\": %.6g, \"undecided_kg\": %.6g, \"cpu_s\": %.4g, "
               "\"p01_deg\": %s}",
            first ? "" : ",", p->gravity, p->g_m_s2, p->f_Hz, p->v_m_s, r->mass_kg, r->r_s_m,
            jb[0], jb[1], jb[2], jb[3], jb[4], jb[5], jb[6], jb[7], jb[8],
            cpl_discharge_regime_name(r->regime_flow), cpl_discharge_regime_name(r->regime_pole),
            jb[9], r->chute_kg, r->up_shaft_kg, r->return_shaft_kg, r->retained_kg,
            r->undecided_kg, p->cpu_s, jb[10]);
}


int cpl_dsweep_write_json(cpl_dsweep *sw, const char *path, const cpl_dsweep_point *p, int n)
{
    dsw_file f;
    if (dsw_file_open(sw, &f, path)) return CPL_E_IO;
    fprintf(f.f, "{\n  \"case\": \"");
    cpl_json_escaped(f.f, sw->spec.case_path);
    fprintf(f.f, "\",\n  \"bucket\": %d,\n  \"points\": [", sw->spec.bucket);
    for (int i = 0; i < n; i++) json_row(f.f, &p[i], i == 0);
    fprintf(f.f, "\n  ]\n}\n");
    if (dsw_file_close(&f)) return dsw_fail(sw, CPL_E_IO, "%s: write failed", path);
    return CPL_OK;
}

/* The columns the plots need, in the order read_point takes them. */
static const char *const want[] = {"gravity", "gravity_m_s2", "frequency_Hz", "belt_speed_m_s",
                                   "start_deg", "p10_deg", "p90_deg", "end_deg", "eq48_deg",
                                   "chute_kg", "up_shaft_kg", "return_shaft_kg", "retained_kg",
                                   "r_inner_m", "r_outer_m"};
enum { NW = sizeof want / sizeof *want };

/* The header's column of each wanted name into at[]. */
static int read_header(cpl_dsweep *sw, const char *path, char *line, int at[NW])
{
    for (int w = 0; w < NW; w++) at[w] = -1;
    int c = 0;
    for (char *t = strtok(line, ",\n"); t; t = strtok(NULL, ",\n"), c++)
        for (int w = 0; w < NW; w++)
            if (at[w] < 0 && !strcmp(t, want[w])) at[w] = c;
    for (int w = 0; w < NW; w++)
        if (at[w] < 0) return dsw_fail(sw, CPL_E_INPUT, "%s:1: no column %s", path, want[w]);
    return CPL_OK;
}

static void read_point(char *line, const int at[NW], cpl_dsweep_point *p)
{
    char *fld[64];
    int nf = 0;
    for (char *q = line; nf < 64; nf++) {
        fld[nf] = q;
        q = strchr(q, ',');
        if (!q) { nf++; break; }
        *q++ = 0;
    }
    double x[NW];
    for (int w = 1; w < NW; w++) x[w] = at[w] < nf ? strtod(fld[at[w]], NULL) : NAN;
    memset(p, 0, sizeof *p);
    snprintf(p->gravity, sizeof p->gravity, "%s", at[0] < nf ? fld[at[0]] : "");
    p->g_m_s2 = x[1], p->f_Hz = x[2], p->v_m_s = x[3], p->ok = 1;
    p->r.start_deg = x[4], p->r.p10_deg = x[5], p->r.p90_deg = x[6], p->r.end_deg = x[7];
    p->r.eq48_deg = x[8], p->r.chute_kg = x[9], p->r.up_shaft_kg = x[10];
    p->r.return_shaft_kg = x[11], p->r.retained_kg = x[12], p->r.r_inner_m = x[13];
    p->r.r_outer_m = x[14];
}

int cpl_dsweep_read_csv(cpl_dsweep *sw, const char *path, cpl_dsweep_point **out, int *np)
{
    *out = NULL, *np = 0;
    FILE *f = fopen(path, "r");
    if (!f) return dsw_fail(sw, CPL_E_IO, "%s: cannot open", path);
    char line[8192];
    int at[NW], rc = fgets(line, sizeof line, f) ? read_header(sw, path, line, at)
                                                 : dsw_fail(sw, CPL_E_INPUT, "%s: empty", path);
    cpl_dsweep_point *pts = rc ? NULL : calloc(64, sizeof *pts);
    if (!rc && !pts) rc = dsw_fail(sw, CPL_E_NOMEM, "out of memory");
    int n = 0;
    while (!rc && n < 64 && fgets(line, sizeof line, f)) read_point(line, at, &pts[n++]);
    fclose(f);
    *out = pts, *np = n;
    return rc;
}
