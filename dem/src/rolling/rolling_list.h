/* Rolling-resistance models, one line each: DEM_ROLLING_MODEL(name) -> dem_rolling_<name> in
 * <name>.c. Fixed order: a restart records a pair's model by its position here (0 none, 1 cdt,
 * 2 epsd since restart format 1), so a new model goes at the end. */
DEM_ROLLING_MODEL(none)
DEM_ROLLING_MODEL(cdt)
DEM_ROLLING_MODEL(epsd)
