/* The observations of a coupled run (cpl/run.h) after each record interval: the series row,
 * the particles that reach the head and fall back into the boot, each bucket's content where it
 * crosses the reference height z_ref on the up leg (filling factor k_phi, Gelnar & Zegzulka
 * 2019, eq 4.1), and the filling resistance of the buckets below z_ref with the particles'
 * entry speed v_1 into them (the F_s and v_1 of eq 4.11). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <dem/part.h>

#include "run_impl.h"

static int grow_flags(cpl_run *run, int64_t id)
{
    if ((size_t)id < run->cap) return 0;
    size_t cap = run->cap ? run->cap : 4096;
    while (cap <= (size_t)id) cap *= 2;
    unsigned char *p = realloc(run->flag, cap);
    if (!p) return -1;
    memset(p + run->cap, 0, cap - run->cap);
    run->flag = p, run->cap = cap;
    return 0;
}

/* A particle seen inside an up-leg bucket for the first time: book its entry speed v_1. */
static void book_entry(void *u, const dem_particle_view *v, size_t i)
{
    cpl_run *run = u;
    unsigned char *f = (size_t)v->id[i] < run->cap ? &run->flag[v->id[i]] : NULL;
    if (!f || (*f & 4)) return;
    *f |= 4;
    run->v1_mom += v->m[i] * -v->vz[i];
    run->v1_mass += v->m[i];
}

/* Mass of the particles inside the bucket part (bucket_content.h); book_entry: also book the
 * entry speed of each particle seen inside for the first time (flag bit 4). */
static double cavity_mass(cpl_run *run, int part, const dem_particle_view *v, int book)
{
    double p[3], R[9];
    dem_part_get_pose(run->d, part, p, R);
    return cpl_bucket_content_of(&run->bc, p, R, v, NULL, book ? book_entry : NULL, run);
}

/* Filling resistance [N] over the last record interval dt: for every bucket whose attachment
 * point is below z_ref (boot wrap, the up leg up to z_ref and the lower down leg: where
 * buckets dig or are fed), the particles' power on the bucket against its motion,
 * -(F . v + M_y w) (mean F, M over the interval from the impulse difference), minus the power
 * of lifting the bucket's present content at the bucket's vertical speed, m g v_z, divided by
 * the belt speed: the force along the belt that filling costs beyond the content's weight (the
 * F_s of eq 4.11 for direct flow; the digging force for scooping), split into the up leg
 * (F_up: the fed buckets) and the boot wrap with the lower down leg (F_boot). The up-leg
 * buckets also book v_1 (cavity_mass). */
static void fill_drag(cpl_run *run, const dem_particle_view *v, double dt, double v_belt,
                      double *F_up, double *F_boot)
{
    *F_up = *F_boot = 0;
    const double zref = run->S->fill_reference_z_m, g = run->S->gravity_m_s2;
    double Pu = 0, Pb = 0;
    for (int k = 0; k < run->nb; k++) {
        double J[3], Hm[3], pos[3], vel[3], a, om;
        int part;
        if (cpl_sim_get_bucket_impulse(run->sim, k, J, Hm) ||
            cpl_sim_get_bucket_part(run->sim, k, &part))
            return;
        double *jp = run->J_prev + 6 * k, F[3], M[3];
        for (int q = 0; q < 3; q++) {
            F[q] = (J[q] - jp[q]) / dt, M[q] = (Hm[q] - jp[3 + q]) / dt;
            jp[q] = J[q], jp[3 + q] = Hm[q];
        }
        drive_get_bucket_pose(run->drv, k, pos, &a, vel, &om);
        if (pos[2] >= zref || dt <= 0) continue;
        const int up = pos[0] < 0 && pos[2] >= 0;
        const double m = cavity_mass(run, part, v, up);
        const double Pk = -(F[0] * vel[0] + F[1] * vel[1] + F[2] * vel[2] + M[1] * om) -
                          m * g * vel[2];
        if (up) Pu += Pk; /* up leg: the fed buckets */
        else Pb += Pk;    /* boot wrap and lower down leg: digging */
    }
    if (fabs(v_belt) > 1e-9) *F_up = Pu / fabs(v_belt), *F_boot = Pb / fabs(v_belt);
}

static int push_pass(cpl_run *run, int k, double t, double m)
{
    if (run->npass == run->cappass) {
        const size_t cap = run->cappass ? 2 * run->cappass : 64;
        run_pass *p = realloc(run->pass, cap * sizeof *p);
        if (!p) return -1;
        run->pass = p, run->cappass = cap;
    }
    run->pass[run->npass++] = (run_pass){k, t, m};
    return 0;
}

/* The particles at the head (within 1.2 r of the head axis height) and back in the boot (as
 * low, on the boot's side of the discharge chute): the spill. Then each bucket crossing z_ref
 * (above the feed) upward on the up leg is weighed. */
static void track(cpl_run *run, const dem_particle_view *v)
{
    const double H = run->H, r = run->r;
    for (size_t i = 0; i < v->n; i++) {
        if (grow_flags(run, v->id[i])) return;
        unsigned char *f = &run->flag[v->id[i]];
        const unsigned char st = *f & 3, in = *f & 4;
        if (st == 0 && v->z[i] > H - 1.2 * r) *f = 1 | in;
        else if (st == 1 && v->z[i] < 1.2 * r && v->x[i] > -run->S->discharge_x_m) {
            *f = 2 | in;
            run->spilled_kg += v->m[i];
        }
    }
    const double zref = run->S->fill_reference_z_m;
    for (int k = 0; k < run->nb; k++) {
        double pos[3];
        drive_get_bucket_pose(run->drv, k, pos, NULL, NULL, NULL);
        const double z0 = run->z_prev[k];
        run->z_prev[k] = pos[2];
        if (!(pos[0] < 0 && z0 < zref && pos[2] >= zref)) continue;
        int part;
        if (cpl_sim_get_bucket_part(run->sim, k, &part)) continue;
        if (push_pass(run, k, cpl_sim_get_time(run->sim), cavity_mass(run, part, v, 0))) return;
    }
}

/* The drive's and the audit's figures at the end of the interval tprev .. t. */
static void series_row(cpl_run *run, double tprev, double *x)
{
    const double t = run->t;
    drive_outputs o;
    drive_get_outputs(run->drv, &o);
    cpl_energy e;
    cpl_sim_get_energy(run->sim, &e);
    double wf = 0;
    drive_get_deflection(run->drv, 0, run->S->feed_height_m, &wf);
    /* head-shaft torque due to the material: the buckets' power on the particles over the
     * record interval, referred to the head drum speed */
    const double Pm = (e.bucket_work_J - run->bw_prev) / (t - tprev);
    run->bw_prev = e.bucket_work_J;
    dem_energy du;
    dem_ctx_get_energy(run->d, &du);
    const double row[CPL_RUN_SER_N] = {
        t, o.power_W, o.head_shaft_torque_N_m,
        fabs(o.head_speed_rad_s) > 1e-9 ? Pm / o.head_speed_rad_s : 0, o.tension_tight_N,
        o.tension_slack_N, o.takeup_force_N, o.takeup_travel_m, wf, o.deflection_max_m,
        run->s.prescribed_m_s > 0 ? run->s.prescribed_m_s : o.belt_speed_m_s, o.slip_margin,
        0, 0, e.dissipated_dem_J, du.elastic_J, e.residual_J};
    memcpy(x, row, sizeof row);
}

int cpl_run_record(cpl_run *run, double tprev)
{
    if (run->n == run->capser) {
        const size_t cap = run->capser ? 2 * run->capser : 1024;
        double(*p)[CPL_RUN_SER_N] = realloc(run->ser, cap * sizeof *p);
        if (!p) return CPL_FAIL(&run->err, CPL_E_NOMEM, "out of memory");
        run->ser = p, run->capser = cap;
    }
    double *x = run->ser[run->n];
    series_row(run, tprev, x);
    dem_particle_view pv;
    dem_particle_get_view(run->d, &pv);
    track(run, &pv);
    dem_particle_get_view(run->d, &pv);
    fill_drag(run, &pv, run->t - tprev, x[CPL_RUN_SER_BELT_SPEED],
              &x[CPL_RUN_SER_FILL_RESISTANCE], &x[CPL_RUN_SER_BOOT_RESISTANCE]);
    run->n++;
    return CPL_OK;
}
