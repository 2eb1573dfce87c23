/* The channel tables of a coupled run (cpl/run.h): the series (the columns of
 * <prefix>_series.csv) and the summary (the keys of <prefix>_summary.json, in order), each
 * channel with its unit and the reducer that makes it from the series. The writers
 * (run_summary.c, run_text.c, run_plot.c) read these tables; a new summary channel is one row
 * here, one enum entry in run_impl.h and, when the run computes it, one line in cpl_run_reduce.
 * docs/output-format.md lists them. */
#include "run_impl.h"

#define SER(id, key, unit, fmt, desc) [id] = {key, unit, CPL_RUN_FROM_RUN, -1, -1, fmt, 1, desc}
static const cpl_run_channel series_tab[CPL_RUN_SER_N] = {
    SER(CPL_RUN_SER_TIME, "time_s", "s", CPL_RUN_G9, "the run's clock"),
    SER(CPL_RUN_SER_POWER, "power_W", "W", CPL_RUN_G6, "electric input power"),
    SER(CPL_RUN_SER_HEAD_TORQUE, "head_torque_N_m", "N m", CPL_RUN_G6, "head-shaft torque"),
    SER(CPL_RUN_SER_MATERIAL_TORQUE, "material_torque_N_m", "N m", CPL_RUN_G6,
        "head-shaft torque due to the material: the buckets' power on the particles over the "
        "interval / head drum speed"),
    SER(CPL_RUN_SER_TENSION_TIGHT, "tension_tight_N", "N", CPL_RUN_G6, "tight-side tension"),
    SER(CPL_RUN_SER_TENSION_SLACK, "tension_slack_N", "N", CPL_RUN_G6, "slack-side tension"),
    SER(CPL_RUN_SER_TAKEUP_FORCE, "takeup_force_N", "N", CPL_RUN_G6, "take-up force"),
    SER(CPL_RUN_SER_TAKEUP_TRAVEL, "takeup_travel_m", "m", CPL_RUN_G6, "take-up travel"),
    SER(CPL_RUN_SER_DEFLECTION_FEED, "deflection_feed_m", "m", CPL_RUN_G6,
        "up-leg deflection at the feed height"),
    SER(CPL_RUN_SER_DEFLECTION_MAX, "deflection_max_m", "m", CPL_RUN_G6,
        "largest up-leg deflection"),
    SER(CPL_RUN_SER_BELT_SPEED, "belt_speed_m_s", "m/s", CPL_RUN_G6,
        "belt speed (the prescribed speed of a prescribed run)"),
    SER(CPL_RUN_SER_SLIP_MARGIN, "slip_margin", "", CPL_RUN_G6, "head drum slip margin"),
    SER(CPL_RUN_SER_FILL_RESISTANCE, "fill_resistance_N", "N", CPL_RUN_G6,
        "filling resistance of the up-leg buckets below z_ref"),
    SER(CPL_RUN_SER_BOOT_RESISTANCE, "boot_resistance_N", "N", CPL_RUN_G6,
        "filling resistance of the boot wrap and the lower down leg (digging)"),
    SER(CPL_RUN_SER_DISSIPATED_DEM, "dissipated_dem_J", "J", CPL_RUN_G6,
        "DEM dissipation since the start"),
    SER(CPL_RUN_SER_CONTACT_ELASTIC, "contact_elastic_J", "J", CPL_RUN_G6,
        "elastic energy held in the contacts"),
    SER(CPL_RUN_SER_AUDIT_RESIDUAL, "audit_residual_J", "J", CPL_RUN_G6,
        "energy audit residual"),
};
#undef SER

/* a value the run computes, and a reduction of one or two series */
#define RUN(id, key, unit, fmt, n, desc) [id] = {key, unit, CPL_RUN_FROM_RUN, -1, -1, fmt, n, desc}
#define RED(id, key, unit, red, s1, s2, desc) [id] = {key, unit, red, s1, s2, CPL_RUN_G6, 1, desc}
static const cpl_run_channel summary_tab[RS_N] = {
    RUN(RS_CASE, "case", "", CPL_RUN_STR, 1, "case name"),
    RUN(RS_SIMULATED, "simulated_s", "s", CPL_RUN_G9, 1, "simulated time"),
    RUN(RS_WALL, "wall_s", "s", CPL_RUN_G6, 1, "wall time of the run"),
    RUN(RS_SIM_PER_HOUR, "simulated_s_per_wall_hour", "s/h", CPL_RUN_G6, 1, "speed"),
    RUN(RS_G_SCALE, "G_scale", "", CPL_RUN_G6, 1, "the DEM case's stiffness scaling"),
    RUN(RS_EXCHANGE_EVERY, "exchange_every", "", CPL_RUN_INT, 1, "DEM steps per exchange"),
    RUN(RS_DT, "dt_s", "s", CPL_RUN_G6, 1, "DEM time step"),
    RUN(RS_PARTICLES, "particles", "", CPL_RUN_INT, 1, "particles at the end"),
    RUN(RS_DISCHARGED, "discharged", "", CPL_RUN_INT, 1, "particles that left the domain"),
    RUN(RS_DISCHARGED_KG, "discharged_kg", "kg", CPL_RUN_G6, 1, "their mass"),
    RUN(RS_SPILLED_KG, "spilled_back_kg", "kg", CPL_RUN_G6, 1,
        "mass that reached the head and fell back into the boot"),
    RUN(RS_LOOP_TAKEN, "inside_loop_taken", "", CPL_RUN_INT, 1,
        "spheres fallen inside the belt loop, taken out before the belt-drum nip (belt legs)"),
    RUN(RS_LOOP_KG, "inside_loop_taken_kg", "kg", CPL_RUN_G6, 1, "their mass"),
    RED(RS_POWER_MEAN, "power_mean_W", "W", CPL_RUN_MEAN_HALF, CPL_RUN_SER_POWER, -1,
        "electric power, mean of the second half"),
    RED(RS_POWER_PEAK, "power_peak_W", "W", CPL_RUN_MAX, CPL_RUN_SER_POWER, -1, "peak power"),
    RED(RS_TORQUE_MEAN, "head_torque_mean_N_m", "N m", CPL_RUN_MEAN_HALF,
        CPL_RUN_SER_HEAD_TORQUE, -1, "head-shaft torque, mean of the second half"),
    RED(RS_TORQUE_PEAK, "head_torque_peak_N_m", "N m", CPL_RUN_MAX, CPL_RUN_SER_HEAD_TORQUE,
        -1, "peak head-shaft torque"),
    RED(RS_TORQUE_MATERIAL, "head_torque_material_N_m", "N m", CPL_RUN_MEAN_HALF,
        CPL_RUN_SER_MATERIAL_TORQUE, -1, "torque due to the material, mean of the second half"),
    RED(RS_TENSION_MIN, "tension_min_N", "N", CPL_RUN_MIN, CPL_RUN_SER_TENSION_TIGHT,
        CPL_RUN_SER_TENSION_SLACK, "lowest belt tension"),
    RED(RS_TENSION_MAX, "tension_max_N", "N", CPL_RUN_MAX, CPL_RUN_SER_TENSION_TIGHT,
        CPL_RUN_SER_TENSION_SLACK, "highest belt tension"),
    RED(RS_TRAVEL_MIN, "takeup_travel_min_m", "m", CPL_RUN_MIN, CPL_RUN_SER_TAKEUP_TRAVEL, -1,
        "least take-up travel"),
    RED(RS_TRAVEL_MAX, "takeup_travel_max_m", "m", CPL_RUN_MAX, CPL_RUN_SER_TAKEUP_TRAVEL, -1,
        "most take-up travel"),
    RED(RS_SLIP_MIN, "slip_margin_min", "", CPL_RUN_MIN, CPL_RUN_SER_SLIP_MARGIN, -1,
        "least slip margin"),
    RED(RS_DEFLECTION_MAX, "deflection_max_m", "m", CPL_RUN_ABS_MAX,
        CPL_RUN_SER_DEFLECTION_MAX, -1, "largest up-leg deflection"),
    RED(RS_DEFLECTION_FEED, "deflection_feed_m", "m", CPL_RUN_ABS_MAX,
        CPL_RUN_SER_DEFLECTION_FEED, -1, "largest deflection at the feed height"),
    RUN(RS_FEED_HEIGHT, "feed_height_m", "m", CPL_RUN_G6, 1, "where the deflection is read"),
    RED(RS_BELT_SPEED, "belt_speed_m_s", "m/s", CPL_RUN_MEAN_HALF, CPL_RUN_SER_BELT_SPEED, -1,
        "belt speed, mean of the second half"),
    RUN(RS_THROUGHPUT, "throughput_t_h", "t/h", CPL_RUN_G6, 1,
        "discharged mass / simulated time"),
    RUN(RS_KPHI_MEAN, "filling_factor_mean", "", CPL_RUN_G6, 1,
        "mean k_phi = m / (rho_v V_k) of the passes at z_ref in the second half"),
    RED(RS_FILL_RES, "fill_resistance_N", "N", CPL_RUN_MEAN_HALF, CPL_RUN_SER_FILL_RESISTANCE,
        -1, "up-leg filling resistance, mean of the second half"),
    RED(RS_BOOT_RES, "boot_resistance_N", "N", CPL_RUN_MEAN_HALF, CPL_RUN_SER_BOOT_RESISTANCE,
        -1, "boot and lower down-leg resistance, mean of the second half"),
    RUN(RS_CONTENT, "content_per_bucket_kg", "kg", CPL_RUN_G6, 1,
        "m_b: mean content of the passes in the second half"),
    RUN(RS_V1, "entry_speed_v1_m_s", "m/s", CPL_RUN_G6, 1,
        "v_1: mass-weighted entry speed of the particles into the up-leg buckets"),
    RUN(RS_EQ411, "eq_4_11_drag_N", "N", CPL_RUN_G6, 1, "F_s = m_b (v_1 + v) v / t_k (eq 4.11)"),
    RUN(RS_PITCH, "bucket_pitch_m", "m", CPL_RUN_G6, 1, "t_k = belt length / buckets"),
    RUN(RS_SETTLE, "settle_s", "s", CPL_RUN_G6, 1, "settling before the run (-1: restart)"),
    RUN(RS_BED_KG, "bed_kg", "kg", CPL_RUN_G6, 1, "boot bed at the start: mass below the axis"),
    RUN(RS_BED_TOP, "bed_surface_z_m", "m", CPL_RUN_G6, 1, "its surface (95th percentile)"),
    RUN(RS_DIG_DEPTH, "dig_depth_m", "m", CPL_RUN_G6, 1, "how deep the buckets' sweep reaches"),
    RUN(RS_BED_SWEPT, "bed_swept_kg", "kg", CPL_RUN_G6, 1, "mass inside the swept annulus"),
    RUN(RS_FEED_T_H, "feed_t_h", "t/h", CPL_RUN_G6, 1, "the inserters' mass rate"),
    RUN(RS_CAPACITY_T_H, "capacity_t_h", "t/h", CPL_RUN_G6, 1, "what full buckets carry"),
    RUN(RS_BULK_DENSITY, "bulk_density_kg_m3", "kg/m3", CPL_RUN_G6, 1, "rho_v of k_phi"),
    RUN(RS_BUCKET_VOLUME, "bucket_volume_m3", "m3", CPL_RUN_G6, 1,
        "V_k of k_phi: the bucket interior below the brim (0: an open cup)"),
    [RS_PASSES] = {"filling_factor", "", CPL_RUN_LIST, -1, -1, CPL_RUN_G6, 1,
                   "the passes at z_ref (cpl_run_pass_channels)"},
    RUN(RS_E_ELECTRIC, "energy_J.electric_in", "J", CPL_RUN_G9, 1, "energy audit (cpl_energy)"),
    RUN(RS_E_INSERTED, "energy_J.inserted", "J", CPL_RUN_G9, 1, ""),
    RUN(RS_E_DRUM, "energy_J.drum_work", "J", CPL_RUN_G9, 1, ""),
    RUN(RS_E_LEG, "energy_J.leg_work", "J", CPL_RUN_G9, 1, ""),
    RUN(RS_E_STORED_DRIVE, "energy_J.d_stored_drive", "J", CPL_RUN_G9, 1, ""),
    RUN(RS_E_STORED_PART, "energy_J.d_stored_particles", "J", CPL_RUN_G9, 1, ""),
    RUN(RS_E_DISS_DRIVE, "energy_J.dissipated_drive", "J", CPL_RUN_G9, 1, ""),
    RUN(RS_E_DISS_DEM, "energy_J.dissipated_dem", "J", CPL_RUN_G9, 1, ""),
    RUN(RS_E_CARRIED, "energy_J.carried_out", "J", CPL_RUN_G9, 1, ""),
    RUN(RS_E_BUCKET, "energy_J.bucket_work", "J", CPL_RUN_G9, 1, ""),
    RUN(RS_E_LOAD, "energy_J.load_work", "J", CPL_RUN_G9, 1, ""),
    RUN(RS_E_EXCHANGE, "energy_J.exchange", "J", CPL_RUN_G9, 1, ""),
    RUN(RS_E_RESIDUAL, "energy_J.residual", "J", CPL_RUN_G9, 1, ""),
    RUN(RS_E_RELATIVE, "energy_J.relative", "", CPL_RUN_G6, 1, "residual / electric_in"),
    RUN(RS_E_CORRECTION, "energy_J.exchange_correction", "J", CPL_RUN_G9, 1, ""),
    RUN(RS_E_DRUM_INPUT, "energy_J.drum_work_is_input", "", CPL_RUN_BOOL, 1, ""),
    RUN(RS_L_MOTOR, "drive_loss_J.motor", "J", CPL_RUN_G9, 1, "drive losses by channel"),
    RUN(RS_L_GEAR, "drive_loss_J.gear", "J", CPL_RUN_G9, 1, ""),
    RUN(RS_L_DAMPING, "drive_loss_J.belt_damping", "J", CPL_RUN_G9, 1, ""),
    RUN(RS_L_SLIP, "drive_loss_J.slip", "J", CPL_RUN_G9, 1, ""),
    RUN(RS_L_EFFECTS, "drive_loss_J.effects", "J", CPL_RUN_G9, 1, ""),
    RUN(RS_L_STOP, "drive_loss_J.stop", "J", CPL_RUN_G9, 1, ""),
    RUN(RS_PART_OVERLAP, "deepest_part_contact.overlap_R", "", CPL_RUN_G6, 1,
        "deepest sphere-part contact (dem/diag.h): overlap / radius"),
    RUN(RS_PART_LABEL, "deepest_part_contact.part", "", CPL_RUN_STR, 1, ""),
    RUN(RS_PART_SPHERE, "deepest_part_contact.sphere", "", CPL_RUN_INT, 1, ""),
    RUN(RS_PART_TIME, "deepest_part_contact.time_s", "s", CPL_RUN_G9, 1, ""),
    RUN(RS_PART_POINT, "deepest_part_contact.point_m", "m", CPL_RUN_G6, 3, ""),
    RUN(RS_PAIR_OVERLAP, "deepest_pair_contact.overlap_R", "", CPL_RUN_G6, 1,
        "deepest sphere-sphere contact"),
    RUN(RS_PAIR_SPHERES, "deepest_pair_contact.spheres", "", CPL_RUN_INT, 2, ""),
    RUN(RS_PAIR_TIME, "deepest_pair_contact.time_s", "s", CPL_RUN_G9, 1, ""),
    RUN(RS_PAIR_POINT, "deepest_pair_contact.point_m", "m", CPL_RUN_G6, 3, ""),
    RUN(RS_CONTACT_LOSS, "dem_contact_loss_J", "J", CPL_RUN_G9, 1,
        "the contacts' loss summed per step since the DEM's start (dem_energy.contact_loss_J)"),
    RUN(RS_ENERGY_GAIN, "dem_energy_gain_J", "J", CPL_RUN_G9, 1,
        "contact loss - the balance's dissipation since the DEM's start: energy the integration "
        "created (run.max_energy_gain)"),
    RUN(RS_BEHIND_STEPS, "behind_sheet_contact_steps", "", CPL_RUN_INT, 1,
        "contact-steps with a sphere centre behind a sheet"),
    RUN(RS_U_START, "contact_elastic_J.start", "J", CPL_RUN_G9, 1,
        "elastic energy held in the contacts"),
    RUN(RS_U_END, "contact_elastic_J.end", "J", CPL_RUN_G9, 1, ""),
    RUN(RS_U_PAIR, "contact_elastic_J.pair", "J", CPL_RUN_G9, 1, ""),
    RUN(RS_U_PART, "contact_elastic_J.part", "J", CPL_RUN_G9, 1, ""),
    RUN(RS_U_MOST_ON, "contact_elastic_J.most_on", "", CPL_RUN_STR, 1, ""),
    RUN(RS_U_MOST_ON_J, "contact_elastic_J.most_on_J", "J", CPL_RUN_G9, 1, ""),
    [RS_LOSSES] = {"lost_particles", "", CPL_RUN_LIST, -1, -1, CPL_RUN_G6, 1,
                   "the particles that left unwatched (cpl_run_loss_channels)"},
    RUN(RS_WALL_DEM, "wall_s_split.dem", "s", CPL_RUN_G6, 1, "wall time by part (cpl_timing)"),
    RUN(RS_WALL_DRIVE, "wall_s_split.drive", "s", CPL_RUN_G6, 1, ""),
    RUN(RS_WALL_EXCHANGE, "wall_s_split.exchange", "s", CPL_RUN_G6, 1, ""),
    RUN(RS_CPU_DEM, "cpu_s_split.dem", "s", CPL_RUN_G6, 1, "CPU time by part, estimated"),
    RUN(RS_CPU_DRIVE, "cpu_s_split.drive", "s", CPL_RUN_G6, 1, ""),
    RUN(RS_CPU_EXCHANGE, "cpu_s_split.exchange", "s", CPL_RUN_G6, 1, ""),
    RUN(RS_CPU_LOOP, "cpu_s_loop", "s", CPL_RUN_G6, 1, "CPU time of the loop, measured"),
    RUN(RS_WALL_LOOP, "wall_s_loop", "s", CPL_RUN_G6, 1, "wall time of the loop"),
};

static const cpl_run_channel pass_tab[] = {
    RUN(0, "bucket", "", CPL_RUN_INT, 1, "bucket index"),
    RUN(1, "time_s", "s", CPL_RUN_G6, 1, "when it crossed z_ref"),
    RUN(2, "mass_kg", "kg", CPL_RUN_G6, 1, "its content (cavity box)"),
    RUN(3, "k_phi", "", CPL_RUN_G6, 1, "mass_kg / (rho_v V_k)"),
};

static const cpl_run_channel loss_tab[] = {
    RUN(0, "id", "", CPL_RUN_INT, 1, "particle id (-1: not watched)"),
    RUN(1, "time_s", "s", CPL_RUN_G9, 1, "when it left"),
    RUN(2, "position_m", "m", CPL_RUN_G6, 3, "where"),
    RUN(3, "velocity_m_s", "m/s", CPL_RUN_G6, 3, "at what velocity"),
    RUN(4, "last_part", "", CPL_RUN_STR, 1, "the last part it touched"),
    RUN(5, "last_part_time_s", "s", CPL_RUN_G9, 1, "when (-1: none)"),
};
#undef RUN
#undef RED

const cpl_run_channel *cpl_run_series_channels(size_t *n)
{
    *n = CPL_RUN_SER_N;
    return series_tab;
}

const cpl_run_channel *cpl_run_summary_channels(size_t *n)
{
    *n = RS_N;
    return summary_tab;
}

const cpl_run_channel *cpl_run_pass_channels(size_t *n)
{
    *n = sizeof pass_tab / sizeof *pass_tab;
    return pass_tab;
}

const cpl_run_channel *cpl_run_loss_channels(size_t *n)
{
    *n = sizeof loss_tab / sizeof *loss_tab;
    return loss_tab;
}
