/* Contact laws, one line each: DEM_CONTACT_LAW(name) -> dem_contact_law_<name> in <name>.c.
 * Fixed order (it is the order dem_contact_law_get lists them in); the first is the default. */
DEM_CONTACT_LAW(hertz_mindlin)
DEM_CONTACT_LAW(jkr)
