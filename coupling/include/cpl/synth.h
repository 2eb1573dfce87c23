/* cpl/synth.h: a synthetic test-rig recording (elevsim-measurement v1, mdl_synth_write_series)
 * from a coupled run of an elevator case (DEM + drive train, cpl/sim.h) with effects switched on
 * in its drive train that the written header does not declare. The header names the case's
 * machine and its machine_overrides, so that `elevsim calibrate` replays the machine the run
 * had, and the head-shaft torque can be written as the known load of the replay. */
#ifndef ELEVSIM_CPL_SYNTH_H
#define ELEVSIM_CPL_SYNTH_H

#include <stddef.h>

#include <cpl/status.h>
#include <mdl/calibrate.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    const char *case_path;  /* the elevator case */
    double duration_s;      /* > 0: the run's length when not stepped; else the case's */
    int use_steps;          /* 1: the spec's plateaus and ramps; 0: the case's held frequency */
    const char *filling;    /* the header's filling (none, direct-flow, ...) */
    const char *out;        /* the recording's path */
    /* called after every sample with the time, the run's length and the drive's outputs'
     * power and shaft torque (NULL: not) */
    void (*progress)(void *user, double t_s, double T_s, double power_W, double torque_N_m);
    void *user;
} cpl_synth_coupled_spec;

/* Run the case with the effects of s on and sample the drive's sensor outputs at jittered
 * instants (a Gaussian clock error of s->jitter_s, its own random stream) into the recording.
 * s gets the case's machine, overrides and note (and, held, its frequency as one plateau).
 * *T_s: the simulated length. CPL_OK, or CPL_E_INPUT / CPL_E_NOCONV / CPL_E_IO / CPL_E_NOMEM
 * with the message in err. */
int cpl_synth_coupled(const cpl_synth_coupled_spec *c, mdl_synth_spec *s, double *T_s,
                      char *err, size_t errlen);

#ifdef __cplusplus
}
#endif
#endif
