/* The engine's one wall clock (internal): seconds on CLOCK_MONOTONIC, for the run times its
 * reports carry (dem_void_report, dem_static_report, the rock tests, assembly phases). */
#ifndef DOLINE_DEM_CLOCK_H
#define DOLINE_DEM_CLOCK_H

double dem_clock_seconds(void);

#endif
