/* sweep_discharge.h: `elevsim sweep discharge`, the single-bucket discharge sweep over the
 * speeds of Table 8.1 (sweep_discharge.c; dispatched from cmd_sweep.c). */
#ifndef ELEVSIM_CMD_SWEEP_DISCHARGE_H
#define ELEVSIM_CMD_SWEEP_DISCHARGE_H

/* Run the sweep; argv[0] is "discharge". Returns the exit status (0, 1 failure, 2 usage). */
int sweep_discharge(int argc, char **argv);
/* The regime the book observed at belt speed v [m/s] on Earth (ch. 10; CPL_REGIME_*). */
int sweep_discharge_book_regime(double v);

#endif
