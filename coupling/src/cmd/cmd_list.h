/* One line per subcommand of `elevsim`: ELEVSIM_CMD(name, one-line summary). Fixed order. */
ELEVSIM_CMD(dem, "run a DEM-only case: elevsim dem <case.yaml>")
ELEVSIM_CMD(calibrate, "close the loop on recordings: elevsim calibrate <rec.csv> [...]")
ELEVSIM_CMD(synth, "write a synthetic recording with a hidden effect: elevsim synth -o <out.csv>")
ELEVSIM_CMD(run, "run a coupled case (DEM + drive train): elevsim run <case.yaml>")
ELEVSIM_CMD(drive, "stand-alone drive-train run (no particles): elevsim drive <case.yaml>")
ELEVSIM_CMD(sweep, "take-up sizing and power vs speed on a machine: elevsim sweep [--help]")
ELEVSIM_CMD(fill, "filling analyses of a coupled run (k_phi, Q_h, digging force, A_h): elevsim fill <case.yaml>")
ELEVSIM_CMD(calibrate_material, "fit DEM materials to lab tests: elevsim calibrate-material <lab.yaml>")
