/* sweep_discharge.h: `elevsim sweep discharge`, the single-bucket discharge sweep over the
 * speeds of Table 8.1 (sweep_discharge.c; dispatched from cmd_sweep.c). */
#ifndef ELEVSIM_CMD_SWEEP_DISCHARGE_H
#define ELEVSIM_CMD_SWEEP_DISCHARGE_H

/* Run the sweep; argv[0] is "discharge". Returns the exit status (0, 1 failure, 2 usage). */
int sweep_discharge(int argc, char **argv);

#endif
