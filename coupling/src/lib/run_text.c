/* The text summary of a coupled run (cpl/run.h): the summary channels (run_channels.c) in
 * sentences, with the few figures that only the text gives (the sweep radius, the passes
 * counted, the first centre behind a sheet, the lost particles, the step counts). */
#include <math.h>
#include <stdio.h>

#include <dem/diag.h>
#include <drive/ctx.h>
#include <mdl/cfg.h>
#include <mdl/machine.h>

#include "run_impl.h"

#define V(id) (run->val[id][0])

static void text_run(const cpl_run *run, FILE *f)
{
    const mdl_elevator_settings *S = run->S;
    fprintf(f, "== elevsim run %s: %.4f s simulated in %.1f s wall (%.3g simulated s per wall "
            "hour)\n", S->name, V(RS_SIMULATED), V(RS_WALL), V(RS_SIM_PER_HOUR));
    if (S->G_scale != 1)
        fprintf(f, "   particle shear modulus scaled by %g for the time step (stated in the "
                "case)\n", S->G_scale);
    fprintf(f, "   %zu particles now, %ld discharged (%.4f kg), %.4f kg spilled back to the "
            "boot\n", (size_t)V(RS_PARTICLES), (long)V(RS_DISCHARGED), V(RS_DISCHARGED_KG),
            V(RS_SPILLED_KG));
    if (V(RS_LOOP_TAKEN) > 0)
        fprintf(f, "   %ld spheres (%.4f kg) fell inside the belt loop and were taken out before "
                "the belt-drum nip (the belt cannot lift over them in the model)\n",
                (long)V(RS_LOOP_TAKEN), V(RS_LOOP_KG));
    if (run->bed_kg > 0)
        fprintf(f, "   boot bed at the start: %.3f kg below the boot axis, surface z = %.4f m; "
                "the buckets' sweep (radius %.4f m) reaches %.1f mm into it; %.3f kg inside the "
                "swept annulus\n", run->bed_kg, run->bed_top, run->r_sweep,
                1e3 * run->bed_depth, run->bed_swept);
}

static void text_drive(const cpl_run *run, FILE *f)
{
    const mdl_elevator_settings *S = run->S;
    fprintf(f, "   electric power: mean %.2f W (second half), peak %.2f W\n", V(RS_POWER_MEAN),
            V(RS_POWER_PEAK));
    fprintf(f, "   head-shaft torque: mean %.3f N m, peak %.3f N m; due to the material %.4f N "
            "m\n", V(RS_TORQUE_MEAN), V(RS_TORQUE_PEAK), V(RS_TORQUE_MATERIAL));
    fprintf(f, "   belt tension range %.1f .. %.1f N; take-up travel %.3g .. %.3g mm; min slip "
            "margin %.3f\n", V(RS_TENSION_MIN), V(RS_TENSION_MAX), 1e3 * V(RS_TRAVEL_MIN),
            1e3 * V(RS_TRAVEL_MAX), V(RS_SLIP_MIN));
    fprintf(f, "   up-leg deflection: max %.3g mm, at feed height %.2f m %.3g mm\n",
            1e3 * V(RS_DEFLECTION_MAX), S->feed_height_m, 1e3 * V(RS_DEFLECTION_FEED));
}

static void text_filling(const cpl_run *run, FILE *f)
{
    const mdl_elevator_settings *S = run->S;
    fprintf(f, "   belt speed %.4f m/s; throughput Q_h %.4g t/h; mean filling factor k_phi %.3f "
            "over %zu bucket passes of the second half (bulk density %.0f kg/m3 assumed)\n",
            V(RS_BELT_SPEED), V(RS_THROUGHPUT), V(RS_KPHI_MEAN), run->n_second_half_passes,
            S->bulk_density_kg_m3);
    if (S->capacity_t_h > 0)
        fprintf(f, "   duty: fed %.4g t/h; full buckets carry %.4g t/h at %.3g m/s (filling "
                "factor of the feed %.3f)\n", S->feed_t_h, S->capacity_t_h, S->duty_speed_m_s,
                S->feed_t_h / S->capacity_t_h);
    fprintf(f, "   filling resistance (mean, second half): up leg below z = %.2f m %.4g N, boot "
            "and lower down leg %.4g N; eq 4.11 with the run's content %.4g kg per bucket and "
            "entry speed v_1 = %.3g m/s: %.4g N\n", S->fill_reference_z_m, V(RS_FILL_RES),
            V(RS_BOOT_RES), V(RS_CONTENT), V(RS_V1), V(RS_EQ411));
}

static void text_energy(const cpl_run *run, FILE *f)
{
    const int in = V(RS_E_DRUM_INPUT) != 0;
    fprintf(f, "   energy audit [J]: electric in %.6g + inserted %.4g%s = d(stored drive) %.6g + "
            "d(stored particles) %.4g + dissipated drive %.6g + dissipated DEM %.4g + carried "
            "out %.4g; residual %.3g J (%.3g %%); exchange error %.3g J of bucket work %.4g J, "
            "drum work %.4g J and belt-leg work %.4g J (%s; after the exchange's energy "
            "correction, whose work was %.3g J)\n", V(RS_E_ELECTRIC), V(RS_E_INSERTED),
            in ? " + drum and leg work" : "", V(RS_E_STORED_DRIVE), V(RS_E_STORED_PART),
            V(RS_E_DISS_DRIVE), V(RS_E_DISS_DEM), V(RS_E_CARRIED), V(RS_E_RESIDUAL),
            100 * V(RS_E_RELATIVE), V(RS_E_EXCHANGE), V(RS_E_BUCKET), V(RS_E_DRUM), V(RS_E_LEG),
            in ? "drum and leg loads not fed to the drive: an input"
               : "drum and leg loads fed to the drive", V(RS_E_CORRECTION));
    fprintf(f, "   drive losses [J]: motor %.5g, gear %.5g, belt damping %.5g, belt-drum slip "
            "%.5g, effects %.5g, take-up stop %.5g\n", V(RS_L_MOTOR), V(RS_L_GEAR),
            V(RS_L_DAMPING), V(RS_L_SLIP), V(RS_L_EFFECTS), V(RS_L_STOP));
    fprintf(f, "   elastic energy held in the contacts: %.4g J at the start, %.4g J at the end "
            "(part of d(stored particles)): sphere-sphere %.4g J, sphere-part %.4g J, most on %s "
            "(%.4g J)\n", V(RS_U_START), V(RS_U_END), V(RS_U_PAIR), V(RS_U_PART), run->label[1],
            V(RS_U_MOST_ON_J));
}

static void text_contacts(const cpl_run *run, FILE *f)
{
    const double(*v)[3] = (const double(*)[3])run->val;
    fprintf(f, "   deepest contacts: sphere-part overlap %.4f R (%s, sphere %lld, t = %.5f s, at "
            "(%.4f, %.4f, %.4f) m); sphere-sphere %.4f R (spheres %lld, %lld, t = %.5f s, at "
            "(%.4f, %.4f, %.4f) m); contact-steps with a centre behind a sheet %ld; the "
            "contacts' summed loss %.4g J, %.4g J beyond the balance's dissipation (the "
            "integration's energy gain, since the DEM's start)\n",
            V(RS_PART_OVERLAP), run->label[0], (long long)V(RS_PART_SPHERE), V(RS_PART_TIME),
            v[RS_PART_POINT][0], v[RS_PART_POINT][1], v[RS_PART_POINT][2], V(RS_PAIR_OVERLAP),
            (long long)v[RS_PAIR_SPHERES][0], (long long)v[RS_PAIR_SPHERES][1], V(RS_PAIR_TIME),
            v[RS_PAIR_POINT][0], v[RS_PAIR_POINT][1], v[RS_PAIR_POINT][2],
            (long)V(RS_BEHIND_STEPS), V(RS_CONTACT_LOSS), V(RS_ENERGY_GAIN));
    dem_diag_contacts dc;
    dem_diag_get_contacts(run->d, &dc);
    char lb[64];
    if (dc.behind_steps > 0)
        fprintf(f, "   first centre behind a sheet: sphere %lld on %s at t = %.5f s, (%.4f, "
                "%.4f, %.4f) m\n", (long long)dc.behind_first_id,
                cpl_run_part_label(run, dc.behind_first_part, lb, sizeof lb),
                dc.behind_first_t_s - run->t_off, dc.behind_first_pos_m[0],
                dc.behind_first_pos_m[1], dc.behind_first_pos_m[2]);
    const dem_diag_loss *L = NULL;
    size_t nL = 0;
    dem_diag_get_losses(run->d, &L, &nL);
    for (size_t k = 0; k < nL; k++)
        fprintf(f, "   lost: particle %lld at t = %.5f s from (%.4f, %.4f, %.4f) m at (%.3f, "
                "%.3f, %.3f) m/s, last touched %s at t = %.5f s\n", (long long)L[k].id,
                L[k].t_s - run->t_off, L[k].pos_m[0], L[k].pos_m[1], L[k].pos_m[2],
                L[k].vel_m_s[0], L[k].vel_m_s[1], L[k].vel_m_s[2],
                cpl_run_part_label(run, L[k].last_part, lb, sizeof lb),
                L[k].last_part_t_s - run->t_off);
}

static void text_timing(const cpl_run *run, FILE *f)
{
    cpl_timing tm;
    cpl_sim_get_timing(run->sim, &tm);
    fprintf(f, "   wall time: DEM %.1f s, drive %.1f s, exchange %.2f s (%ld exchanges, %ld DEM "
            "steps, %ld neighbour-list builds)\n", tm.dem_s, tm.drive_s, tm.exchange_s,
            tm.n_exchanges, tm.n_dem_steps, dem_ctx_get_rebuilds(run->d));
    fprintf(f, "   CPU time: DEM %.1f s, drive %.1f s, exchange %.2f s: coupling cost (drive + "
            "exchange) / DEM = %.1f %%\n", tm.dem_cpu_s, tm.drive_cpu_s, tm.exchange_cpu_s,
            tm.dem_cpu_s > 0 ? 100 * (tm.drive_cpu_s + tm.exchange_cpu_s) / tm.dem_cpu_s : 0);
    fprintf(f, "   CPU time of the whole loop %.2f s (measured; the split above is estimated "
            "from sampled intervals)%s\n", tm.total_cpu_s,
            tm.dem_settle_cpu_s > 0 ? "; settling not included" : "");
}

/* The motor's rated power from the machine file's nameplate (NaN when it gives none). */
static double rated_power(const cpl_run *run)
{
    mdl_ctx *m = NULL;
    mdl_cfg *cfg = NULL;
    char path[4096];
    mdl_nameplate np = {0};
    int declared;
    double P = NAN;
    if (mdl_ctx_create(&m)) return NAN;
    if (!mdl_machine_path(m, run->S->machine, path, sizeof path) && !mdl_cfg_open(m, path, &cfg) &&
        !mdl_machine_read_nameplate(m, mdl_cfg_root(cfg), &np, &declared) && np.rated_power_W > 0)
        P = np.rated_power_W;
    mdl_cfg_close(&cfg);
    mdl_ctx_free(&m);
    return P;
}

/* The engineer's figures first, each with its verdict: the power at the head shaft and the
 * motor's against its rating, slip on the drive drum, the up leg's deflection against H / 320
 * (the default limit of elevsim sweep and design), and a contact deep enough to make a power
 * spike suspect (over 0.2 R: the step or the scaled stiffness lets spheres far into a part). */
static void text_answer(const cpl_run *run, FILE *f)
{
    const drive_params *p = drive_get_params(run->drv);
    const double head = V(RS_TORQUE_MEAN) * V(RS_BELT_SPEED) / run->r;
    const double shaft = head / p->gear_efficiency, Pn = rated_power(run);
    const double dlim = run->H / 320, defl = fabs(V(RS_DEFLECTION_MAX));
    fprintf(f, "   power (second half): electric %.2f W; head shaft %.2f W, motor shaft about "
            "%.2f W (/ gear efficiency %.2f)", V(RS_POWER_MEAN), head, shaft, p->gear_efficiency);
    if (isfinite(Pn)) fprintf(f, "; motor loading %.1f %% of %.0f W", 100 * shaft / Pn, Pn);
    fprintf(f, "\n   slip on the drive drum: %s (smallest margin %.3f); take-up travel %.3g .. "
            "%.3g mm\n", V(RS_SLIP_MIN) > 0 ? "none" : "SLIPS", V(RS_SLIP_MIN),
            1e3 * V(RS_TRAVEL_MIN), 1e3 * V(RS_TRAVEL_MAX));
    fprintf(f, "   up-leg deflection %.3g mm against H / 320 = %.3g mm: %s\n", 1e3 * defl,
            1e3 * dlim, defl <= dlim ? "pass" : "FAIL");
    if (V(RS_PART_OVERLAP) > 0.2)
        fprintf(f, "   WARNING: a sphere went %.2f R into %s at t = %.4f s: a power or torque "
                "peak near then is likely numerical (a smaller step or a stiffer G_scale)\n",
                V(RS_PART_OVERLAP), run->label[0], V(RS_PART_TIME));
}

int cpl_run_summary_text(const cpl_run *run, FILE *f)
{
    if (!run->finished) return CPL_E_INPUT;
    text_run(run, f);
    text_answer(run, f);
    fprintf(f, "== diagnostics\n");
    text_drive(run, f);
    text_filling(run, f);
    text_energy(run, f);
    text_contacts(run, f);
    text_timing(run, f);
    return ferror(f) ? CPL_E_IO : CPL_OK;
}
