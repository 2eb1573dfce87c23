/* design_takeup.c: the take-up sizing at the duty (one drive run per force, mdl/drive_sweep.h),
 * the counterweight and the travel, and every check of the design with its verdict. */
#include "design_impl.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include <mdl/cfg.h>

/* The belt's allowed tension: strength x width / the minimum safety factor (NaN: no rating). */
static double belt_allowance(const cpl_design *d, double *strength_N)
{
    *strength_N = d->strength_N_mm * 1e3 * d->belt_width_m;
    return *strength_N / d->sf_min;
}

/* The take-up's counterweight or preload and the travel it needs at force F (the sizing's point
 * k): from the slack belt (travel 0) to the running maximum, plus creep and heat over the loop
 * (the take-up takes half the belt's extra length). */
static void takeup_hardware(cpl_design *d, int k)
{
    cpl_design_takeup *t = &d->r.takeup;
    const drive_params *p = &d->dc.p;
    const double F = t->recommended_N;
    t->counterweight_kg = t->spring_preload_N = NAN;
    /* the hanging mass is the carriage and the counterweight: a force below the carriage's
     * weight needs none (the force is then the carriage's weight) */
    if (!p->takeup || !strcmp(p->takeup, "gravity"))
        t->counterweight_kg = fmax(F / p->gravity_m_s2 - p->takeup_mass_kg, 0);
    else t->spring_preload_N = F;
    const double extra = 0.5 * p->belt_length_m * (d->creep + fmax(d->heat_strain, 0));
    t->travel_needed_m = k >= 0 ? fmax(t->travel_max_m[k], 0) - fmin(t->travel_min_m[k], 0) + extra
                                : NAN;
    t->travel_available_m = p->takeup_travel_max_m;
}

int design_takeup_run(cpl_design *d, void (*progress)(void *, const char *, double), void *user)
{
    cpl_design_takeup *t = &d->r.takeup;
    mdl_drive_sweep *sw = NULL;
    double strength;
    const double Tallow = belt_allowance(d, &strength), f[1] = {d->f_Hz};
    int rc = mdl_drive_sweep_create(d->m, d->path, NULL, &sw);
    if (!rc) rc = mdl_drive_sweep_set_frequencies(sw, f, 1, d->f_Hz);
    if (!rc) rc = mdl_drive_sweep_set_takeup(sw, d->defl_limit_m, isnan(Tallow) ? 1e300 : Tallow,
                                             d->takeup_min_N, d->takeup_max_N, d->takeup_step_N);
    if (!rc) rc = mdl_drive_sweep_set_load(sw, NULL, NAN, NAN, NAN, NAN); /* the case's */
    if (!rc) mdl_drive_sweep_set_boot_load(sw, design_digging_torque(d, d->r.belt_speed_m_s));
    t->n = rc ? 0 : mdl_drive_sweep_n_takeup(sw);
    if (t->n > 256) t->n = 256;
    int ok[256];
    for (int k = 0; !rc && k < t->n; k++) {
        mdl_drive_sweep_point pt;
        if (progress) progress(user, "take-up sizing", 0.4 + 0.6 * k / t->n);
        rc = mdl_drive_sweep_run_takeup(sw, k, 0, &pt, &t->force_N[k], &ok[k]);
        t->defl_max_m[k] = pt.defl_max_m, t->margin_min[k] = pt.margin_min;
        t->tight_max_N[k] = pt.tight_max_N, t->fails[k] = pt.fails;
        t->travel_min_m[k] = pt.travel_min_m, t->travel_max_m[k] = pt.travel_max_m;
    }
    mdl_drive_sweep_free(&sw);
    if (rc) return CPL_FAIL(&d->err, CPL_E_INPUT, "take-up sizing: %s", mdl_ctx_errmsg(d->m));
    mdl_interval iv[(256 + 1) / 2]; /* at most every other force of the sizing */
    t->n_sets = mdl_feasible_intervals(t->force_N, ok, t->n, iv);
    if (t->n_sets > CPL_DESIGN_MAX_SETS) t->n_sets = CPL_DESIGN_MAX_SETS;
    for (int i = 0; i < t->n_sets; i++) t->set_lo_N[i] = iv[i].lo, t->set_hi_N[i] = iv[i].hi;
    t->min_N = t->n_sets ? iv[0].lo : NAN;
    t->recommended_N = NAN;
    int krec = -1;
    for (int k = 0; k < t->n && krec < 0; k++)
        if (ok[k] && t->force_N[k] >= (1 + d->takeup_margin) * t->min_N - 1e-9) krec = k;
    if (krec >= 0) t->recommended_N = t->force_N[krec];
    takeup_hardware(d, krec);
    return CPL_OK;
}

void design_check_add(cpl_design_result *r, const char *name, double value, double limit,
                      int upper, const char *unit, const char *basis)
{
    if (r->n_checks >= CPL_DESIGN_MAX_CHECKS) return;
    cpl_design_check *c = &r->check[r->n_checks++];
    snprintf(c->name, sizeof c->name, "%s", name);
    snprintf(c->unit, sizeof c->unit, "%s", unit);
    snprintf(c->basis, sizeof c->basis, "%s", basis);
    c->value = value, c->limit = limit, c->upper = upper;
    c->verdict = !isfinite(value) || !isfinite(limit) ? CPL_VERDICT_UNCHECKED
                 : (upper ? value <= limit : value >= limit) ? CPL_VERDICT_PASS
                                                            : CPL_VERDICT_FAIL;
}

/* The motor's rated current: the nameplate's, else from P_n = sqrt 3 U I cos(phi) eta. */
static double rated_current(const mdl_nameplate *np)
{
    if (np->rated_current_A > 0) return np->rated_current_A;
    const double den = sqrt(3.0) * np->rated_voltage_V * np->power_factor * np->efficiency;
    return den > 0 ? np->rated_power_W / den : NAN;
}

/* Is the machine's own take-up force in the feasible set? (1 yes, 0 no, NaN: outside the range). */
static double machine_force_feasible(const cpl_design *d)
{
    const cpl_design_takeup *t = &d->r.takeup;
    const double F = drive_takeup_force(&d->dc.p, 0.0);
    if (F < d->takeup_min_N - 1e-9 || F > d->takeup_max_N + 1e-9) return NAN;
    for (int i = 0; i < t->n_sets; i++)
        if (F >= t->set_lo_N[i] - 1e-9 && F <= t->set_hi_N[i] + 1e-9) return 1;
    return 0;
}

void design_checks(cpl_design *d)
{
    cpl_design_result *r = &d->r;
    const cpl_design_takeup *t = &r->takeup;
    char b[320];
    r->belt_allow_N = belt_allowance(d, &r->belt_strength_N);
    const double Tpeak = fmax(r->tight_max_N, r->ramp.peak_tight_N);
    r->safety_factor = r->belt_strength_N / Tpeak;
    snprintf(b, sizeof b, "motor rating %g W >= shaft power x (1 + margin %.0f %%)",
             r->rated_power_W, 100 * r->power_margin);
    design_check_add(r, "motor power", r->required_rating_W, r->rated_power_W, 1, "W", b);
    const double In = rated_current(&d->np);
    if (isfinite(In))
        snprintf(b, sizeof b, "converter overload %.0f %% of the rated current %.3g A [assumed: "
                 "a standard drive's 150 %% for 60 s]", 100 * d->vfd_overload, In);
    else
        snprintf(b, sizeof b, "the rated current is not known (motor.rated_current_A, or the "
                 "nameplate's power, voltage, power factor and efficiency)");
    design_check_add(r, "ramp start: peak current", r->ramp.peak_current_A, d->vfd_overload * In, 1, "A", b);
    design_check_add(r, "ramp start: slip margin", r->ramp.min_slip_margin, 0, 0, "",
          "the belt must not slip on the drive drum (capstan, 0 = slipping)");
    design_check_add(r, "ramp start: gearbox torque", r->ramp.peak_head_torque_N_m, d->gear_rated_N_m, 1, "N m",
          "gearbox.rated_torque_N_m of the machine file");
    if (isfinite(r->belt_strength_N))
        snprintf(b, sizeof b, "strength %.4g N (belt.strength_N_mm x width) / peak tight-side "
                 "tension %.4g N >= %g", r->belt_strength_N, Tpeak, d->sf_min);
    else
        snprintf(b, sizeof b, "belt.strength_N_mm and belt.width_m of the machine file give the "
                 "strength (peak tight-side tension %.4g N)", Tpeak);
    design_check_add(r, "belt safety factor", r->safety_factor, d->sf_min, 0, "", b);
    snprintf(b, sizeof b, "the largest deflection over the up leg in the steady window <= %s%s",
             d->defl_given ? "design.deflection_limit_m" : "H / 320 [assumed default]",
             d->dc.p.belt_transverse_damping_N_s_m2 > 0
                 ? "" : "; undamped spans (belt.transverse_damping_N_s_m2 0): near a span "
                        "resonance the figure grows with the run");
    design_check_add(r, "up-leg deflection", r->defl_max_m, r->defl_limit_m, 1, "m", b);
    design_check_add(r, "machine's take-up force slip-free and within limits", machine_force_feasible(d), 1, 0,
          "", "takeup.force_N in the feasible set of the take-up sizing (1 yes, 0 no)");
    snprintf(b, sizeof b, "slack belt to the running maximum + creep %.2g %% of the loop / 2 <= "
             "takeup.travel_max_m", 100 * d->creep);
    design_check_add(r, "take-up travel", t->travel_needed_m, t->travel_available_m, 1, "m", b);
    r->bolt_rated_N = d->bolt_pullout_N;
    if (isfinite(r->bolt_load_N))
        snprintf(b, sizeof b, "buckets.bolt_pullout_N, the allowed load per bolt, against the largest "
                 "of %g bolts' share (%s; moments at h_b %.3g m)", d->bolts, r->bolt_where,
                 r->bolt_lever_m);
    else
        snprintf(b, sizeof b, "buckets.bolts and buckets.bolt_pullout_N of the machine file");
    design_check_add(r, "bucket bolt pull-out", r->bolt_load_N, d->bolt_pullout_N, 1, "N", b);
    if (d->dig.given) {
        snprintf(b, sizeof b, "the digging map's speed range %g .. %g m/s (outside it: elevsim "
                 "run or fill at the design point)", d->dig.v_min_m_s, d->dig.v_max_m_s);
        design_check_add(r, "digging map covers the belt speed", r->digging_in_range, 1, 0, "", b);
    }
    if (d->dig.given && d->dig.has_bed) {
        snprintf(b, sizeof b, "the digging map's boot beds %g .. %g kg against the duty's %g kg "
                 "(design.boot_bed_kg; outside: elevsim fill at that fill level)", d->dig.bed_min_kg,
                 d->dig.bed_max_kg, d->dig.bed_kg);
        design_check_add(r, "digging map covers the boot bed", r->digging_bed_in_range, 1, 0, "", b);
    }
}
