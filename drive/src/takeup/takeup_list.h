/* One line per take-up type, fixed order (the first is the default): DRIVE_TAKEUP(name). The
 * type is defined in <name>.c as `const drive_takeup_type drive_takeup_<name>`. */
DRIVE_TAKEUP(gravity)
DRIVE_TAKEUP(spring)
DRIVE_TAKEUP(air_spring)
